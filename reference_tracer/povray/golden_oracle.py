"""A closed-form per-pixel oracle for the ``masked`` golden cases.

A masked case uses a feature of the chapter's model that POV-Ray cannot express (the
linear spotlight profile, attenuation with both C_lin and C_quad, filtering once per
object), so POV-Ray's image can be compared only where the feature plays no part. The
pixels where it does are compared with this oracle instead. For the simple scenes of
those cases — planes, spheres and axis-aligned boxes, opaque or index-matched
transparent, lit by point lights and chapter spotlights — every pixel has a closed
form: a straight camera ray, the surfaces it crosses (each adds its local colour times
the filters passed so far), one straight shadow ray per light from each, and the local
model of docs/chapter-formulas.md §2, §3, §6, §8 and §11.

It is independent of the tracer by construction: it reads the scene's TOML itself
(with the defaults documented in docs/scene-format.md), builds its own camera rays,
intersections and shading, and imports nothing from :mod:`reference_tracer`. Pixels
where the answer hinges on rounding — a camera or shadow ray grazing an object's
outline, a point on a spotlight's hard edge — are found by redoing everything with
every object grown and shrunk by :data:`AMBIGUITY_REL` and are left out (``covered``
is False there), as are pixels whose ray meets a mirror or a refracting object.

Bare § numbers in this module refer to docs/chapter-formulas.md.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

#: Relative size change used to find pixels whose geometry is decided by rounding.
AMBIGUITY_REL = 1e-7
#: A value change above this under :data:`AMBIGUITY_REL` is a jump, not a drift.
JUMP = 1e-5
#: Shadow-ray roots below this are the shading point's own surface (it lies on it to
#: rounding, ~1e-15); any other crossing is farther.
SELF = 1e-9
#: Lights count only where N·L̂ exceeds this (the chapter's "no light from behind",
#: with POV-Ray's and the tracer's 1e-10 threshold).
MIN_COS = 1e-10

#: Material defaults of docs/scene-format.md (SIMRenderer's SBlinnMaterial, plasticity 1).
MATERIAL_DEFAULTS = {"color": [1.0, 1.0, 1.0], "ka": 0.2, "kd": 0.8, "ks": 0.5, "n": 20.0,
                     "plasticity": 1.0, "kr": 0.0, "kt": 0.0}


class OracleError(ValueError):
    """The scene has something the closed-form oracle does not model."""


@dataclass
class OracleImage:
    """The oracle's 16-bit-quantised image and where it applies."""

    image: np.ndarray  # (H, W, 3) linear, quantised to 16 bits like a PNG
    covered: np.ndarray  # (H, W) bool: the oracle has an unambiguous value here
    lit: np.ndarray  # (H, W) bool: covered, and a point/spot light contributes


@dataclass
class _Object:
    kind: str
    a: np.ndarray  # plane: point; sphere, box: centre
    b: np.ndarray  # plane: unit normal; sphere: (radius,); box: half sizes
    mat: dict


def _vec(x) -> np.ndarray:
    return np.asarray(x, dtype=np.float64)


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _objects(data: dict) -> list[_Object]:
    mats = data.get("materials", {})
    out = []
    for i, o in enumerate(data.get("objects", [])):
        mat = dict(MATERIAL_DEFAULTS)
        mat.update(mats[o["material"]])
        mat["color"] = _vec(mat["color"])
        kind = o["shape"]
        if kind == "plane":
            point = _vec(o.get("point", [0, 0, 0]))
            out.append(_Object(kind, point, _unit(_vec(o["normal"])), mat))
        elif kind == "sphere":
            out.append(_Object(kind, _vec(o["center"]), _vec([o["radius"]]), mat))
        elif kind == "box":
            size = _vec(o["size"]) * np.ones(3)
            out.append(_Object(kind, _vec(o["center"]), size / 2.0, mat))
        else:
            raise OracleError(f"objects[{i}]: shape {kind!r} is not modelled by the oracle")
    return out


def _roots(obj: _Object, o: np.ndarray, d: np.ndarray, grow: float) -> np.ndarray:
    """Crossings (N, 2) of rays o + t d with the object grown by ``grow`` (relative);
    NaN where none (a plane has one)."""
    n = d.shape[0]
    out = np.full((n, 2), np.nan)
    with np.errstate(divide="ignore", invalid="ignore"):
        if obj.kind == "plane":
            off = obj.a + grow * obj.b
            out[:, 0] = ((off - o) @ obj.b) / (d @ obj.b)
        elif obj.kind == "sphere":
            r = obj.b[0] * (1.0 + grow)
            oc = o - obj.a
            b = np.sum(oc * d, axis=1)
            disc = b * b - (np.sum(oc * oc, axis=1) - r * r)
            s = np.sqrt(np.where(disc >= 0, disc, np.nan))
            out[:, 0], out[:, 1] = -b - s, -b + s
        else:  # box: slabs
            h = obj.b * (1.0 + grow)
            t1 = (obj.a - h - o) / d
            t2 = (obj.a + h - o) / d
            near = np.nanmax(np.minimum(t1, t2), axis=1)
            far = np.nanmin(np.maximum(t1, t2), axis=1)
            ok = near <= far
            out[ok, 0], out[ok, 1] = near[ok], far[ok]
    return out


def _normal(obj: _Object, p: np.ndarray) -> np.ndarray:
    if obj.kind == "plane":
        return np.broadcast_to(obj.b, p.shape).copy()
    if obj.kind == "sphere":
        return (p - obj.a) / obj.b[0]
    q = (p - obj.a) / obj.b  # box: the face whose coordinate is ±1
    axis = np.argmax(np.abs(q), axis=1)
    n = np.zeros_like(p)
    n[np.arange(p.shape[0]), axis] = np.sign(q[np.arange(p.shape[0]), axis])
    return n


def _camera_rays(cam: dict, width: int, height: int) -> tuple[np.ndarray, np.ndarray]:
    """Pinhole rays through pixel centres, horizontal FOV (docs/povray-semantics.md §1)."""
    eye = _vec(cam["position"])
    fwd = _unit(_vec(cam["look_at"]) - eye)
    right = _unit(np.cross(fwd, _vec(cam.get("up", [0, 0, 1]))))
    up = np.cross(right, fwd)
    aspect = width / height
    focal = aspect / (2.0 * math.tan(math.radians(cam.get("fov", 60.0)) / 2.0))
    j, i = np.divmod(np.arange(width * height), width)
    x = ((i + 0.5) / width - 0.5) * aspect
    y = 0.5 - (j + 0.5) / height
    d = _unit(focal * fwd + x[:, None] * right + y[:, None] * up)
    return eye, d


def _transmittance(objs, p, wi, dist, grow, per_surface):
    """Filter product (N, 3) of the objects crossed by p + t wi, SELF < t < dist (§2).

    Roots below :data:`SELF` are the shading point's own surface (the point is on it to
    rounding); a far root of the same object (a point lit through its own solid) counts.
    """
    trans = np.ones((p.shape[0], 3))
    for obj in objs:
        r = _roots(obj, p, wi, grow)
        count = np.sum((r > SELF) & (r < dist[:, None]), axis=1)
        if obj.mat["kt"] == 0.0:
            trans[count > 0] = 0.0
        else:
            s = obj.mat["kt"] * obj.mat["color"]
            power = count if per_surface else np.minimum(count, 1)
            trans *= s[None, :] ** power[:, None]
    return trans


def _local(objs, lights, ambient, p, n, e, mat, grow, per_surface):
    """Ambient + Σ lights F·[S_d max(0, N·L̂) + S_s max(0, N·H)^n] at hits (§3, §6, §8).

    ``mat`` holds per-hit material rows; returns the colour (N, 3), whether a light
    reaches the hit, and whether it sits on a spotlight's hard edge (ambiguous).
    """
    c = (mat["ka"][:, None] * mat["color"]) * ambient
    lit = np.zeros(p.shape[0], dtype=bool)
    edge = np.zeros(p.shape[0], dtype=bool)
    plast = mat["plasticity"][:, None]
    spec_col = mat["ks"][:, None] * (plast + (1.0 - plast) * mat["color"])
    for lt, lcol in lights:
        v = _vec(lt["position"]) - p
        dist = np.linalg.norm(v, axis=1)
        wi = v / dist[:, None]
        cos_l = np.sum(n * wi, axis=1)
        cc, cl, cq = lt.get("attenuation", [1.0, 0.0, 0.0])
        f = 1.0 / (cc + cl * dist + cq * dist * dist)  # §6
        if lt["type"] == "spot":  # §8: linear in cos from c_max on the axis to c_min
            axis = _unit(_vec(lt["direction"]))
            cos_a = -np.sum(wi * axis, axis=1)
            cos_half = math.cos(math.radians(lt["angle"]) / 2.0)
            tt = (1.0 - cos_a) / (1.0 - cos_half)
            cmax, cmin = lt.get("c_max", 1.0), lt.get("c_min", 0.0)
            f = f * np.where(cos_a >= cos_half, (1.0 - tt) * cmax + tt * cmin, 0.0)
            edge |= np.abs(cos_a - cos_half) < 1e-9
        on = (cos_l > MIN_COS) & (f > 0)
        vis = np.ones((p.shape[0], 3))
        if lt.get("shadows", True):
            vis = _transmittance(objs, p, wi, dist, grow, per_surface)
        h = _unit(e + wi)  # §3: Blinn half vector
        cos_h = np.maximum(np.sum(n * h, axis=1), 0.0)
        term = (mat["kd"][:, None] * mat["color"] * cos_l[:, None]
                + spec_col * (cos_h ** mat["n"])[:, None])
        c += np.where(on[:, None], f[:, None] * vis * lcol * term, 0.0)
        lit |= on & np.any(vis > 0, axis=1)
    return c, lit, edge


def _render(data, objs, ambient, lights, eye, d, grow):
    """One render with every object grown by ``grow``: colour, modelled, lit (per pixel).

    Each camera ray goes straight on through index-matched transparent objects
    (docs/chapter-formulas.md §11 with n₁ = n₂): every surface it crosses adds its local
    colour times the throughput, which takes the filter S = kt·P at each crossing
    (``surface``) or on entering each object (``object``); it stops at an opaque surface,
    at the depth limit, below ``min_weight``, or on the background.
    """
    image_cfg = data.get("image", {})
    per_surface = data.get("shading", {}).get("filter", "object") == "surface"
    povray_depth = image_cfg.get("depth_convention", "chapter") == "povray"
    max_depth = image_cfg.get("max_depth", 5)
    min_weight = image_cfg.get("min_weight", 0.5 / 65535.0)
    background = _vec(image_cfg.get("background", [0, 0, 0]))
    n_pix = d.shape[0]
    eyes = np.broadcast_to(eye, d.shape)
    roots = np.concatenate([_roots(o, eyes, d, grow) for o in objs], axis=1)
    owner = np.repeat(np.arange(len(objs)), 2)
    t_all = np.where(roots > 0, roots, np.inf)
    order = np.argsort(t_all, axis=1, kind="stable")
    t_all = np.take_along_axis(t_all, order, axis=1)
    owner = owner[order]
    mats = {key: np.array([o.mat[key] for o in objs]) for key in MATERIAL_DEFAULTS}
    ior = np.array([float(o.mat.get("ior", 1.0)) for o in objs])

    color = np.zeros((n_pix, 3))
    weight = np.ones((n_pix, 3))
    level = np.ones(n_pix, dtype=int)
    alive = np.ones(n_pix, dtype=bool)
    ok = np.ones(n_pix, dtype=bool)
    lit = np.zeros(n_pix, dtype=bool)
    for k in range(t_all.shape[1] + 1):
        tk = t_all[:, k] if k < t_all.shape[1] else np.full(n_pix, np.inf)
        out = alive & ~np.isfinite(tk)  # escaped: the background
        color[out] += weight[out] * background
        alive &= np.isfinite(tk)
        idx = np.flatnonzero(alive)
        if idx.size == 0:
            break
        jk = owner[idx, k]
        p = eye + tk[idx, None] * d[idx]
        n = np.empty_like(p)
        for j, obj in enumerate(objs):
            m = jk == j
            n[m] = _normal(obj, p[m])
        entering = np.sum(n * d[idx], axis=1) < 0
        n = np.where(entering[:, None], n, -n)  # faces the incoming ray
        mat = {key: v[jk] for key, v in mats.items()}
        c, lit_k, edge = _local(objs, lights, ambient, p, n, -d[idx], mat, grow, per_surface)
        color[idx] += weight[idx] * c
        lit[idx] |= lit_k
        through = mat["kt"] > 0.0
        ok[idx] &= ~edge & (mat["kr"] == 0.0) & ~(through & (ior[jk] != 1.0))  # not modelled
        s = mat["kt"][:, None] * mat["color"]
        nxt = weight[idx] * np.where((per_surface | entering)[:, None], s, 1.0)
        if not povray_depth:  # every transmission costs a level (chapter convention)
            through &= level[idx] < max_depth
            level[idx] += 1
        through &= nxt.max(axis=1) >= min_weight
        weight[idx] = nxt
        alive[idx] = through
    return color, ok, lit


def _lights(data: dict):
    ambient = np.zeros(3)
    lights = []
    for i, lt in enumerate(data.get("lights", [])):
        kind = lt["type"]
        color = _vec(lt.get("color", [1.0, 1.0, 1.0]))
        if kind == "ambient":
            ambient += color
            continue
        if kind not in ("point", "spot") or lt.get("profile", "chapter") != "chapter":
            raise OracleError(f"lights[{i}]: {kind!r} light is not modelled by the oracle")
        lights.append((lt, color))
    return ambient, lights


#: Most objects the oracle takes: golden scenes hold a dozen, and each ray's walk is
#: quadratic in the objects (every crossing recomputes normals of all of them).
MAX_OBJECTS = 64


def oracle_image(path: str | Path, width: int, height: int) -> OracleImage:
    """The oracle's image of the scene file ``path`` at ``width`` × ``height``.

    Raises :class:`OracleError` when the scene has a shape or light it does not model.
    """
    import warnings

    import safe_io

    data = safe_io.read_toml(path, error=OracleError)
    try:  # the oracle reads only what it models; anything else is refused, on one line
        with warnings.catch_warnings():  # an overflow or a deprecated shape: not modelled
            warnings.simplefilter("error")
            objs = _objects(data)
            if len(objs) > MAX_OBJECTS:  # its cost grows as objects squared (it is a check)
                raise OracleError(f"{path}: {len(objs)} objects; the oracle models at most "
                                  f"{MAX_OBJECTS}")
            ambient, lights = _lights(data)
            eye, d = _camera_rays(data["camera"], width, height)
            results = [_render(data, objs, ambient, lights, eye, d, grow)
                       for grow in (0.0, AMBIGUITY_REL, -AMBIGUITY_REL)]
    except (KeyError, TypeError, IndexError, ValueError, AttributeError, ZeroDivisionError,
            OverflowError, Warning) as e:
        raise OracleError(safe_io.one_line(
            f"{path}: not modelled by the oracle ({type(e).__name__}: {e})")) from None
    # Growing or shrinking the objects moves a pixel's value continuously (by ~1e-7)
    # unless it changes what the pixel sees or what shadows it: such pixels are left out.
    color0, ok0, lit0 = results[0]
    covered = ok0.copy()
    for color, ok, _ in results[1:]:
        covered &= ok & (np.abs(color - color0).max(axis=1) <= JUMP)
    q = np.floor(np.clip(color0, 0.0, 1.0) * 65535.0 + 0.5) / 65535.0
    shape = (height, width)
    return OracleImage(q.reshape(height, width, 3), covered.reshape(shape),
                       (lit0 & covered).reshape(shape))
