"""Exact arithmetic for the oracles: the working precision and 3-vectors of mpf.

The oracles (:mod:`optics_checks.stability.oracle`, :mod:`optics_checks.shapes`) take the
float inputs an implementation received, convert them exactly with :func:`vec`, and
compute in :data:`DIGITS` decimal digits (``mp.workdps(DIGITS)``).
"""

from __future__ import annotations

import operator
from collections.abc import Sequence

from mpmath import mp, mpf
from mpmath.libmp import from_float as _from_float
from mpmath.libmp import mpf_add as _add
from mpmath.libmp import mpf_mul as _mul
from mpmath.libmp import mpf_pos as _pos
from mpmath.libmp import mpf_sub as _sub

from .oracle import DIGITS  # noqa: F401  (one working precision for every oracle)

Vec = list  # a 3-list of mpf


# The helpers below call mpmath's own libmp functions on the raw values, at the context's
# precision and rounding, exactly as the mpf operators and constructor do, only without the
# operators' dispatch and the intermediate objects: the oracles' most frequent calls, the
# same roundings. Anything but mpf (an mpc, a plain number) takes the operators.

def vec(a: Sequence[float]) -> Vec:
    """Exact mpf copy of a float 3-vector."""
    prec, rnd = mp._prec_rounding
    make = mp.make_mpf
    return [make(_pos(_from_float(float(x)), prec, rnd)) for x in a]  # = mpf(float(x))


def vdot(a: Vec, b: Vec):
    try:  # as ``a[0] * b[0] + a[1] * b[1] + a[2] * b[2]``
        a0, a1, a2, b0, b1, b2 = (a[0]._mpf_, a[1]._mpf_, a[2]._mpf_, b[0]._mpf_,
                                  b[1]._mpf_, b[2]._mpf_)
    except AttributeError:  # an mpc or a plain number among them
        return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
    prec, rnd = mp._prec_rounding
    return mp.make_mpf(_add(_add(_mul(a0, b0, prec, rnd), _mul(a1, b1, prec, rnd), prec, rnd),
                            _mul(a2, b2, prec, rnd), prec, rnd))


def _pairwise(raw, op, a: Vec, b: Vec) -> Vec:
    """``[op(x, y) for x, y in zip(a, b)]``, by ``raw`` (the libmp function ``op`` calls) on
    the raw values when every component is an mpf."""
    try:
        pairs = [(x._mpf_, y._mpf_) for x, y in zip(a, b, strict=True)]
    except AttributeError:
        return [op(x, y) for x, y in zip(a, b, strict=True)]
    prec, rnd = mp._prec_rounding
    make = mp.make_mpf
    return [make(raw(x, y, prec, rnd)) for x, y in pairs]


def vsub(a: Vec, b: Vec) -> Vec:
    return _pairwise(_sub, operator.sub, a, b)


def vadd(a: Vec, b: Vec) -> Vec:
    return _pairwise(_add, operator.add, a, b)


def vmul(s, a: Vec) -> Vec:
    try:
        sv, vals = s._mpf_, [x._mpf_ for x in a]
    except AttributeError:
        return [s * x for x in a]
    prec, rnd = mp._prec_rounding
    make = mp.make_mpf
    return [make(_mul(sv, x, prec, rnd)) for x in vals]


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
