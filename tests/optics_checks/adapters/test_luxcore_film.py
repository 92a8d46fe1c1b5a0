"""LuxCore's film sums its samples in float32: the one failure left on LuxCore.

``render_mirror_weight`` renders a uniform image of value kr·E and allows 64 float32 ulps
(``_imaging.REL_TOL``). LuxCore returns the mean of N samples summed in float32, whose
rounding grows with N (docs/peers.md: 0.7–2.5 ulps at 16 spp, 23–51 at 128, 333–479 at
1024; LuxCore is not bit-reproducible), so at the adapter's 128 spp the check failed at
1.2 × its bound in the table's run.
"""

from __future__ import annotations

import numpy as np
import pytest
from production_peers import peer_module

from optics_checks.adapters.scene_translation import translate
from optics_checks.checks import render_weights


@pytest.mark.slow  # LuxCore renders (README, Development: the quick loop skips them)
def test_luxcore_film_rounding_grows_with_the_sample_count():
    lux = peer_module("luxcore")
    tr = translate(render_weights.mirror_scenes(None)["mirror_kr0.6"], render_weights.W,
                   render_weights.H)
    pred = 0.6 * np.array([1.0, 0.8, 0.5])

    def ulps(spp: int) -> float:
        img = lux.render_translation(tr, spp=spp, raster_fix=True)
        return float((np.abs(img - pred) / pred).max() / 2.0**-24)

    few, many = ulps(16), ulps(1024)
    assert few < 8.0, few  # 16 equal samples: a few ulps
    assert many > 64.0 and many > 20.0 * few, (few, many)  # past the check's allowance
