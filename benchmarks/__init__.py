"""Benchmarks of the reference tracer (timings live here, never in timed tests).

``python benchmarks/bench_reference.py``: whole-process wall time against POV-Ray;
``python -m benchmarks.speed_error --out DIR``: the speed-against-error study.
"""
