"""Every tracer shape has an independent oracle on the checks side, and the two agree.

The tracer's registry (:data:`reference_tracer.shapes.SHAPES`) and the checks' registry
(:data:`optics_checks.shapes.ORACLES`) are filled by the shape modules themselves; this
test is where they meet. It fails when a registered tracer shape has no oracle, when
the oracle lacks crossings, random instances or a sampler of surface points, when the
two declare different scene keys, when their answers disagree (nearest hit ``t``,
surface points and normals) on random instances, or when docs/scene-format.md does not
document a registered shape's keys or a registered light type.
"""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
from mpmath import mp

from optics_checks import shapes as oracles
from optics_checks.exact import DIGITS, to_float, vunit
from optics_checks.shapes.base import ShapeOracle
from reference_tracer.shapes import SHAPES, Shape
from reference_tracer.vec import EPS
from reference_tracer.world import first_positive

METHODS = ("crossings", "draw", "surface_point")


def registry_gaps(tracer: dict[str, type[Shape]], checks: dict[str, ShapeOracle]) -> list[str]:
    """What the checks side lacks for the tracer's shapes (empty: nothing)."""
    gaps = []
    for kind, cls in tracer.items():
        spec = checks.get(kind)
        if spec is None:
            gaps.append(f"{kind}: no oracle in optics_checks.shapes")
            continue
        for name in METHODS:
            if getattr(type(spec), name) is getattr(ShapeOracle, name):
                gaps.append(f"{kind}: oracle has no {name}")
        declared = {k: f.kind for k, f in cls.fields.items()}
        if list(spec.fields.items()) != list(declared.items()):
            gaps.append(f"{kind}: keys {dict(spec.fields)} != tracer's {declared}")
        optional = {k for k, f in cls.fields.items() if f.default is not None}
        if optional != set(spec.defaults):
            gaps.append(f"{kind}: optional keys {sorted(spec.defaults)} != {sorted(optional)}")
    return gaps


def test_every_tracer_shape_has_an_oracle_and_a_surface_sampler():
    assert registry_gaps(SHAPES, oracles.ORACLES) == []
    assert set(oracles.ORACLES) == set(SHAPES)  # and no oracle of a shape the tracer lacks


def test_registry_gaps_reports_a_missing_or_incomplete_oracle():
    # negative controls: a tracer shape without an oracle, an oracle without a sampler
    class Lens(Shape):
        kind = "lens_test_only"
        fields = {}

    try:
        gaps = registry_gaps({**SHAPES, "lens_test_only": Lens}, oracles.ORACLES)
        assert gaps == ["lens_test_only: no oracle in optics_checks.shapes"]
    finally:
        SHAPES.pop("lens_test_only")

    class NoSampler(type(oracles.ORACLES["sphere"])):
        surface_point = ShapeOracle.surface_point

    gaps = registry_gaps({"sphere": SHAPES["sphere"]}, {"sphere": object.__new__(NoSampler)})
    assert gaps == ["sphere: oracle has no surface_point"]


def _instances(kind: str, n: int, seed: int):
    """``n`` random instances (oracle's draw) at scales 1e-3..1e3, float64 parameters."""
    rng = np.random.default_rng(seed)
    spec = oracles.oracle(kind)
    for _ in range(n):
        s = 10.0 ** rng.uniform(-3, 3)
        c = s * 10 ** rng.uniform(-1, 1) * spec_unit(rng)
        yield spec.draw(s, c, rng), s, rng


def spec_unit(rng):
    v = rng.normal(size=3)
    return v / np.linalg.norm(v)


def agreement(kind: str, oracle: ShapeOracle, seed: int = 0) -> dict[str, float]:
    """Worst disagreement between the tracer's shape and ``oracle`` on random instances.

    ``t``: max ``|t − t*|/(t* + |o| + s)`` over rays aimed at the instance whose exact
    crossing is not grazing (``|cos| > 0.05``), with hit/miss mismatches as inf;
    ``point``: max distance from an oracle surface point to the tracer's ``refine`` of it,
    over ``|p| + s``; ``normal``: max ``1 − n·n*``; ``rays``: how many rays were compared.
    """
    worst = {"t": 0.0, "point": 0.0, "normal": 0.0, "rays": 0}
    for shape, s, rng in _instances(kind, 6, seed):
        traced = SHAPES[kind].from_params(shape)
        for _ in range(8):
            p, n = oracle.surface_point(shape, rng)
            pf, nf = np.array(to_float(p)), np.array(to_float(n))
            q = traced.refine(pf[:, None])[:, 0]
            worst["point"] = max(worst["point"],
                                 float(np.linalg.norm(q - pf) / (np.max(np.abs(pf)) + s)))
            worst["normal"] = max(worst["normal"], float(1 - traced.normal(q[:, None])[:, 0] @ nf))
            # a ray from outside through the sampled point
            o = pf + 4 * s * spec_unit(rng)
            d = (pf - o) / np.linalg.norm(pf - o)
            t_ex, cos = _nearest(oracle, shape, o, d)
            if math.isfinite(t_ex) and cos <= 0.05:
                continue
            worst["rays"] += 1
            t = float(first_positive(traced.roots(o[:, None], d[:, None]))[0])
            if math.isfinite(t) != math.isfinite(t_ex):
                worst["t"] = math.inf
            elif math.isfinite(t):
                scale = t_ex + np.max(np.abs(o)) + s
                worst["t"] = max(worst["t"], abs(t - t_ex) / scale)
    return worst


def _nearest(oracle: ShapeOracle, shape: dict, o, d) -> tuple[float, float]:
    with mp.workdps(DIGITS):
        om = [mp.mpf(float(x)) for x in o]
        dv = vunit([mp.mpf(float(x)) for x in d])
        hits = [(t, abs(sum(a * b for a, b in zip(n, dv, strict=True))))
                for t, n in oracle.crossings(shape, om, dv) if t > 0]
        if not hits:
            return math.inf, 1.0
        t, cos = min(hits, key=lambda h: h[0])
        return float(t), float(cos)


@pytest.mark.parametrize("kind", sorted(SHAPES))
def test_tracer_and_oracle_agree_on_random_instances(kind):
    worst = agreement(kind, oracles.oracle(kind))
    # both are float64-exact to a few ulps on non-grazing rays (measured: ≤ 6 EPS)
    assert worst["rays"] >= 24, worst  # of 48: the comparison is not vacuous
    assert worst["t"] <= 64 * EPS, worst
    assert worst["point"] <= 64 * EPS, worst
    assert worst["normal"] <= 64 * EPS, worst


def test_agreement_detects_a_wrong_oracle():
    # negative control: a sphere oracle whose radius is 1e-12 too large (relative)
    base = type(oracles.oracle("sphere"))

    class Swollen(base):
        def crossings(self, shape, o, d):
            return super().crossings({**shape, "radius": shape["radius"] * (1 + 1e-12)}, o, d)

        def surface_point(self, shape, rng):
            return super().surface_point({**shape, "radius": shape["radius"] * (1 + 1e-12)},
                                         rng)

    worst = agreement("sphere", object.__new__(Swollen))
    assert worst["t"] > 64 * EPS and worst["point"] > 64 * EPS


def _doc_table(section: str) -> dict[str, list[str]]:
    """First-column name -> backticked names of the other columns, in the table of a
    section of docs/scene-format.md (header row excluded)."""
    from pathlib import Path

    text = (Path(__file__).parent.parent / "docs" / "scene-format.md").read_text("utf-8")
    body = text.split(f"## `{section}`", 1)[1].split("\n## ", 1)[0]
    rows = {}
    lines = body.splitlines()
    for line, after in zip(lines, [*lines[1:], ""], strict=True):
        cells = line.split("|")
        if len(cells) > 3 and cells[1].strip().startswith("`") and not after.startswith("|--"):
            names = re.findall(r"`([a-z_0-9]+)[^`]*`", "|".join(cells[2:]))
            rows[cells[1].strip().strip("`")] = names
    return rows


def test_scene_format_documents_every_registered_shape_and_light():
    from reference_tracer.lights import LIGHTS

    objects = _doc_table("[[objects]]")
    for kind, cls in SHAPES.items():
        assert objects.get(kind) == list(cls.fields), (kind, objects.get(kind))
    assert set(objects) == set(SHAPES)
    assert set(_doc_table("[[lights]]")) == set(LIGHTS)
