"""sampling.py 739, argued equivalent in benchmarks/mutation.py's VERDICTS (docs/function-checks.md
§4, twelfth stop): POV-Ray's grid weights with ``hi - lo < 1`` for ``<= 1`` split a
two-point region into two one-point regions, which add share/4 twice to each end instead of
share/2 once. Every share is a power of two and every weight a sum of at most log2(n) of
them, so both sums are exact: the same bits for every n the format allows (tried here for
n = 1 … 512 and at 1,000, 4,097, 65,535 and 65,536, the largest grid axis a scene can give:
limits.MAX_LIGHT_POINTS). The control: 761 (the one-point shortcut taken at n = 2) changes
the weights."""

from __future__ import annotations

import numpy as np
import pytest

from benchmarks import mutation as M
from benchmarks import mutation_sizes as S
from reference_tracer import sampling

SIZES = (*range(1, 513), 1000, 4097, 65535, 65536)


def _weights(mod):
    return [mod.povray_grid_weights(n) for n in SIZES]


def test_the_split_of_two_point_regions_gives_the_same_weights():
    by_id = {m.id: m for m in M.enumerate_mutants()}
    m = by_id[739]
    assert M.VERDICTS[m.key()][0] == "equivalent"
    got = _weights(S._module(m, "sampling_r17_739", "reference_tracer"))
    for n, a, b in zip(SIZES, _weights(sampling), got, strict=True):
        assert a.dtype == b.dtype and a.tobytes() == b.tobytes(), n
    ctl = S._module(by_id[761], "sampling_r17_761", "reference_tracer")
    assert not np.array_equal(ctl.povray_grid_weights(2), sampling.povray_grid_weights(2))


@pytest.mark.slow  # a render-group check run on the mutant; the weights test above stays quick
def test_the_two_point_shortcut_fails_the_two_point_grid_tube(monkeypatch):
    """761 (``if n == 2`` for ``if n == 1``: a two-point axis weighted 1, 0) fails
    render_area_light's 2-point grid tube (its half-lit shadow of the ball)."""
    from optics_checks import run_checks
    from optics_checks.adapters.reference import ReferenceAdapter
    from reference_tracer.lights import area

    m = {m.id: m for m in M.enumerate_mutants()}[761]
    monkeypatch.setattr(area, "povray_grid_weights",
                        S._module(m, "sampling_r17_761b", "reference_tracer").povray_grid_weights)
    (r,) = run_checks(ReferenceAdapter(), ["render_area_light"])
    assert r.status == "failed" and "2-point grid tube" in r.message, r.message
