"""The quartic corpus and the random-ray intersections: stored oracle data is current, the
reference passes, root-dropping and radius-confusing variants fail."""

from __future__ import annotations

import numpy as np
import pytest

from optics_checks import run_checks
from optics_checks.adapters.reference import ReferenceAdapter
from optics_checks.checks import roots as R


@pytest.mark.parametrize("dtype", ["float64", "float32"])
def test_stored_clusters_are_the_oracles(dtype):
    coeffs, _, stored = R._table(dtype)
    rows = [0, 61, 130, 191]
    fresh = R.exact_clusters(coeffs[rows], np.dtype(dtype))
    for i, cl in zip(rows, fresh, strict=True):
        again = [R._decode(c) for c in cl]
        assert [(c["m"], c["real"], c["exact_real"]) for c in again] == \
            [(c["m"], c["real"], c["exact_real"]) for c in stored[i]]
        for a, b in zip(again, stored[i], strict=True):
            assert abs(a["centre"] - b["centre"]) <= 1e-30 * (1 + abs(b["centre"]))


def test_corpus_regenerates_from_its_seed():
    coeffs, kinds = R.corpus()
    assert coeffs.shape == (len(R.KINDS) * R.PER_KIND, 5) and set(kinds) == set(R.KINDS)
    assert np.all(coeffs[:, 0] == 1.0)


def test_a_quartic_that_loses_tangent_roots_fails_the_corpus():
    class LosesDoubles(ReferenceAdapter):
        def solve_quartic(self, coeffs):
            r = np.array(super().solve_quartic(coeffs))
            for row in r:  # drops both copies of any repeated root
                vals, counts = np.unique(row[np.isfinite(row)], return_counts=True)
                row[np.isin(row, vals[counts > 1])] = np.inf
            return r

    (res,) = run_checks(LosesDoubles(), ["roots_quartic_corpus"])
    assert res.status == "failed" and "dropped root" in str(res.counterexample)


def test_disk_with_radius_squared_confused_fails_random_rays():
    class UnitDisk(ReferenceAdapter):
        def intersect(self, shape, origins, directions):
            if shape["shape"] == "disk":
                shape = dict(shape, radius=1.0)  # r² taken as r/r
            return super().intersect(shape, origins, directions)

    (res,) = run_checks(UnitDisk(), ["intersect_random_rays"])
    assert res.status == "failed" and res.counterexample["shape"] == "disk"


def test_a_changed_generator_makes_the_stored_corpus_stale(tmp_path, monkeypatch):
    import json

    data = json.loads(R.DATA.read_text(encoding="utf-8"))
    data["seed"] += 1  # the stored rows no longer come from the stored seed
    path = tmp_path / "corpus.json"
    path.write_text(json.dumps(data), encoding="utf-8")
    monkeypatch.setattr(R, "DATA", path)
    R._table.cache_clear()
    try:
        with pytest.raises(RuntimeError, match="stale"):
            R._table("float64")
    finally:
        R._table.cache_clear()
