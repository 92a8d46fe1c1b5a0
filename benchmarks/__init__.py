"""Benchmarks of the reference tracer (timings live here, never in timed tests).

``python benchmarks/bench_reference.py``: every ratio of issue 17 (wall and CPU
against POV-Ray, peak RSS, symmetric time to POV-Ray's 10×10 error; docs/speed.md);
``python -m benchmarks.speed_error --out DIR``: the speed-against-error study.
"""
