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

