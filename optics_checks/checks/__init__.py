"""Check modules; importing one registers its checks (see :mod:`optics_checks.registry`).

Nothing here imports an implementation: checks reach the code under test only through
:class:`optics_checks.protocol.Subject`.
"""
