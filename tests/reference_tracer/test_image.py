"""16-bit PNG output round-trips exactly; quantisation is POV-Ray's."""

from __future__ import annotations

import numpy as np
import png
import pytest

from reference_tracer.image import atomic_write, quantize, read_png, write_png8_srgb, write_png16


def test_png16_round_trip_is_exact(tmp_path):
    rng = np.random.default_rng(7)
    q = rng.integers(0, 65536, size=(13, 17, 3))
    img = q / 65535.0
    f = tmp_path / "a.png"
    write_png16(f, img)
    back = read_png(f)
    assert np.array_equal(np.round(back * 65535).astype(int), q)
    with open(f, "rb") as fh:
        _, _, _, info = png.Reader(file=fh).read()
    assert info["bitdepth"] == 16 and info["planes"] == 3


def test_quantize_clips_each_channel_and_rounds_half_up():
    x = np.array([[[-0.2, 0.5, 1.6]]])
    assert quantize(x, 16).tolist() == [[[0, 32768, 65535]]]
    assert quantize(np.array([[[0.5 / 65535, 1.49 / 65535, 0.0]]]), 16).tolist() == [[[1, 1, 0]]]


def test_srgb_preview_encodes_half_as_188(tmp_path):
    f = tmp_path / "p.png"
    write_png8_srgb(f, np.full((2, 2, 3), 0.5))
    with open(f, "rb") as fh:
        _, _, rows, info = png.Reader(file=fh).read()
        first = list(next(iter(rows)))
    assert info["bitdepth"] == 8
    assert first[:3] == [188, 188, 188]  # docs/povray-semantics.md §2


def test_failed_write_leaves_no_partial_file(tmp_path):
    f = tmp_path / "x.png"

    def write_then_fail(fh):
        fh.write(b"\x89PNG partial")
        raise OSError("disk full")

    with pytest.raises(OSError, match="disk full"):
        atomic_write(f, write_then_fail)
    assert list(tmp_path.iterdir()) == []
