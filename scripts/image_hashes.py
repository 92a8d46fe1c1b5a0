"""Record or check the SHA-256 of every image the tracer makes for the built-in and golden scenes.

The record (``tests/data/image_hashes.json``) proves that a refactor left the images
unchanged. Entries, keyed ``KIND:NAME``:

``scene:NAME``
    the built-in scene ``NAME`` rendered at 160×120 (float64, the default precision);
``scene32:NAME``
    the same at ``precision = "float32"`` (new with the precision parameter);
``golden:NAME``
    the tracer's image of golden case ``NAME`` at the case's size, as
    :func:`reference_tracer.povray.golden.check_case` renders it;
``golden-emulated:NAME``
    for ``exact-contact`` cases, the render with POV-Ray's tolerances emulated;
``golden-mask:NAME``
    for ``masked`` cases, the agreement mask (:func:`golden.agreement_mask`).

Each entry holds two digests:

``u16``
    SHA-256 of ``"HxWx3:"`` followed by the 16-bit quantised pixels
    (:func:`reference_tracer.image.quantize`, POV-Ray's rounding), big-endian,
    row-major: exactly what the PNG stores, without the PNG container (whose zlib
    stream could change with the zlib version). Masks: of ``"HxW:"`` and one byte per
    pixel. This is the digest the test requires on every machine.
``f64``
    SHA-256 of the raw float64 (or float32) pixel array, little-endian, row-major:
    bit identity of the linear image. It is stricter, but numpy's SIMD transcendental
    functions may differ by an ulp between CPUs, so it is compared only with
    ``--strict`` (on the machine that recorded it, it proves bit identity).

Usage::

    python scripts/image_hashes.py --write          # record
    python scripts/image_hashes.py                  # check (u16), exit 1 on a difference
    python scripts/image_hashes.py --strict         # check u16 and f64
"""

from __future__ import annotations

import argparse
import hashlib
import json
import multiprocessing
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
RECORD = ROOT / "tests" / "data" / "image_hashes.json"
SIZE = (160, 120)


def digest_image(img: np.ndarray) -> dict[str, str]:
    """The ``u16`` and ``f64`` digests of a linear (H, W, 3) image (see module doc)."""
    from reference_tracer.image import quantize

    h, w, c = img.shape
    u16 = hashlib.sha256(f"{h}x{w}x{c}:".encode())
    u16.update(quantize(img).astype(">u2").tobytes())
    raw = hashlib.sha256(f"{h}x{w}x{c}:{img.dtype.str}:".encode())
    raw.update(np.ascontiguousarray(img).astype(img.dtype.newbyteorder("<")).tobytes())
    return {"u16": u16.hexdigest(), "f64": raw.hexdigest()}


def digest_mask(mask: np.ndarray) -> dict[str, str]:
    h, w = mask.shape
    d = hashlib.sha256(f"{h}x{w}:".encode())
    d.update(np.ascontiguousarray(mask, dtype=np.uint8).tobytes())
    return {"u16": d.hexdigest(), "f64": d.hexdigest()}


def items() -> list[str]:
    """Every entry key, in a fixed order."""
    from reference_tracer.povray import golden
    from reference_tracer.scene import builtin_scenes

    keys = [f"scene:{n}" for n in builtin_scenes()]
    keys += [f"scene32:{n}" for n in builtin_scenes()]
    for c in golden.read_manifest().cases:
        keys.append(f"golden:{c.name}")
        if c.tolerance == "exact-contact":
            keys.append(f"golden-emulated:{c.name}")
        if c.tolerance == "masked":
            keys.append(f"golden-mask:{c.name}")
    return keys


def compute(key: str) -> tuple[str, dict[str, str] | None]:
    """The digests of one entry (None: the entry cannot be made here, e.g. no float32)."""
    from reference_tracer.povray import golden
    from reference_tracer.render import render, with_overrides
    from reference_tracer.scene import load_scene

    kind, name = key.split(":", 1)
    if kind in ("scene", "scene32"):
        kw = {}
        if kind == "scene32":
            import inspect

            if "precision" not in inspect.signature(with_overrides).parameters:
                return key, None
            kw["precision"] = "float32"
        scene = with_overrides(load_scene(name), *SIZE, **kw)
        return key, digest_image(render(scene, workers=1)[0])
    case = {c.name: c for c in golden.read_manifest().cases}[name]
    scene = case.load(golden.DEFAULT_ROOT)
    if kind == "golden":
        return key, digest_image(render(scene, workers=1)[0])
    if kind == "golden-emulated":
        return key, digest_image(render(scene, workers=1, world=golden.PovrayToleranceWorld)[0])
    if kind == "golden-mask":
        return key, digest_mask(golden.agreement_mask(scene, case.mask))
    raise ValueError(f"unknown entry kind {kind!r}")


def compute_all(workers: int = 2, keys: list[str] | None = None) -> dict[str, dict[str, str]]:
    """Digests of every entry, rendered on ``workers`` processes (one entry per task)."""
    keys = items() if keys is None else keys
    if workers > 1:
        with multiprocessing.get_context("fork").Pool(workers) as pool:
            pairs = pool.map(compute, keys, chunksize=1)
    else:
        pairs = [compute(k) for k in keys]
    return {k: v for k, v in pairs if v is not None}


def differences(got: dict, want: dict, strict: bool = False) -> list[str]:
    """Lines describing each entry whose digests differ (missing entries included)."""
    out = []
    for key in sorted(set(got) | set(want)):
        if key not in got:
            out.append(f"{key}: recorded but not rendered")
        elif key not in want:
            out.append(f"{key}: rendered but not recorded (run --write)")
        elif got[key]["u16"] != want[key]["u16"]:
            out.append(f"{key}: 16-bit image differs")
        elif strict and got[key]["f64"] != want[key]["f64"]:
            out.append(f"{key}: float image differs (16-bit image identical)")
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--write", action="store_true", help="record the digests")
    ap.add_argument("--strict", action="store_true", help="compare the float digests too")
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args(argv)
    got = compute_all(args.workers)
    if args.write:
        RECORD.parent.mkdir(parents=True, exist_ok=True)
        RECORD.write_text(json.dumps(got, indent=1, sort_keys=True) + "\n", encoding="utf-8")
        print(f"recorded {len(got)} entries in {RECORD.relative_to(ROOT)}")
        return 0
    want = json.loads(RECORD.read_text(encoding="utf-8"))
    diff = differences(got, want, args.strict)
    for line in diff:
        print(line)
    print(f"{len(got) - len(diff)} of {len(got)} entries unchanged")
    if diff and args.strict and _avx512():
        print("note: numpy dispatches AVX-512 routines on this CPU, whose float64 results "
              "can differ by an ulp from the AVX2 ones the record was made with; compare "
              f"at that level with NPY_DISABLE_CPU_FEATURES='{AVX2_LEVEL}' "
              "(docs/architecture.md, 'Float bits and the CPU')")
    return 1 if diff else 0


#: numpy's CPU features to switch off for the record's level (AVX2, numpy's X86_V3).
AVX2_LEVEL = "X86_V4 AVX512_ICL AVX512_SPR"


def _avx512() -> bool:
    """Whether numpy uses any AVX-512 (X86_V4 or later) routine in this process."""
    try:
        from numpy._core._multiarray_umath import __cpu_features__ as features
    except ImportError:  # another numpy layout: say nothing rather than guess
        return False
    return any(features.get(k, False) for k in ("X86_V4", "AVX512_SKX", "AVX512_ICL",
                                                 "AVX512_SPR"))


if __name__ == "__main__":
    sys.exit(main())
