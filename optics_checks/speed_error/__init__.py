"""Speed against error: convergence of the multi-point lights, time to error against
POV-Ray, scaling, and the report (``optics-checks report speed-error``).

Modules: :mod:`.convergence` (estimator error against the closed forms of
:mod:`optics_checks.analytic`), :mod:`.timing` (renders, POV-Ray, scaling),
:mod:`.report` (Markdown + PNG), :mod:`.cli` (the command-line hook).
"""
