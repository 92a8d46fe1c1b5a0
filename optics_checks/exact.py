"""Exact arithmetic for the oracles: the working precision and 3-vectors of mpf.

The oracles (:mod:`optics_checks.stability.oracle`, :mod:`optics_checks.shapes`) take the
float inputs an implementation received, convert them exactly with :func:`vec`, and
compute in :data:`DIGITS` decimal digits (``mp.workdps(DIGITS)``).
"""

from __future__ import annotations

from collections.abc import Sequence

from mpmath import mp, mpf
from mpmath.libmp import mpf_add as _add
from mpmath.libmp import mpf_mul as _mul

from .oracle import DIGITS  # noqa: F401  (one working precision for every oracle)

Vec = list  # a 3-list of mpf


def vec(a: Sequence[float]) -> Vec:
    """Exact mpf copy of a float 3-vector."""
    return [mpf(float(x)) for x in a]


def vdot(a: Vec, b: Vec):
    try:  # mpf throughout: mpmath's own mpf_mul/mpf_add at the context's precision and
        # rounding, as ``a[0] * b[0] + a[1] * b[1] + a[2] * b[2]`` calls them, without
        # the wrapper objects of the intermediate results
        a0, a1, a2, b0, b1, b2 = (a[0]._mpf_, a[1]._mpf_, a[2]._mpf_, b[0]._mpf_,
                                  b[1]._mpf_, b[2]._mpf_)
    except AttributeError:  # an mpc or a plain number among them
        return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
    prec, rnd = mp._prec_rounding
    return mp.make_mpf(_add(_add(_mul(a0, b0, prec, rnd), _mul(a1, b1, prec, rnd), prec, rnd),
                            _mul(a2, b2, prec, rnd), prec, rnd))


def vsub(a: Vec, b: Vec) -> Vec:
    return [x - y for x, y in zip(a, b, strict=True)]


def vadd(a: Vec, b: Vec) -> Vec:
    return [x + y for x, y in zip(a, b, strict=True)]


def vmul(s, a: Vec) -> Vec:
    return [s * x for x in a]


def vcross(a: Vec, b: Vec) -> Vec:
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def vnorm(a: Vec):
    return mp.sqrt(vdot(a, a))


def vunit(a: Vec) -> Vec:
    return vmul(1 / vnorm(a), a)


def axis(frm: Vec, to: Vec) -> tuple[Vec, mpf]:
    """The unit vector from ``frm`` to ``to`` and the distance between them."""
    v = vsub(to, frm)
    h = vnorm(v)
    return vmul(1 / h, v), h


def basis(n: Vec) -> tuple[Vec, Vec]:
    """Two unit vectors completing unit ``n`` to an orthonormal frame."""
    a = [mpf(1), mpf(0), mpf(0)] if abs(n[0]) < mpf("0.9") else [mpf(0), mpf(1), mpf(0)]
    e1 = vunit(vsub(a, vmul(vdot(a, n), n)))
    return e1, vcross(n, e1)


def to_float(a: Vec) -> list[float]:
    return [float(x) for x in a]
