"""Built-in adapters, reachable by short names on the command line (``--impl reference``).

Adapters are resolved when a run starts, never when :mod:`optics_checks` is imported.
"""

#: Short name -> ``module:attribute`` (a class is instantiated without arguments).
SHORT_NAMES: dict[str, str] = {
    "reference": "optics_checks.adapters.reference:ReferenceAdapter",
}
