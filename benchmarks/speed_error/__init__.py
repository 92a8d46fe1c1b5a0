"""Speed against error of the reference tracer: convergence of its multi-point lights,
time to error against POV-Ray, rays per second per ray kind, scaling, and the report.

Run it with ``python -m benchmarks.speed_error --out DIR [--quick] [--docs]``.

This study measures the reference tracer itself — its light-point placement strategies,
its ray counters, its worker processes and memory — with POV-Ray as the speed anchor
(through a hand-adapted SDL, not as an implementation under test). So it lives with the
benchmarks, on the tracer's side, and may use tracer internals; ``optics_checks``, which
judges implementations only through the protocol, does not. Its predictions still come
from the checks' independent closed forms (:mod:`optics_checks.analytic`).

Modules: :mod:`.convergence` (estimator error against the closed forms),
:mod:`.timing` (renders, POV-Ray, scaling), :mod:`.report` (Markdown + JSON + PNG),
:mod:`.__main__` (the command line).
"""
