"""sampling.py 732 (vecs24, twelfth stop), accuracy-only in benchmarks/mutation.py's
VERDICTS: the Fibonacci lattice's y = frac(i·φ) for frac(i/φ). The two are equal in exact
arithmetic (φ = 1 + 1/φ, so i·φ = i + i/φ); in floating point i·φ rounds at a magnitude
φ² times larger. Measured here for n = 1 … 2048, 4096, 10,000, 65,535 and 65,536 (the
largest grid axis a scene allows): every point moves by at most 0.038 of
light_points_fibonacci's step tolerance 64u(1 + n) (3.4e-13 at n = 1275), so a step, the
difference of two points, by at most 0.076 of it."""

from __future__ import annotations

import numpy as np

from benchmarks import mutation as M
from benchmarks import mutation_sizes as S
from reference_tracer import sampling

SIZES = (*range(1, 2049), 4096, 10_000, 65_535, 65_536)


def test_frac_i_phi_moves_the_points_well_inside_the_step_tolerance():
    m = {m.id: m for m in M.enumerate_mutants()}[732]
    assert M.VERDICTS[m.key()][0] == "accuracy"
    mod = S._module(m, "sampling_r18_732", "reference_tracer")
    u, worst, moved = 2.0 ** -53, 0.0, 0
    for n in SIZES:
        a = sampling.square_points(n, "fibonacci", np.random.default_rng(n))
        b = mod.square_points(n, "fibonacci", np.random.default_rng(n))
        d = np.mod(b - a, 1.0)
        d = np.minimum(d, 1.0 - d).max()
        moved += int(d > 0)
        worst = max(worst, d / (64.0 * u * (1.0 + n)))
    assert moved > 0 and worst <= 0.04, worst
