"""Scenes the format forbids are refused (``ValueError``), their legal neighbours rendered.

docs/scene-format.md states ranges and conditions that a scene must meet; a scene outside
them has no meaning in the format, so an implementation that renders one renders
something nobody specified, and a user validating their own reader against it learns
nothing. The protocol (:meth:`optics_checks.protocol.Implementation.render`) asks
``render`` to raise ``ValueError`` for such a scene. Every other render check writes only
legal scenes, so an implementation whose validation is off by one comparison passes them
all (function-level mutants 931, 934, 1550, 1645 and render-profile mutants 581, 582, 605
of the reference did; 924, 598 and 599 change only a refusal's wording).

Each rule is tested by a *pair* of scenes approached from both sides of its boundary: the
forbidden one, exactly at or just past the edge, must raise ``ValueError``; its legal
neighbour, the nearest float on the other side, must render a finite image of the asked
shape. The base scene is an emitting sphere (``ka = 1`` under an ambient light of 1,
nothing else shaded) seen by a 4 × 4 camera (Blender renders no image side below 4 pixels);
each pair adds one thing to it:

* attenuation ``[C_const, C_lin, C_quad]`` of a point light (which lights nothing: the
  sphere is ambient only), each coefficient 0 or in [1e-12, 1e12], not all 0:
  ``nextafter(1e12, inf)`` vs 1e12, ``nextafter(1e-12, 0)`` vs 1e-12, the negative float
  nearest 0 (−5e-324) vs 0, one bad coefficient beside two good ones
  (``[1, 0.5, nextafter(1e12, inf)]`` vs ``[1, 0.5, 1e12]``), all zero vs
  ``[1e-12, 0, 0]`` (a constant-only attenuation, which POV-Ray can express);
* a torus: ``minor_radius == major_radius`` (the horn torus) vs
  ``minor_radius = nextafter(major_radius, 0)``;
* a rectangle: ``|edge1 × edge2| <= 1e-12·(|edge1|·|edge2|)`` refused. Edges (2, 0, 0)
  and (4, s, 0): ``|e1 × e2| = 2s`` and ``|e1|·|e2| = 8`` exactly in float64 (``4² + s²``
  rounds to 16), so s = 4e-12 lands exactly on the threshold 8e-12 (refused) and
  ``s = nextafter(4e-12, inf)`` just above it (legal);
* a window light: ``|axis1 × axis2| <= 1e-12·|axis1|·|axis2|`` refused, with the same
  vectors as axes (the threshold again exactly 8e-12; the axes are not unit, so a
  threshold that divides by one length instead of multiplying moves off it).

Every number is exact in float64 and written by ``tomli_w`` as its shortest repr, which
reads back as the same float (:func:`design_guard` asserts the boundary arithmetic).
A pair on which the implementation raises :class:`~optics_checks.protocol.SkipCheck`
(either scene) is skipped and named, unless its other scene fails it (an accepted forbidden
scene, a refused legal one); when every pair is skipped the check is skipped.
Only ``ValueError`` counts as a refusal: another exception on the forbidden scene
(``TypeError``, ``RuntimeError``) is a crash, reported by name, and so is any exception
on the legal one. A forbidden scene rendered leaves its image (and the annotated
diagnostic) in the run's artefacts, named in the message.
"""

from __future__ import annotations

import math
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .. import scenes
from ..protocol import ProtocolError, SkipCheck, Subject
from ..registry import check
from ..results import Outcome
from ._imaging import save_failure
from .render_image_output import scene_entry

W = H = 4
#: The documented attenuation range (docs/scene-format.md, [[lights]]).
MIN_ATTENUATION, MAX_ATTENUATION = 1e-12, 1e12
#: Relative threshold of the parallel-edges rules (rectangle edges, window axes).
PARALLEL = 1e-12
#: The edge (or axis) vectors of the parallel pairs: (2, 0, 0) and (4, s, 0).
EDGE1 = (2.0, 0.0, 0.0)
S_EDGE = 4e-12
TORUS_MAJOR = 1.0

ABOVE_MAX = math.nextafter(MAX_ATTENUATION, math.inf)
BELOW_MIN = math.nextafter(MIN_ATTENUATION, 0.0)
NEGATIVE = -math.ulp(0.0)  # -5e-324, the negative float nearest 0


def _edge2(s: float) -> list[float]:
    return [4.0, s, 0.0]


def base_scene() -> dict:
    """An emitting sphere (ka = 1, ambient 1) filling a 4 × 4 view, on black."""
    return scenes.scene(
        scenes.camera((0.0, 0.0, 5.0), (0.0, 0.0, 0.0), (0.0, 1.0, 0.0), 30.0),
        scenes.image(W, H, max_depth=1),
        {"emitter": scenes.material([0.8, 0.6, 0.4], ka=1.0)},
        [scenes.shape("sphere", [0.0, 0.0, 0.0], 1.0, mat="emitter")],
        [scenes.ambient_light([1.0, 1.0, 1.0])])


def _with(light: dict | None = None, obj: dict | None = None) -> dict:
    sc = base_scene()
    if light is not None:
        sc["lights"].append(light)
    if obj is not None:
        sc["objects"].append(obj)
    return sc


def attenuated(coeffs: list[float]) -> dict:
    """The base scene with a point light of attenuation ``coeffs`` (it lights nothing)."""
    return _with(light=scenes.point_light([0.0, 3.0, 3.0], [1.0, 1.0, 1.0], coeffs))


def torus(minor: float) -> dict:
    """The base scene with an emitting torus of major radius 1 and minor radius ``minor``."""
    return _with(obj=scenes.shape("torus", [0.0, 0.0, -3.0], [0.0, 1.0, 0.0], TORUS_MAJOR,
                                  minor, mat="emitter"))


def rectangle(s: float) -> dict:
    """The base scene with an emitting rectangle of edges (2, 0, 0) and (4, s, 0)."""
    return _with(obj=scenes.rectangle([-1.0, 0.5, 1.5], list(EDGE1), _edge2(s), "emitter"))


def window(s: float) -> dict:
    """The base scene with a window light of axes (2, 0, 0) and (4, s, 0) (it lights
    nothing)."""
    return _with(light={"type": "window", "center": [0.0, 3.0, 3.0], "axis1": list(EDGE1),
                        "axis2": _edge2(s), "color": [1.0, 1.0, 1.0]})


@dataclass(frozen=True)
class Pair:
    """One rule at its boundary: the forbidden scene and its legal neighbour."""

    name: str
    rule: str
    forbidden: dict
    legal: dict
    forbidden_value: Any
    legal_value: Any


def pairs() -> list[Pair]:
    """Every pair of the check, in report order."""
    s_up = math.nextafter(S_EDGE, math.inf)
    att = [
        ("attenuation_above_max", [ABOVE_MAX, 0.0, 0.0], [MAX_ATTENUATION, 0.0, 0.0]),
        ("attenuation_below_min", [BELOW_MIN, 0.0, 0.0], [MIN_ATTENUATION, 0.0, 0.0]),
        ("attenuation_negative", [1.0, NEGATIVE, 0.0], [1.0, 0.0, 0.0]),
        ("attenuation_one_bad_of_three", [1.0, 0.5, ABOVE_MAX], [1.0, 0.5, MAX_ATTENUATION]),
        ("attenuation_all_zero", [0.0, 0.0, 0.0], [MIN_ATTENUATION, 0.0, 0.0]),
    ]
    out = [Pair(n, "a point light's attenuation: each coefficient 0 or in [1e-12, 1e12], "
                "not all 0", attenuated(f), attenuated(g), f, g) for n, f, g in att]
    minor = math.nextafter(TORUS_MAJOR, 0.0)
    out.append(Pair("torus_horn", "a torus: minor_radius < major_radius",
                    torus(TORUS_MAJOR), torus(minor),
                    {"major_radius": TORUS_MAJOR, "minor_radius": TORUS_MAJOR},
                    {"major_radius": TORUS_MAJOR, "minor_radius": minor}))
    out.append(Pair("rectangle_area_threshold", "a rectangle: |edge1 × edge2| > "
                    "1e-12·|edge1|·|edge2|", rectangle(S_EDGE), rectangle(s_up),
                    {"edge1": list(EDGE1), "edge2": _edge2(S_EDGE)},
                    {"edge1": list(EDGE1), "edge2": _edge2(s_up)}))
    out.append(Pair("window_axes_threshold", "a window light: |axis1 × axis2| > "
                    "1e-12·|axis1|·|axis2|", window(S_EDGE), window(s_up),
                    {"axis1": list(EDGE1), "axis2": _edge2(S_EDGE)},
                    {"axis1": list(EDGE1), "axis2": _edge2(s_up)}))
    return out


def design_guard() -> None:
    """The boundary arithmetic the docstring claims, in float64 as written."""
    e1 = np.asarray(EDGE1)
    for s, forbidden in ((S_EDGE, True), (math.nextafter(S_EDGE, math.inf), False)):
        e2 = np.asarray(_edge2(s))
        area = float(np.linalg.norm(np.cross(e1, e2)))
        lengths = float(np.linalg.norm(e1)) * float(np.linalg.norm(e2))
        # both evaluation orders: the rectangle's 1e-12·(|e1|·|e2|), the window's
        # (1e-12·|a1|)·|a2|
        if lengths != 8.0 or (area <= PARALLEL * lengths) is not forbidden or (
                (area <= PARALLEL * float(np.linalg.norm(e1)) * float(np.linalg.norm(e2)))
                is not forbidden):  # pragma: no cover - a design guard
            raise AssertionError(f"edge2 (4, {s!r}, 0) is not on the side of the "
                                 "threshold the check needs")
    if not (BELOW_MIN < MIN_ATTENUATION and ABOVE_MAX > MAX_ATTENUATION
            and NEGATIVE < 0.0):  # pragma: no cover - a design guard
        raise AssertionError("attenuation boundary values")


def _side(s: Subject, sc: dict, path: Path) -> tuple[str, str, Any]:
    """Render ``sc`` written at ``path``: ``("refused", message, None)`` on ValueError,
    ``("skipped", reason, None)`` on SkipCheck, ``("image", "", img)`` or ``("crashed",
    "TypeError: …", None)`` on any other exception. A :class:`ProtocolError` (a wrong
    shape or dtype) ends the check as an error, as in every render check."""
    scenes.write_scene(path, sc)
    try:
        img = s.render(path, W, H)
    except SkipCheck as exc:
        return "skipped", str(exc), None
    except ProtocolError:
        raise
    except ValueError as exc:
        return "refused", f"{type(exc).__name__}: {exc}", None
    except Exception as exc:  # noqa: BLE001 - reported by name as a crash, never a refusal
        return "crashed", f"{type(exc).__name__}: {exc}", None
    return "image", "", img


def _judge(p: Pair, forbidden: tuple, legal: tuple) -> tuple[str, str]:
    """(status, message) of one pair from its two sides."""
    problems = []
    kind, msg, img = forbidden
    if kind == "image":
        problems.append(f"the forbidden scene ({p.forbidden_value}) was rendered, not refused "
                        f"(mean {np.round(np.mean(img.reshape(-1, 3), axis=0), 6).tolist()})")
    elif kind == "crashed":
        problems.append(f"the forbidden scene ({p.forbidden_value}) crashed with {msg}, "
                        "which is no ValueError refusal")
    kind_l, msg_l, img_l = legal
    if kind_l in ("refused", "crashed"):
        problems.append(f"its legal neighbour ({p.legal_value}) raised {msg_l}")
    elif kind_l == "image" and not np.all(np.isfinite(img_l)):
        problems.append(f"its legal neighbour ({p.legal_value}) rendered "
                        f"{int(np.sum(~np.isfinite(img_l)))} non-finite values")
    if problems:
        return "failed", f"{p.name}: " + "; ".join(problems)
    if "skipped" in (kind, kind_l):
        reason = msg if kind == "skipped" else msg_l
        return "skipped", f"{p.name} skipped: {reason}"
    return "passed", f"{p.name}: refused ({msg.split(':')[0]}), neighbour rendered"


@check("render_refuses_forbidden_scenes", "render", {"render"},
       "scenes the format forbids raise ValueError and their nearest legal neighbours "
       "render finite images: attenuation coefficients past [1e-12, 1e12], negative or all "
       "zero; the horn torus (minor = major); a rectangle and a window light exactly at "
       "the 1e-12 relative parallel-edges threshold")
def render_refuses_forbidden_scenes(s: Subject) -> Outcome:
    design_guard()
    results = []
    with tempfile.TemporaryDirectory(prefix="optics_checks_forbidden_") as tmp:
        for p in pairs():
            f = _side(s, p.forbidden, Path(tmp) / f"{p.name}_forbidden.toml")
            g = _side(s, p.legal, Path(tmp) / f"{p.name}_legal.toml")
            status, msg = _judge(p, f, g)
            if f[0] == "image":  # the accepted forbidden scene's image, where asked
                msg += "; " + save_failure(s, f"render_refuses_forbidden_{p.name}", f[2])
            results.append((p, status, msg))
    failed = [(p, m) for p, st, m in results if st == "failed"]
    skipped = [m for _, st, m in results if st == "skipped"]
    per_scene = [scene_entry(p.name, st, m) for p, st, m in results]
    if not failed and len(skipped) == len(results):
        raise SkipCheck("every pair skipped: " + "; ".join(skipped))
    judged = len(results) - len(skipped)
    notes = (f"; {len(skipped)} pair(s) skipped: " + "; ".join(skipped)) if skipped else ""
    if failed:
        p, msg = failed[0]
        cex = {"pair": p.name, "rule": p.rule, "forbidden": p.forbidden_value,
               "legal_neighbour": p.legal_value, "width": W, "height": H,
               "forbidden_scene": scenes.to_toml(p.forbidden),
               "legal_scene": scenes.to_toml(p.legal)}
        out = Outcome(False, counterexample=cex, cases=judged,
                      message=f"{len(failed)} of {len(results)} pairs failed: "
                              + "; ".join(m for _, m in failed) + notes)
    else:
        out = Outcome(True, cases=judged,
                      message=f"{judged} pairs: each forbidden scene refused with ValueError, "
                              f"each legal neighbour rendered finite{notes}")
    out.scenes = per_scene
    return out
