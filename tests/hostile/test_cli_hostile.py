"""Hostile command lines and output paths for ``reference-tracer``.

Classes: argparse errors (one line), options past the documented limits, outputs that
are devices, FIFOs, symlinks, directories or the same file twice, a failing second
output (nothing written), a legal long file name, Ctrl-C and SIGTERM (one line,
130/143, nothing left behind).
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from terminal import terminal_sigint

from reference_tracer.cli import main
from reference_tracer.image import OutputError, atomic_write, write_together

from .harness import ACCEPTED, REJECTED, TINY_SCENE, command_outcome

TINY = TINY_SCENE



@pytest.fixture
def wd(tmp_path):
    (tmp_path / "tiny.toml").write_text(TINY)
    (tmp_path / "keep.png").write_bytes(b"old contents")
    return tmp_path


def run(wd, *argv):
    return command_outcome(main, ["render", "tiny.toml", *argv], wd, "reference-tracer",
                           expect_written=())


@pytest.mark.parametrize("argv,message", [
    (["--bogus"], "unrecognized arguments: --bogus"),
    (["--width"], "argument --width: expected one argument"),
    (["--width", "abc"], "expected an integer from 1 to 16384, got 'abc'"),
    (["--width", "9" * 5000], "expected an integer from 1 to 16384"),
    (["--width", "16385"], "got 16385"),
    (["--depth", "1000000"], "expected an integer from 1 to 256, got 1000000"),
    (["--workers", "100000"], "expected an integer from 1 to 256"),
    (["--width", "\x1b[2J"], "got '\\x1b[2J'"),
    (["--width", "16384", "--height", "16384"], "pixels is over the limit of 16,777,216"),
])
def test_bad_options_are_one_line_exit_2(wd, argv, message):
    out = run(wd, *argv)
    assert out.kind == REJECTED, out.detail
    assert message in out.detail


@pytest.mark.parametrize("target,message", [
    ("/dev/null", "is a character device; refusing to replace it"),
    ("fifo", "is a FIFO; refusing to replace it"),
    ("link.png", "is a symbolic link; refusing to replace it"),
    ("dir", "is a directory; refusing to replace it"),
    ("nodir/x.png", "directory 'nodir' does not exist"),
])
def test_non_regular_outputs_are_refused(wd, target, message):
    os.mkfifo(wd / "fifo")
    os.symlink(wd / "keep.png", wd / "link.png")
    (wd / "dir").mkdir()
    for option in ("-o", "--preview", "--stats-json"):
        out = run(wd, *(["-o", "out.png"] if option != "-o" else []), option, target)
        assert out.kind == REJECTED and message in out.detail, (option, out.detail)
        assert not (wd / "out.png").exists()
    assert (wd / "keep.png").read_bytes() == b"old contents"
    assert Path("/dev/null").is_char_device()


def test_same_file_twice_is_refused(wd):
    out = run(wd, "-o", "a.png", "--preview", "./a.png")
    assert out.kind == REJECTED and "name the same file" in out.detail


def test_a_failing_output_leaves_none_written(wd, monkeypatch):
    """--stats-json fails while being written: neither PNG may appear."""
    import reference_tracer.stats as stats

    def broken(self):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(stats.RenderStats, "as_dict", broken)
    out = run(wd, "-o", "keep.png", "--preview", "p.png", "--stats-json", "s.json")
    assert out.kind == REJECTED and "No space left on device" in out.detail
    assert (wd / "keep.png").read_bytes() == b"old contents"
    assert not (wd / "p.png").exists() and not (wd / "s.json").exists()


def test_write_together_is_all_or_none_and_cleans_up(tmp_path):
    (tmp_path / "a").write_text("old a")

    def fail(f):
        f.write("partial")
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        write_together([(tmp_path / "a", lambda f: f.write("new a"), "w"),
                        (tmp_path / "b", fail, "w")])
    assert sorted(os.listdir(tmp_path)) == ["a"]
    assert (tmp_path / "a").read_text() == "old a"


def test_replaced_file_keeps_its_permissions(tmp_path):
    p = tmp_path / "out.txt"
    p.write_text("old")
    p.chmod(0o640)
    atomic_write(p, lambda f: f.write("new"), mode="w")
    assert p.read_text() == "new" and (p.stat().st_mode & 0o777) == 0o640


def test_atomic_write_itself_refuses_a_symlink(tmp_path):
    target = tmp_path / "victim"
    target.write_text("precious")
    os.symlink(target, tmp_path / "out")
    with pytest.raises(OutputError, match="symbolic link"):
        atomic_write(tmp_path / "out", lambda f: f.write("x"), mode="w")
    assert target.read_text() == "precious"
    assert sorted(os.listdir(tmp_path)) == ["out", "victim"]


def test_legal_long_name_works(wd):
    name = "x" * 251 + ".png"  # 255 bytes: the longest legal name
    out = command_outcome(main, ["render", "tiny.toml", "-q", "-o", name], wd,
                          "reference-tracer", expect_written=(name,))
    assert out.kind == ACCEPTED, out.detail


def test_success_writes_all_outputs(wd):
    out = command_outcome(main, ["render", "tiny.toml", "-q", "-o", "o.png", "--preview",
                                 "p.png", "--stats-json", "s.json"], wd, "reference-tracer",
                          expect_written=("o.png", "p.png", "s.json"))
    assert out.kind == ACCEPTED, out.detail


SLOW = TINY.replace("width = 4", "width = 400").replace("height = 3", "height = 300") + """
[[lights]]
type = "sphere"
center = [0, -5, 6]
radius = 0.5
samples = 16000
"""


def _wait_for_sigterm_handler(pid: int, timeout: float = 120.0) -> None:
    """Until the CLI has installed its SIGTERM handler (Linux: bit 15 of SigCgt)."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("SigCgt:") and int(line.split()[1], 16) & (1 << 14):
                return
        time.sleep(0.05)
    raise AssertionError("the CLI never installed its SIGTERM handler")


@pytest.mark.parametrize("sig,code,word", [(signal.SIGINT, 130, "interrupted"),
                                          (signal.SIGTERM, 143, "terminated")])
@pytest.mark.parametrize("workers", ["1", pytest.param("2", marks=pytest.mark.slow)])  # 2: a pool
def test_interrupt_is_one_line_and_leaves_nothing(tmp_path, sig, code, word, workers):
    """Ctrl-C reaches the whole process group (workers too), as a terminal sends it."""
    (tmp_path / "slow.toml").write_text(SLOW)
    exe = Path(sys.executable).with_name("reference-tracer")
    p = subprocess.Popen([str(exe), "render", "slow.toml", "-o", "o.png", "--preview", "p.png",
                          "--stats-json", "s.json", "--workers", workers, "-q"], cwd=tmp_path,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         start_new_session=True, preexec_fn=terminal_sigint)
    try:
        _wait_for_sigterm_handler(p.pid)  # under load, imports alone can take seconds
        time.sleep(2.0)  # rendering (and the pool's workers) started
        assert p.poll() is None, "the render finished before the signal: make SLOW slower"
        os.killpg(p.pid, sig)
        out, err = p.communicate(timeout=60)
    finally:  # a failed assertion leaves no process or open pipe behind
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGKILL)
            p.communicate()
    time.sleep(0.3)  # workers gone
    assert p.returncode == code
    assert err == f"reference-tracer: {word}; no output written\n"
    assert sorted(os.listdir(tmp_path)) == ["slow.toml"]
