"""Every built-in and golden image is the one recorded in tests/data/image_hashes.json.

The record was made before the tracer's redesign (issue 15); a refactor that changes
any pixel by one 16-bit step fails here. Re-record deliberately with
``python scripts/image_hashes.py --write`` and say why in the commit.
"""

from __future__ import annotations

import importlib.util
import json
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]


def _script():
    spec = importlib.util.spec_from_file_location("image_hashes", ROOT / "scripts/image_hashes.py")
    mod = importlib.util.module_from_spec(spec)
    sys.modules["image_hashes"] = mod  # the worker pool pickles its functions by name
    spec.loader.exec_module(mod)
    return mod


hashes = _script()


def test_digest_sees_one_lsb_and_one_ulp():
    img = np.full((4, 5, 3), 0.25)
    base = hashes.digest_image(img)
    lsb = img.copy()
    lsb[2, 3, 1] += 1.0 / 65535.0
    assert hashes.digest_image(lsb)["u16"] != base["u16"]
    ulp = img.copy()
    ulp[2, 3, 1] = np.nextafter(0.25, 1.0)
    assert hashes.digest_image(ulp)["u16"] == base["u16"]  # same PNG
    assert hashes.digest_image(ulp)["f64"] != base["f64"]  # not the same floats
    assert hashes.digest_image(img.reshape(5, 4, 3))["u16"] != base["u16"]  # shape counts


def test_differences_reports_changed_missing_and_new():
    a = {"x": {"u16": "1", "f64": "1"}, "y": {"u16": "2", "f64": "2"}}
    b = {"x": {"u16": "1", "f64": "9"}, "z": {"u16": "3", "f64": "3"}}
    d = hashes.differences(a, b)
    assert len(d) == 2 and any(s.startswith("y:") for s in d) and any(s.startswith("z:") for s in d)
    assert len(hashes.differences(a, b, strict=True)) == 3


@pytest.mark.slow
def test_images_unchanged():
    want = json.loads(hashes.RECORD.read_text(encoding="utf-8"))
    got = hashes.compute_all(workers=2)
    assert not hashes.differences(got, want)
