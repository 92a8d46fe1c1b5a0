"""The exact helpers and the shape oracles' frames give the operators' own roundings.

``optics_checks.exact`` calls mpmath's libmp functions on the raw values (no operator
dispatch, no intermediate objects), and a shape oracle's ``frame`` moves the shape's part
of ``crossings`` out of it; both must round exactly as the plain expressions do, at any
working precision, or every oracle table would change in its last digits.
"""

from __future__ import annotations

import numpy as np
import pytest
from mpmath import mp, mpc, mpf

from optics_checks import exact as E
from optics_checks import shapes as oracles


def _plain(name, *args):
    """The expression each helper stands for, with the mpf operators."""
    a, b = args
    return {"vdot": lambda: a[0] * b[0] + a[1] * b[1] + a[2] * b[2],
            "vsub": lambda: [x - y for x, y in zip(a, b, strict=True)],
            "vadd": lambda: [x + y for x, y in zip(a, b, strict=True)],
            "vmul": lambda: [a * x for x in b]}[name]()


@pytest.mark.parametrize("dps", [10, 15, 30, 50, 120])
def test_the_helpers_round_as_the_operators(dps):
    rng = np.random.default_rng(dps)
    with mp.workdps(dps):
        for _ in range(300):
            f = rng.normal(size=3) * 10.0 ** rng.integers(-300, 300, 3)
            a = E.vec(f)
            assert repr(a) == repr([mpf(float(x)) for x in f])
            b = [x / 3 for x in E.vec(rng.normal(size=3))]
            for name in ("vdot", "vsub", "vadd"):
                assert repr(getattr(E, name)(a, b)) == repr(_plain(name, a, b)), name
            for s in (b[0], -1, 2, mp.pi):
                assert repr(E.vmul(s, a)) == repr(_plain("vmul", s, a))


def test_anything_but_mpf_takes_the_operators():
    with mp.workdps(30):
        a, b = [mpc(1, 2), mpf(1) / 3, 3], E.vec([0.5, -2.0, 7.0])
        for name in ("vdot", "vsub", "vadd"):
            assert repr(getattr(E, name)(a, b)) == repr(_plain(name, a, b))
            assert repr(getattr(E, name)(b, a)) == repr(_plain(name, b, a))
        assert repr(E.vmul(mpc(0, 1), b)) == repr(_plain("vmul", mpc(0, 1), b))
        with pytest.raises(ValueError):
            E.vsub(b, b[:2])


@pytest.mark.parametrize("kind", sorted(oracles.ORACLES))
def test_a_frame_gives_the_crossings_computed_without_it(kind):
    # (one frame serves every line: a crossings that changed its frame's lists would
    # answer the later lines differently from a frame of its own)
    spec = oracles.oracle(kind)
    rng = np.random.default_rng(sum(map(ord, kind)))
    met = 0
    for dps in (30, 50):
        with mp.workdps(dps):
            for _ in range(4):
                size = 10.0 ** rng.uniform(-3, 3)
                shape = spec.draw(size, rng.normal(size=3) * size, rng)
                frame = spec.frame(shape)
                for _ in range(6):
                    at = np.asarray(shape_point(shape), dtype=np.float64)
                    o = at + 3 * size * rng.normal(size=3)
                    d = E.vunit(E.vec(at + 0.3 * size * rng.normal(size=3) - o))
                    o = E.vec(o)
                    got = spec.crossings(shape, o, d, frame)
                    assert repr(got) == repr(spec.crossings(shape, o, d))
                    assert repr(oracles.crossings(shape, o, d, frame)) == repr(got)
                    met += bool(got)
    assert met >= 4  # lines that meet the shape: the comparison is not vacuous


def shape_point(shape):
    """A point of the shape's own size (its first position-like field)."""
    for key in ("center", "corner", "base", "point"):
        if key in shape:
            return shape[key]
    return [0.0, 0.0, 0.0]
