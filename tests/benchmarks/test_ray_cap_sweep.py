"""benchmarks/ray_cap_sweep.py's command line: a cap that is neither named nor a number is
refused with one line naming it, before anything renders."""

from __future__ import annotations

import pytest

from benchmarks import ray_cap_sweep


def test_an_unknown_cap_is_refused_with_exit_status_2(capsys):
    with pytest.raises(SystemExit) as exc:
        ray_cap_sweep.main(["double,twice"])
    assert exc.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err[-1].endswith("caps: 'twice' is not one of double, half, plus1, unbounded or a "
                            "whole number")



def test_recordings_are_compared_by_name_bits_and_shape(tmp_path):
    import numpy as np

    from benchmarks.mutation_render import compare_recordings

    ref, got = tmp_path / "ref", tmp_path / "got"
    ref.mkdir(), got.mkdir()
    img = np.linspace(0.0, 2.0, 12).reshape(2, 2, 3)
    for d in (ref, got):
        np.save(d / "same.npy", img)
        np.save(d / "shape.npy", img)
    np.save(ref / "bits.npy", img)
    np.save(got / "bits.npy", img + np.where(np.arange(12).reshape(2, 2, 3) == 5, 1e-15, 0.0))
    np.save(got / "shape.npy", img[:1])
    np.save(ref / "only_ref.npy", img)
    cmp = compare_recordings(ref, got)
    assert cmp["images"] == 3 and cmp["only_reference"] == 1 and cmp["only_mutant"] == 0
    assert cmp["differ"] == ["bits.npy", "shape.npy"] and cmp["max_abs"] == float("inf")
    np.save(got / "shape.npy", img)
    cmp = compare_recordings(ref, got)
    assert cmp["differ"] == ["bits.npy"] and 0 < cmp["max_abs"] <= 2e-15
    assert cmp["max_rel"] == cmp["max_abs"] / 2.0
