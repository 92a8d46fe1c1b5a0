"""Declared dependency floors are real: the code runs on them.

``scripts/test.sh`` (CI) reinstalls the declared mpmath floor exactly, checks that it is
what Python imports, and reruns this module and the tests that use mpmath: a green CI
proves the floor.
"""

from __future__ import annotations

import inspect
import os
import re
import subprocess
import sys
import tomllib
from pathlib import Path

import mpmath
import pytest

PYPROJECT = Path(__file__).resolve().parents[1] / "pyproject.toml"


def _floor(name: str) -> tuple[int, ...]:
    deps = tomllib.loads(PYPROJECT.read_text(encoding="utf-8"))["project"]["dependencies"]
    for d in deps:
        m = re.fullmatch(rf"{name}>=([0-9.]+)", d.replace(" ", ""))
        if m:
            return tuple(int(x) for x in m.group(1).split("."))
    raise AssertionError(f"no {name}>= floor in pyproject.toml")


def _version(v: str) -> tuple[int, ...]:
    return tuple(int(x) for x in re.findall(r"\d+", v)[:3])


def test_mpmath_has_what_the_stability_oracle_uses():
    # optics_checks/stability/oracle.py calls polyroots(..., asc=True): new in mpmath 1.4
    assert "asc" in inspect.signature(mpmath.polyroots).parameters
    assert _version(mpmath.__version__) >= _floor("mpmath")


def test_mpmath_floor_is_at_least_the_first_release_with_asc():
    assert _floor("mpmath") >= (1, 4)


def test_mpmath_runs_on_the_declared_gmp_backend():
    # gmpy2 is declared for speed alone (docs/test-time.md); mpmath falls back to Python
    # integers without it, or when MPMATH_NOGMPY is set, and then every oracle is ~3x slower
    import gmpy2

    assert _version(gmpy2.version()) >= _floor("gmpy2")
    if "MPMATH_NOGMPY" in os.environ:
        pytest.skip("MPMATH_NOGMPY is set: mpmath uses Python integers by request")
    assert mpmath.libmp.BACKEND == "gmpy"


#: Every kind of mpmath work the oracles do (polyroots at the wide rule's precisions, the
#: exact refraction and Fresnel boxes, the torus's crossings), printed as exact reprs.
_ORACLE_DIGITS = r"""
import hashlib, mpmath, numpy as np
from optics_checks import oracle
from optics_checks import shapes
from optics_checks.exact import vec, vunit
from optics_checks.stability import oracle as O
out = [mpmath.libmp.BACKEND]
for eps in (1e-160, 1e-40, 3e-8, 0.5):
    out.append(repr(O.poly_roots((1.0, -1.25, -(eps * eps), 1.25 * (eps * eps), 0.0))))
out.append(repr(O.poly_roots((1.0, -4.0, 6.0, -4.0, 1.0 + 2.0 ** -40))))
rng = np.random.default_rng(7)
d = rng.normal(size=(64, 3)); n = rng.normal(size=(64, 3))
n *= -np.sign(np.sum(d * n, axis=1))[:, None]
eta = rng.uniform(0.4, 2.5, size=64)
out.append(repr([a.tobytes().hex() for a in oracle.refract_exact(d, n, eta)]))
cos_i = rng.uniform(0.0, 1.0, size=64)
out.append(repr([a.tobytes().hex() for a in oracle.fresnel_exact(cos_i, eta)]))
torus = {"shape": "torus", "center": [0.1, -0.2, 0.3], "axis": [0.2, 1.0, 0.1],
         "major_radius": 2.0, "minor_radius": 0.5}
with mpmath.workdps(60):
    for o, dd in (([-5.0, 0.01, 0.2], [1.0, 0.0, 0.0]), ([0.3, 4.0, 0.1], [0.0, -1.0, 0.05])):
        out.append(repr(shapes.crossings(torus, vec(o), vunit(vec(dd)))))
print(out[0], hashlib.sha256("\n".join(out[1:]).encode()).hexdigest())
"""


@pytest.mark.slow  # two fresh interpreters
def test_the_oracles_digits_do_not_depend_on_mpmaths_backend():
    # the backend changes how mpmath's integers are held, never a rounded result: the same
    # digits from GMP and from Python integers, so verdicts cannot depend on gmpy2
    runs = {}
    for nogmpy in (False, True):
        env = {k: v for k, v in os.environ.items() if k != "MPMATH_NOGMPY"}
        if nogmpy:
            env["MPMATH_NOGMPY"] = "1"
        out = subprocess.run([sys.executable, "-c", _ORACLE_DIGITS], env=env, check=True,
                             capture_output=True, text=True, cwd=PYPROJECT.parent).stdout.split()
        runs[out[0]] = out[1]
    assert set(runs) == {"gmpy", "python"}
    assert runs["gmpy"] == runs["python"]
