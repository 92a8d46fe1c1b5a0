"""Probe: can Cycles express the chapter's point-light Lambert term? (docs/peers.md)

The chapter shades a kd surface under a point light as kd·P·C·cosθ·F(d) with
F = 1/(c0 + c1·d + c2·d²) and no 1/π (docs/chapter-formulas.md §3, §6). Cycles renders a
Lambertian surface of albedo ρ as ρ/π·I·cosθ/d². A Light Falloff node of strength 1 gives
d (its ``Linear`` output) and d² (``Constant``), so an emission strength of
``Constant / (c0 + c1·Linear + c2·Constant)`` and a radiant intensity of π·C turn Cycles'
term into the chapter's. This renders a floor that way (albedo kd·P, the Cycles adapter's
scene with the light's node tree replaced, filter width 0.01 px so that a pixel is its
centre) and prints the relative error against the closed form at the pixel centres.

Run with the peers' Python (``bpy`` pins numpy < 2):
``.venv-peers/bin/python benchmarks/cycles_light_falloff.py [--spp N]``.
"""

from __future__ import annotations

import argparse
import math
import tempfile
from pathlib import Path

import numpy as np

C0, C1, C2 = 1.0, 0.5, 0.25
LIGHT = np.array([0.3, 0.2, 1.5])
KD, P, C = 0.7, np.array([0.8, 0.7, 0.6]), np.array([1.0, 0.9, 0.8])
W, H, FOV, HEIGHT = 40, 30, 60.0, 2.0


def floor_scene() -> dict:
    """A floor seen from straight above under one point light (the physical translation's
    input: intensity π·C, attenuation 1/d², replaced by the node tree below)."""
    return {"camera": {"position": [0, 0, HEIGHT], "look_at": [0, 0, 0], "up": [0, 1, 0],
                       "fov": FOV},
            "image": {"max_depth": 2},
            "materials": {"floor": {"color": (KD * P).tolist(), "ka": 0, "kd": 1, "ks": 0}},
            "objects": [{"shape": "plane", "normal": [0, 0, 1], "point": [0, 0, 0],
                         "material": "floor"}],
            "lights": [{"type": "point", "position": LIGHT.tolist(),
                        "color": (math.pi * C).tolist(), "attenuation": [0, 0, 1]}]}


def chapter_falloff(bpy, light) -> None:
    """Replace the light's emission strength by d²·F(d) (Light Falloff and math nodes)."""
    light.use_nodes = True
    nt = light.node_tree
    em = next(n for n in nt.nodes if n.type == "EMISSION")
    fo = nt.nodes.new("ShaderNodeLightFalloff")
    fo.inputs["Strength"].default_value = 1.0
    fo.inputs["Smooth"].default_value = 0.0

    def math_node(op, a, b, c=None):
        m = nt.nodes.new("ShaderNodeMath")
        m.operation = op
        for i, x in enumerate((a, b, c)):
            if x is None:
                continue
            if isinstance(x, float):
                m.inputs[i].default_value = x
            else:
                nt.links.new(x, m.inputs[i])
        return m.outputs[0]

    linear = math_node("MULTIPLY_ADD", fo.outputs["Linear"], C1, C0)  # c1·d + c0
    denom = math_node("MULTIPLY_ADD", fo.outputs["Constant"], C2, linear)  # + c2·d²
    nt.links.new(math_node("DIVIDE", fo.outputs["Constant"], denom), em.inputs["Strength"])


def render(spp: int) -> np.ndarray:
    from optics_checks.adapters import cycles
    from optics_checks.adapters.scene_translation import translate

    tr = translate(floor_scene(), W, H, physical=True)
    bpy = cycles._import_bpy()
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "floor.exr"
        with cycles.quiet_stdout():
            sc = cycles.build_scene(bpy, tr, spp, 0)
            sc.cycles.filter_width = 0.01  # nearly the pixel's centre
            chapter_falloff(bpy, bpy.data.lights["light0"])
            sc.render.filepath = str(path)
            bpy.ops.render.render(write_still=True)
            img = bpy.data.images.load(str(path))
            px = np.array(img.pixels[:], dtype=np.float64).reshape(H, W, 4)
    return px[::-1, :, :3]


def prediction() -> np.ndarray:
    """kd·P·C·cosθ·F(d) at the pixel centres (docs/chapter-formulas.md §6)."""
    t = math.tan(math.radians(FOV) / 2)
    x = (2 * (np.arange(W) + 0.5) / W - 1) * t * HEIGHT
    y = (1 - 2 * (np.arange(H) + 0.5) / H) * t * H / W * HEIGHT
    xx, yy = np.meshgrid(x, y)
    v = np.stack([LIGHT[0] - xx, LIGHT[1] - yy, np.full_like(xx, LIGHT[2])], -1)
    d = np.linalg.norm(v, axis=-1)
    f = (v[..., 2] / d) / (C0 + C1 * d + C2 * d * d)
    return (KD * P * C)[None, None] * f[..., None]


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--spp", type=int, default=16, help="samples per pixel (default 16)")
    args = p.parse_args()
    rel = render(args.spp) / prediction() - 1.0
    print(f"relative error: max {np.abs(rel).max():.3g}, median {np.median(np.abs(rel)):.3g}, "
          f"mean {rel.mean():+.3g} ({W}×{H} px, {args.spp} spp)")


if __name__ == "__main__":
    main()
