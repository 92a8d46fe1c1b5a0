"""optics-checks against hostile implementations: every misbehaviour is a failed check
with a clear one-line message, the run goes on, and a bad ``--impl`` is one line, exit 2.

Failure classes (each one an implementation below): a function that raises (also
``SystemExit``), returns the wrong shape, returns the wrong type, returns NaN, or never
returns. Negative control: the reference adapter passes the same selection.
"""

from __future__ import annotations

import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

from optics_checks import registry
from optics_checks.cli import main
from optics_checks.protocol import CAPABILITIES

#: One cheap check per capability, by capability (the NaN test below runs every check).
CHECK_OF = {"reflect": "reflection_angle", "refract": "snell_oracle",
            "fresnel": "fresnel_golden", "sample_sphere": "sampling_moments",
            "render": "render_half_vector", "render_png": "render_png_encoding",
            "render_preview": "render_preview_encoding", "intersect": "stability_sphere",
            "intersect_spawned": "stability_self_intersection",
            "solve_quadratic": "stability_quadratic", "solve_quartic": "batch_solve_quartic",
            "normalize": "stability_vectors", "occluded": "shadow_segments",
            "light_points": "light_points_stratified",
            "sphere_light_points": "light_points_sphere"}
ONE_PER_CAPABILITY = list(CHECK_OF.values())


def _png(path, w, h, bits=16):
    """A valid RGB PNG of ``w × h`` black pixels at ``path``."""
    import png

    with open(path, "wb") as f:
        png.Writer(w, h, greyscale=False, bitdepth=bits).write_array(f, [0] * (3 * w * h))


class Raising:
    name = "raising"

    def reflect(self, d, n):
        raise ZeroDivisionError("boom")

    def refract(self, d, n, eta):
        raise SystemExit(3)  # must not end the run

    def fresnel(self, c, eta):
        raise RecursionError("deep")

    def sample_sphere(self, u):
        raise MemoryError()

    def solve_quadratic(self, c):
        raise ValueError("line one\nline two \x1b[31mred")

    def intersect(self, shape, o, d):
        raise TypeError("no")

    def normalize(self, v):
        raise ArithmeticError("no")

    def render(self, path, w, h):
        raise NotImplementedError("no renderer")

    def render_png(self, path, w, h, out):
        raise PermissionError(13, "denied", out)

    def render_preview(self, path, w, h, out):
        raise OSError("disk full")

    def intersect_spawned(self, shapes, i, p, d):
        raise IndexError(i)

    def occluded(self, shapes, points, ends, light):
        raise LookupError("shape")

    def light_points(self, n, strategy, seed):
        raise KeyError(strategy)

    def sphere_light_points(self, n, strategy, seed):
        raise OverflowError("n")

    def solve_quartic(self, c):
        raise FloatingPointError("overflow")


class WrongShape:
    name = "wrong-shape"

    def reflect(self, d, n):
        return np.zeros((len(d), 2))

    def refract(self, d, n, eta):
        return np.zeros((len(d), 3))  # not a pair

    def fresnel(self, c, eta):
        return np.zeros(3)

    def sample_sphere(self, u):
        return np.zeros((3, len(u)))

    def solve_quadratic(self, c):
        return np.zeros(len(c))

    def intersect(self, shape, o, d):
        return np.zeros((len(o), 1))

    def normalize(self, v):
        return np.zeros(len(v))

    def render(self, path, w, h):
        return np.zeros((h, w))

    def render_png(self, path, w, h, out):
        _png(out, 1, 1)

    def render_preview(self, path, w, h, out):
        _png(out, w + 1, h, bits=8)

    def intersect_spawned(self, shapes, i, p, d):
        return np.zeros((len(p), 2))

    def occluded(self, shapes, points, ends, light):
        return np.zeros(len(points) + 1, dtype=bool)

    def light_points(self, n, strategy, seed):
        return np.zeros((n, 3))

    def sphere_light_points(self, n, strategy, seed):
        return np.zeros((n, 2))

    def solve_quartic(self, c):
        return np.zeros((len(c), 3))


class WrongType:
    name = "wrong-type"

    def reflect(self, d, n):
        return "reflected"

    def refract(self, d, n, eta):
        return None

    def fresnel(self, c, eta):
        return {"R": 1}

    def sample_sphere(self, u):
        return [[object()] * 3] * len(u)

    def solve_quadratic(self, c):
        return "roots"

    def intersect(self, shape, o, d):
        return None

    def normalize(self, v):
        return object()

    def render(self, path, w, h):
        return "image"

    def render_png(self, path, w, h, out):  # the image handed back, no file written
        return np.zeros((h, w, 3))

    def render_preview(self, path, w, h, out):
        return out

    def intersect_spawned(self, shapes, i, p, d):
        return [1] * len(p)

    def occluded(self, shapes, points, ends, light):
        return np.zeros(len(points))

    def light_points(self, n, strategy, seed):
        return np.zeros((n, 2), dtype=np.int64)

    def sphere_light_points(self, n, strategy, seed):
        return np.zeros((n, 3), dtype=complex)

    def solve_quartic(self, c):
        return None


class NaNs:
    """Right shapes and types, every value NaN (NaN roots are legal: "not real")."""

    name = "nan"

    def reflect(self, d, n):
        return np.full(np.shape(d), np.nan)

    def refract(self, d, n, eta):
        return np.full(np.shape(d), np.nan), np.zeros(len(d), dtype=bool)

    def fresnel(self, c, eta):
        return np.full(np.shape(c), np.nan)

    def sample_sphere(self, u):
        return np.full((len(u), 3), np.nan)

    def render(self, path, w, h):
        return np.full((h, w, 3), np.nan)

    def render_png(self, path, w, h, out):  # the image files' NaN: bytes that are no PNG
        with open(out, "wb") as f:
            f.write(b"nan")

    render_preview = render_png

    def intersect(self, shape, o, d):
        return np.full(len(o), np.nan)

    def intersect_spawned(self, shapes, i, p, d):
        return np.full(len(p), np.nan)

    def occluded(self, shapes, points, ends, light):  # a flag has no NaN: "never blocked"
        return np.zeros(len(points), dtype=bool)

    def light_points(self, n, strategy, seed):
        return np.full((n, 2), np.nan)

    def sphere_light_points(self, n, strategy, seed):
        return np.full((n, 3), np.nan)

    def solve_quadratic(self, c):
        return np.full((len(c), 2), np.nan)

    def solve_quartic(self, c):
        return np.full((len(c), 4), np.nan)

    def normalize(self, v):
        return np.full(np.shape(v), np.nan)


@pytest.mark.parametrize("cls", [Raising, WrongShape, WrongType, NaNs], ids=lambda c: c.name)
def test_every_hostile_implementation_has_every_capability(cls):
    """A capability added to the protocol but not here would skip its checks, not fail them."""
    assert [c for c in CAPABILITIES if not callable(getattr(cls, c, None))] == []


def test_one_cheap_check_per_capability():
    """Each capability has its check, which needs exactly that capability."""
    assert set(CHECK_OF) == set(CAPABILITIES)
    for cap, name in CHECK_OF.items():
        (chk,) = registry.select([name])
        assert chk.requires == {cap}, (name, chk.requires)


class Hanging:
    name = "hanging"

    def reflect(self, d, n):
        while True:  # pure-Python busy loop
            pass

    def fresnel(self, c, eta):
        time.sleep(3600)


@pytest.mark.parametrize("impl", [Raising(), WrongShape(), WrongType()],
                         ids=lambda i: i.name)
@pytest.mark.slow  # a real run
def test_misbehaving_functions_fail_their_checks_and_the_run_goes_on(impl):
    results = registry.run_checks(impl, ONE_PER_CAPABILITY, timeout=60)
    assert sorted(r.name for r in results) == sorted(ONE_PER_CAPABILITY)  # every check ran
    cap_of = {name: cap for cap, name in CHECK_OF.items()}
    for r in results:
        cap = cap_of[r.name]
        # an error, or (a valid PNG of the wrong size or kind) a failure naming the size, or
        # (render raising: a legal scene refused, checks._imaging.render_all) a failure
        assert r.status == "error" or (r.status == "failed" and "size" in r.message) or \
            (r.status == "failed" and cap == "render" and "on a legal scene" in r.message), \
            (r.name, r.status, r.message)
        assert not r.ok and "\n" not in r.message and "\x1b" not in r.message
        assert 0 < len(r.message) < 500, r.message
        assert cap in r.message, (cap, r.message)  # the verdict names the function


def test_protocol_breaks_are_named():
    by = {r.name: r for r in registry.run_checks(WrongShape(), ["reflection_angle"])}
    assert "protocol" in by["reflection_angle"].message
    assert "expected shape" in by["reflection_angle"].message


@pytest.mark.slow
def test_nan_results_fail_every_applicable_check():
    results = registry.run_checks(NaNs(), timeout=120)
    assert results and all(r.status in ("failed", "error") for r in results), [
        (r.name, r.status) for r in results if r.ok]


@pytest.mark.slow  # a real run
def test_reference_passes_the_same_selection():
    from optics_checks.adapters.reference import ReferenceAdapter

    reference = ReferenceAdapter()
    results = registry.run_checks(reference, ONE_PER_CAPABILITY, timeout=120)
    assert all(r.status == "passed" for r in results), [(r.name, r.message) for r in results]


def test_a_hanging_function_times_out_as_a_failure_and_the_run_goes_on():
    start = time.perf_counter()
    results = registry.run_checks(Hanging(), ["reflection_angle", "reflection_unit",
                                              "fresnel_golden"], timeout=0.5)
    assert time.perf_counter() - start < 120  # not the hour the sleep asks for
    assert [r.status for r in results] == ["error"] * 3
    assert all("timed out after 0.5 s" in r.message for r in results)


def test_timeout_works_off_the_main_thread():
    import threading

    box = {}
    t = threading.Thread(target=lambda: box.update(
        r=registry.run_checks(Hanging(), ["fresnel_golden"], timeout=0.5)))
    t.start()
    t.join(20)
    assert box["r"][0].status == "error" and "timed out" in box["r"][0].message


BAD_IMPLS = {
    "missing": "no_such_module_xyz:Impl",
    "import raises": "hostile_import_raises:Impl",
    "import exits": "hostile_import_exits:Impl",
    "constructor raises": "hostile_ctor:Raises",
    "bad dtype": "hostile_ctor:BadDtype",
    "property raises": "hostile_ctor:PropertyRaises",
    "no capabilities": "hostile_ctor:Nothing",
    "control characters": "bad\n\x1b[31m:x",
}


@pytest.fixture
def impl_dir(tmp_path, monkeypatch):
    (tmp_path / "hostile_import_raises.py").write_text("raise RuntimeError('at import\\nline 2')\n")
    (tmp_path / "hostile_import_exits.py").write_text("import sys\nsys.exit(5)\n")
    (tmp_path / "hostile_ctor.py").write_text(textwrap.dedent("""
        class Raises:
            def __init__(self):
                raise ValueError("cannot build")
            def reflect(self, d, n):
                return d
        class BadDtype:
            dtype = "complex128"
            def reflect(self, d, n):
                return d
        class PropertyRaises:
            @property
            def reflect(self):
                raise KeyError("reflect")
        class Nothing:
            pass
    """))
    monkeypatch.syspath_prepend(str(tmp_path))
    return tmp_path


@pytest.mark.parametrize("spec", BAD_IMPLS.values(), ids=BAD_IMPLS.keys())
def test_bad_impl_is_one_line_exit_2(impl_dir, capsys, spec):
    code = main(["run", "--impl", spec, "--only", "reflection_angle"])
    err = capsys.readouterr().err
    assert code == 2
    assert err.count("\n") == 1 and err.startswith("optics-checks: error: bad --impl")
    assert "\x1b" not in err and "Traceback" not in err


def test_argparse_errors_are_one_line(capsys):
    with pytest.raises(SystemExit) as e:
        main(["run", "--timeout", "nan"])
    err = capsys.readouterr().err
    assert e.value.code == 2 and err.count("\n") == 1 and "--timeout" in err


def test_cli_reports_a_raising_impl_as_failed_checks_exit_1(impl_dir, capsys):
    (impl_dir / "hostile_raise_impl.py").write_text(
        "def reflect(d, n):\n    raise ZeroDivisionError('x')\n")
    code = main(["run", "--impl", "hostile_raise_impl", "--only", "reflection"])
    out = capsys.readouterr().out
    assert code == 1 and "ERROR" in out and "ZeroDivisionError" in out


@pytest.mark.slow  # a real process waited out
def test_hanging_impl_in_a_real_process_is_reported_not_waited_on(impl_dir):
    (impl_dir / "hostile_hang_impl.py").write_text(
        "import time\ndef reflect(d, n):\n    time.sleep(3600)\n")
    start = time.perf_counter()
    p = subprocess.run([sys.executable, "-m", "optics_checks", "run", "--impl",
                        "hostile_hang_impl", "--only", "reflection", "--timeout", "1"],
                       capture_output=True, text=True, timeout=120, cwd=impl_dir)
    assert p.returncode == 1, p.stderr
    assert "timed out after 1 s" in p.stdout and "Traceback" not in p.stderr
    assert time.perf_counter() - start < 600  # not the hour the sleep asks for
