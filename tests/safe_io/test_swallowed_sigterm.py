"""A SIGTERM whose exception a library swallows still stops every output and the command's
success (safe_io.signals): the handler records its arrival, write_together refuses to
commit after it, and the block ends in Terminated. Real signals, sent to this process."""

from __future__ import annotations

import os
import signal
import time

import pytest

from safe_io.signals import Terminated, raise_if_terminated, sigterm_raises
from safe_io.write import write_together


def _swallowed_sigterm() -> None:
    """Send SIGTERM to this process inside a bare ``except``, as a careless library would."""
    try:
        os.kill(os.getpid(), signal.SIGTERM)
        for _ in range(1000):  # the handler runs at the next bytecode boundary
            time.sleep(0.001)
    except BaseException:  # noqa: BLE001 - the swallowing under test
        pass


def test_write_together_refuses_after_a_swallowed_sigterm(tmp_path):
    a, b = tmp_path / "a.txt", tmp_path / "b.txt"
    a.write_text("old a")
    b.write_text("old b")
    with pytest.raises(Terminated):
        with sigterm_raises():
            _swallowed_sigterm()
            write_together([(a, lambda f: f.write("new a"), "w"),
                            (b, lambda f: f.write("new b"), "w")])
    assert (a.read_text(), b.read_text()) == ("old a", "old b")
    assert sorted(os.listdir(tmp_path)) == ["a.txt", "b.txt"]  # no temporary file left


def test_a_swallowed_sigterm_ends_the_block_in_terminated():
    with pytest.raises(Terminated):
        with sigterm_raises():
            _swallowed_sigterm()  # the block then finishes as if nothing happened


def test_what_a_swallowed_sigterm_became_is_reported_as_terminated():
    with pytest.raises(Terminated) as info:
        with sigterm_raises():
            _swallowed_sigterm()
            raise ImportError("numpy._core.multiarray failed to import")  # import_array's
    assert isinstance(info.value.__cause__, ImportError)


def test_the_mark_does_not_outlive_its_block(tmp_path):
    with pytest.raises(Terminated):
        with sigterm_raises():
            _swallowed_sigterm()
    raise_if_terminated()  # outside any block: nothing arrived
    with sigterm_raises():  # a new block starts clean
        write_together([(tmp_path / "c.txt", lambda f: f.write("c"), "w")])
    assert (tmp_path / "c.txt").read_text() == "c"


def test_lab_exits_143_when_a_sigterm_broke_the_plot_import(tmp_path, monkeypatch, capsys):
    """The tenth stop's race: SIGTERM during matplotlib's import came back as an ImportError,
    the plot was dropped as 'matplotlib is not installed', and the command exited 0 with
    the JSON file new and the plot old. Now: 143, one line, both files old."""
    from optics_checks.lab import cli, plots

    def broken_plot_writer(*args, **kwargs):
        _swallowed_sigterm()
        raise plots.PlotUnavailable("matplotlib is not installed; no plot written")

    monkeypatch.setattr(plots, "plot_writer", broken_plot_writer)
    csv = tmp_path / "c.csv"
    csv.write_text("critical_deg,critical_err_deg\n41.5,0.5\n41.9,0.5\n41.2,0.5\n")
    (tmp_path / "p.png").write_bytes(b"old plot")
    (tmp_path / "j.json").write_bytes(b"old json")
    code = cli.main(["critical", str(csv), "--plot", str(tmp_path / "p.png"),
                     "--json-file", str(tmp_path / "j.json")])
    err = capsys.readouterr().err
    assert code == 143, err
    assert err.count("\n") == 1 and ": terminated; no output written" in err, err
    assert (tmp_path / "p.png").read_bytes() == b"old plot"
    assert (tmp_path / "j.json").read_bytes() == b"old json"
    assert sorted(os.listdir(tmp_path)) == ["c.csv", "j.json", "p.png"]
