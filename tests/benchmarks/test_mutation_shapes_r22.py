"""The sixteenth stop's shape survivors (docs/function-checks.md §4): 1570 (Rectangle.roots,
the placeholder of a non-finite t 0 → 1) accuracy-only of size 0, argued in
docs/data/mutation-functions-argued.jsonl (1350 is killed by ``render_plane_medium``'s
cylinder water, tests/optics_checks/render/test_solid_parts_and_sizes.py).

1570 moves the point whose (u, v) decide ``inside`` from ``o`` to ``o + d`` on rows whose
``t`` is not finite. Where ``n·d = 0`` ``inside`` is false either way; where
``t = (offset − n·o)/(n·d)`` overflows, ``+inf`` comes back +inf in both (``inside`` or
not), and ``−inf`` may come back as ``+inf`` (or the reverse). Every reader of a shape's
roots in reference_tracer takes a root through ``r > t_min ≥ 0``, ``0 < r < t_max``,
``0 < r ≤ near`` or ``isfinite``, for which ``−inf``, ``+inf`` and NaN are alike: no root.
The rays here are aimed at the overflow: nearly parallel to the rectangle's plane
(``n·d`` of 1e-310, 5e-324, or 1e-300 which does not overflow), origins projecting inside
and outside it, at both signs.
"""

from __future__ import annotations

import numpy as np
import pytest
from bitwise import same_bits

from benchmarks import mutation as M
from benchmarks import mutation_sizes as S
from reference_tracer.object_tests import count_within, first_positive
from reference_tracer.shapes import rectangle


@pytest.fixture(scope="module")
def by_id():
    return {m.id: m for m in M.enumerate_mutants()}


def _rays(rng, n=6000):
    o = np.stack([rng.uniform(-0.5, 1.5, n), rng.uniform(-0.5, 1.5, n),
                  rng.choice([-1.0, 1.0], n) * 10.0 ** rng.uniform(-3, 3, n)])
    lateral = rng.normal(size=(2, n))
    lateral /= np.linalg.norm(lateral, axis=0)
    dz = rng.choice([-1.0, 1.0], n) * rng.choice([1e-310, 5e-324, 1e-300, 0.0, 0.5], n)
    d = np.stack([lateral[0], lateral[1], dz])
    return o, d


def test_1570_changes_only_the_sign_of_infinite_roots_which_no_reader_tells_apart(by_id):
    m = by_id[1570]
    assert m.scope == "Rectangle.roots"
    verdict, reason = M.VERDICTS[m.key()]
    assert verdict == "accuracy" and "test_mutation_shapes_r22.py" in reason
    mod = S._module(m, "shapes_r22_1570", "reference_tracer.shapes")
    rng = np.random.default_rng(1570)
    shapes = [(rectangle.Rectangle(c, e1, e2), mod.Rectangle(c, e1, e2)) for c, e1, e2 in (
        ((0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0)),
        ((0.0, 0.0, 0.0), (0.0, 1.0, 0.0), (1.0, 0.0, 0.0)),
        ((-0.5, 0.25, 0.0), (2.0, 0.0, 0.0), (0.0, 0.5, 0.0)))]
    moved = 0
    for real, mut in shapes:
        o, d = _rays(rng)
        with np.errstate(all="ignore"):
            a, b = real.roots(o, d), mut.roots(o, d)
        assert np.array_equal(np.isfinite(a), np.isfinite(b))
        fin = np.isfinite(a)
        assert same_bits(a[fin], b[fin])  # every finite root the same bits
        diff = ~((a == b) | (np.isnan(a) & np.isnan(b)))
        assert np.all(np.isinf(a[diff]) & np.isinf(b[diff]) & (a[diff] != b[diff]))
        moved += int(diff.sum())
        # the readers: nearest root beyond t_min, crossings within (0, t_max)
        tm = rng.choice([0.5, 1.0, 1e3, np.inf], o.shape[1])
        for t_min in (0.0, 1e-9):
            assert same_bits(first_positive(a, t_min), first_positive(b, t_min))
        assert np.array_equal(count_within(a, tm), count_within(b, tm))
        assert np.array_equal((a > 0.0) & (a <= 1e-4), (b > 0.0) & (b <= 1e-4))
    assert moved > 0  # the rays reach the change (an infinite root's sign)
