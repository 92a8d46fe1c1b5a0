"""The ball-lens caustic as a ``speed-error`` scene (docs/caustics.md §7, docs/peers.md).

Parallel light through a glass ball (R = 1, n = 1.5, Fresnel) onto a matte screen at
z = 1.8, beyond the paraxial focus (1.5), seen from the axis
(:func:`optics_checks.checks.render_caustics.ball_scene`). Not at the focus: there a
spike of ~10 % of the flux within ρ = 0.01 sits on the pixel corner, and a gather disc
larger than a pixel counts it in four pixels, a bias (+0.005 to +0.008 of the flux at
110 px, measured) above the noise of 50 000 photons. The
error of a render is the RMSE, over the radii :attr:`CausticScene.radii`, of the flux
fraction within ρ against the closed form of the direct path
(:func:`optics_checks.checks._ball_lens.encircled_fraction`); the image is normalised by
the pixel value ``P0`` of the unobstructed screen, which is itself a closed form in each
renderer's units (no second render):

==============  =========================================  ===============================
renderer        how it renders the caustic (``count``)      P0 (kd = 1, irradiance C = 1)
==============  =========================================  ===============================
reference       its photon map (``[photons] count``)        kd·C = 1 (the chapter)
POV-Ray 3.7     its photons (the approximate export,        the dimmed colour: the light
                docs/caustics.md §9: spacing from the        is dimmed 1/4096 so the 16-bit
                count)                                       PNG (clipped at 1) holds the
                                                             caustic's peak
Mitsuba 3       ``ptracer`` (``count`` light paths per      kd·E/π = 1/π
                pixel, :mod:`.adapters.mitsuba_caustics`)
==============  =========================================  ===============================

Cycles and LuxCore are skipped with the reason (:data:`UNSUPPORTED`). The internal-path
flux (≤ 2·10⁻⁴ within these radii) and the kernel's blur (gather radius 6·10⁻³) are the
floor a photon map's error levels off at.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

#: Why a renderer has no caustic series.
UNSUPPORTED = {
    "cycles": "not expressed: the shared translation (adapters/scene_translation.py) has no "
              "directional light, and a camera path through a smooth dielectric cannot "
              "reach a delta light; Cycles' manifold next-event estimation (shadow "
              "caustics) is not enabled by the adapter (not tried)",
    "luxcore": "not expressed: the shared translation has no directional light, and the "
               "adapter's PATHCPU traces from the camera only (LuxCore's light tracing, "
               "path.hybridbackforward, is not configured: not tried)",
}
#: Photon counts (reference, POV-Ray) and light paths per pixel (Mitsuba).
COUNTS = {"photons": (12_500, 50_000, 200_000, 800_000),
          "povray-photons": (12_500, 50_000, 200_000, 800_000), "particles": (4, 16, 64, 256)}
MODELS = {"reference": "photons", "povray": "povray-photons", "mitsuba": "particles"}
POVRAY_DIM = 1.0 / 4096.0


class Unsupported(Exception):
    """A renderer that cannot render a speed-error scene (the message says why)."""


@dataclass(frozen=True)
class CausticScene:
    """The ball lens on a screen at ``z_screen``, ``pixels``² over ±``half``."""

    name: str
    z_screen: float = 1.8
    half: float = 0.33
    pixels: int = 110
    gather: float = 6e-3
    radii: tuple[float, ...] = (0.1, 0.15, 0.2, 0.25, 0.3)

    @property
    def width(self) -> int:
        return self.pixels

    @property
    def height(self) -> int:
        return self.pixels

    def model(self, impl: str) -> str:
        """How ``impl`` renders the caustic; :class:`Unsupported` with the reason if not."""
        if impl in MODELS:
            return MODELS[impl]
        raise Unsupported(UNSUPPORTED.get(impl, f"{impl}: no caustic rendering known"))

    def counts(self, model: str) -> tuple[int, ...]:
        return COUNTS[model]

    def samples(self, model: str, count: int) -> int:
        """Photons shot at the ball, or light paths traced (``count`` per pixel)."""
        return count * self.pixels * self.pixels if model == "particles" else count

    def scene(self, model: str, count: int) -> dict[str, Any]:
        """The project-format scene for ``model`` at ``count``."""
        from .checks.render_caustics import ball_scene

        photons = count if model != "particles" else 1000  # Mitsuba ignores the map's count
        sc = ball_scene(self.z_screen, self.half, self.pixels, self.gather, photons)
        if model == "povray-photons":
            sc["lights"][0]["color"] = [POVRAY_DIM] * 3
        return sc

    def p0(self, model: str) -> float:
        """Pixel value of the unobstructed screen under ``model`` (closed form)."""
        return {"photons": 1.0, "povray-photons": POVRAY_DIM, "particles": 1.0 / math.pi}[model]

    def prediction(self) -> np.ndarray:
        """Direct-path flux fraction within each radius (the oracle)."""
        from .checks import _ball_lens as lens

        return np.array([lens.encircled_fraction(r, 1.5, self.z_screen) for r in self.radii])

    def measured(self, img: np.ndarray, model: str) -> np.ndarray:
        """Flux fraction within each radius in ``img``."""
        from .checks.render_caustics import encircled

        return np.array([encircled(img, self.p0(model), self.half, r) for r in self.radii])

    def error(self, img: np.ndarray, model: str) -> float:
        """RMSE of the flux fractions over :attr:`radii` against the closed form."""
        return float(np.sqrt(np.mean((self.measured(img, model) - self.prediction()) ** 2)))


def render_caustic(impl: str, scene_dict: dict[str, Any], count: int) -> np.ndarray:
    """The image of a caustic scene by ``impl`` (in this process: the timed child)."""
    w, h = scene_dict["image"]["width"], scene_dict["image"]["height"]
    if impl == "mitsuba":
        import mitsuba

        from .adapters.mitsuba_caustics import caustic_scene_dict

        mitsuba.set_variant("scalar_rgb")
        sc = mitsuba.load_dict(caustic_scene_dict(scene_dict, w, h, spp=count))
        return np.array(mitsuba.render(sc), np.float64)[..., :3]
    import tempfile
    from pathlib import Path

    from .scenes import write_scene

    with tempfile.TemporaryDirectory() as tmp:
        path = write_scene(Path(tmp) / "scene.toml", scene_dict)
        if impl == "povray":
            from .adapters import reference_povray as bridge

            return bridge.render_sdl(bridge.export_sdl(path, w, h, approximate=True), w, h)
        from .protocol import load_implementation

        return np.asarray(load_implementation(impl).render(str(path), w, h), np.float64)
