"""benchmarks/check_cpu.py: each check's CPU-seconds in one process (timings only)."""

from __future__ import annotations

from benchmarks import check_cpu


def test_lists_the_checks_run_and_their_statuses(capsys):
    assert check_cpu.main(["--only", "fresnel_energy,snell_law", "--top", "5"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert {line.split()[0] for line in out[:2]} == {"fresnel_energy", "snell_law"}
    assert out[-1].startswith("2 checks: ") and out[-1].endswith("2 passed")


def test_an_unknown_check_or_implementation_is_one_line_and_status_2(capsys):
    for argv in (["--only", "nonexistent"], ["--impl", "no_such_module_here"]):
        assert check_cpu.main(argv) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and err.startswith("check_cpu: "), err
