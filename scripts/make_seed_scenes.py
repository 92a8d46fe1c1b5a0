"""Write the chapter's seed scenes as built-in TOML files (reference_tracer/scenes/).

Run from the repository root: ``python scripts/make_seed_scenes.py``. The files are
committed; this script is how they were made and how to change them consistently.
Geometry the chapter does not give is chosen here and documented in each file's header.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

OUT = Path(__file__).resolve().parent.parent / "reference_tracer" / "scenes"
REFERENCE = (OUT / "reference.toml").read_text()

# The reference scene without its [[lights]] tables: variants append their own lights.
BODY = REFERENCE.split("[[lights]]")[0].rstrip() + "\n"


def fmt(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return f'"{v}"'
    if isinstance(v, list | tuple):
        return "[" + ", ".join(fmt(x) for x in v) + "]"
    if isinstance(v, float):
        return repr(round(v, 12))
    return str(v)


def table(header: str, **kv) -> str:
    return f"\n{header}\n" + "".join(f"{k} = {fmt(v)}\n" for k, v in kv.items())


AMBIENT = table("[[lights]]", type="ambient", color=[1, 1, 1])


def write(name: str, header: str, text: str) -> None:
    comment = "".join(f"# {line}\n".replace("# \n", "#\n") for line in header.splitlines())
    (OUT / f"{name}.toml").write_text(comment + "\n" + text)


def reference_variants() -> None:
    base = re.sub(r"^#.*\n", "", BODY, flags=re.M).lstrip()
    intro = "The chapter's reference scene (see reference.toml) lit by "
    write("reference-ambient", intro + "the ambient light only.", base + AMBIENT)
    for k, o in enumerate([(1, 1, -1), (0.5, 1, -1), (0, 1, -1), (-1, 1, -1)], start=1):
        write(f"reference-directional-{k}",
              intro + f"a directional light of orientation {o} (docs/chapter-formulas.md §5).",
              base + AMBIENT + table("[[lights]]", type="directional", direction=list(o)))
    write("reference-point-quadratic",
          intro + "the point light at (0, 0, 10) with C_quad = 0.01 "
          "(docs/chapter-formulas.md §7).\n"
          "C_const = 1 (SIMRenderer's default): A = 0.5 at d = 10. The chapter's 'A ≈ 0.1'\n"
          "is inconsistent with C_quad = 0.01 (docs/chapter-formulas.md §7).",
          base + AMBIENT + table("[[lights]]", type="point", position=[0, 0, 10],
                                 attenuation=[1, 0, 0.01]))
    for theta in (70, 120):
        write(f"reference-spot-{theta}",
              intro + f"a spotlight at (0, 0, 10) pointing (0, 0, -1), full angle {theta}°,\n"
              "C_max = 1, C_min = 0 (the chapter's profile, docs/chapter-formulas.md §8).",
              base + AMBIENT + table("[[lights]]", type="spot", position=[0, 0, 10],
                                     direction=[0, 0, -1], angle=theta, c_max=1, c_min=0))
    for n in (1, 5, 25, 100, 200, 1000):
        write(f"reference-sphere-light-{n}",
              intro + f"a sphere light of centre (0, 0, 10), R = 2, C_quad = 0.005 and\n"
              f"N = {n} area-uniform random points (docs/chapter-formulas.md §10). Set\n"
              "strategy = \"seed-naive\" for the chapter's own θ-uniform recipe (biased).",
              base + AMBIENT + table("[[lights]]", type="sphere", center=[0, 0, 10], radius=2,
                                     samples=n, strategy="random", seed=1,
                                     attenuation=[1, 0, 0.005]))


def mirror_scene(theta: float, depth: int) -> str:
    """Two vertical rectangle mirrors hinged on the z axis, opening angle ``theta``."""
    t = math.radians(theta)
    bis = t / 2
    length, height = 6.0, 3.0
    e1 = [length, 0.0, 0.0]
    e2 = [length * math.cos(t), length * math.sin(t), 0.0]
    # Objects on the bisector; camera outside the wedge mouth on the bisector, raised.
    def on_bis(r):
        return [r * math.cos(bis), r * math.sin(bis)]
    cone_xy, cyl_xy = on_bis(2.2), on_bis(3.4)
    back = 9.0 + 3.0 * (60.0 / theta) ** 0.5
    cam = [*on_bis(back), 5.0]
    fov = 55 if theta >= 60 else 70
    return (
        table("[camera]", position=cam, look_at=[0, 0, 0.8], up=[0, 0, 1], fov=fov)
        + table("[image]", width=640, height=480, background=[0.05, 0.05, 0.1], max_depth=depth)
        + table("[materials.mirror]", color=[1, 1, 1], ka=0, kd=0, ks=0, kr=0.9)
        + table("[materials.floor]", color=[0.8, 0.8, 0.8], ks=0)
        + table("[materials.red]", color=[1, 0, 0])
        + table("[materials.orange]", color=[1, 0.5, 0])
        + table("[[objects]]", shape="plane", point=[0, 0, 0], normal=[0, 0, 1],
                material="floor")
        + table("[[objects]]", shape="rectangle", corner=[0, 0, 0], edge1=e1,
                edge2=[0, 0, height], material="mirror")
        + table("[[objects]]", shape="rectangle", corner=[0, 0, 0], edge1=e2,
                edge2=[0, 0, height], material="mirror")
        + table("[[objects]]", shape="cone", base=[*cone_xy, 0], apex=[*cone_xy, 1.2],
                radius=0.35, material="red")
        + table("[[objects]]", shape="cylinder", base=[*cyl_xy, 0], top=[*cyl_xy, 0.9],
                radius=0.25, material="orange")
        + AMBIENT
        + table("[[lights]]", type="directional", direction=[-0.3, -0.4, -1], color=[0.4] * 3)
        + table("[[lights]]", type="point", position=[*cone_xy, 6], color=[0.7] * 3)
    )


def mirrors() -> None:
    cases = [(60, d) for d in range(1, 6)] + [(90, 4), (45, 8), (30, 10)]
    for theta, depth in cases:
        n = 360 / theta - 1
        write(f"mirrors-{theta}-depth{depth}",
              f"Two plane mirrors at {theta}° (docs/chapter-formulas.md §12), "
              f"recursion level {depth}:\n"
              f"{n:g} images of the cone and the cylinder once the level reaches "
              f"{int(180 / theta) + 1}.\n"
              "Geometry (not in the chapter): vertical 6 x 3 rectangles hinged on the z axis,\n"
              "kr = 0.9; cone and cylinder on the bisector at 2.2 and 3.4 from the hinge;\n"
              "camera on the bisector outside the wedge, farther back for small angles.",
              mirror_scene(theta, depth))


def prism(depth: int) -> str:
    return (
        table("[camera]", position=[4.5, -8, 5.5], look_at=[0, 0.5, 1.2], up=[0, 0, 1], fov=50)
        + table("[image]", width=640, height=480, background=[0.05, 0.05, 0.1],
                max_depth=depth)
        + table("[materials.glass]", color=[0.9, 1.0, 0.95], ka=0, kd=0, ks=0.4, n=60, kt=1,
                ior=1.66)
        + table("[materials.disc]", color=[0.8, 0.8, 0.8], ks=0)
        + table("[materials.blue]", color=[0.2, 0.3, 1])
        + table("[materials.green]", color=[0, 1, 0])
        + table("[[objects]]", shape="disk", center=[0, 0, 0], normal=[0, 0, 1], radius=4,
                material="disc")
        + table("[[objects]]", shape="box", center=[0, 0, 1.26], size=[2, 1.4, 2.5],
                material="glass")
        + table("[[objects]]", shape="sphere", center=[-1.2, 3.5, 1], radius=1, material="blue")
        + table("[[objects]]", shape="torus", center=[1.6, 3.2, 1.0], axis=[0.4, -1, 0.6],
                major_radius=0.9, minor_radius=0.3, material="green")
        + AMBIENT
        + table("[[lights]]", type="point", position=[3, -5, 9], color=[0.8] * 3)
    )


def prisms() -> None:
    for depth in (1, 2, 3, 4, 5, 6, 7, 20):
        write(f"prism-depth{depth}",
              "The chapter's transparent rectangular prism, n = 1.66 "
              "(docs/chapter-formulas.md §13),\n"
              f"recursion level {depth}. θc = 37.04°: light entering one face is totally\n"
              "reflected at every adjacent face. Geometry (not in the chapter): a 2 x 1.4 x 2.5\n"
              "clear box 0.01 above a disc of radius 4 (coincident faces would z-fight),\n"
              "a blue sphere and a green torus behind it.",
              prism(depth))


if __name__ == "__main__":
    reference_variants()
    mirrors()
    prisms()
    print(f"wrote {len(list(OUT.glob('*.toml')))} scenes to {OUT}")
