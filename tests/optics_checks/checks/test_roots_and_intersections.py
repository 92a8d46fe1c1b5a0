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
    rows = sum(R.PER_KIND * R.WEIGHT.get(k, 1) for k in R.KINDS) + len(R.FOUND)
    assert coeffs.shape == (rows, 5)
    assert set(kinds) == set(R.KINDS) | {f"found-{label}" for label, _ in R.FOUND}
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


def _table_of(data, tmp_path, monkeypatch):
    """R._table on a rewritten copy of the stored corpus."""
    import json

    path = tmp_path / "corpus.json"
    path.write_text(json.dumps(data), encoding="utf-8")
    monkeypatch.setattr(R, "DATA", path)
    R._table.cache_clear()
    try:
        return R._table("float64")
    finally:
        R._table.cache_clear()


def _stored():
    import json

    return json.loads(R.DATA.read_text(encoding="utf-8"))


@pytest.mark.parametrize("change", ["seed", "kinds", "coefficient 1e-10"])
def test_a_changed_generator_makes_the_stored_corpus_stale(change, tmp_path, monkeypatch):
    data = _stored()
    if change == "seed":  # the stored rows no longer come from the stored seed
        data["seed"] += 1
    elif change == "kinds":
        data["kinds"][0] = "simple"
    else:  # a generator drifting by 1e-10 in one coefficient: 100 times the tolerance
        data["coeffs"][5][2] *= 1 + 1e-10
    with pytest.raises(RuntimeError, match="stale"):
        _table_of(data, tmp_path, monkeypatch)


def test_last_bit_drift_between_cpus_is_not_stale(tmp_path, monkeypatch):
    # numpy's SIMD power moved 21 rows by up to 4.6e-15 between an Intel and an AMD
    # machine; a drift of 1e-14 in one coefficient keeps the stored rows, bit for bit
    data = _stored()
    data["coeffs"][5][2] *= 1 + 1e-14
    stored_row = list(data["coeffs"][5])
    coeffs, _, _ = _table_of(data, tmp_path, monkeypatch)
    assert coeffs[5].tolist() == stored_row
