"""Images formed by two plane mirrors at an angle (docs/verification-methods.md §7).

Mirror M1 lies along φ = 0 and M2 along φ = θ; the object is at polar angle α ∈ (0, θ).
The exact number of images seen from *somewhere* is

    N = ⌈(180° − α)/θ⌉ + ⌈(180° − θ + α)/θ⌉ − [360/θ is an even integer],

which reduces to the textbook rule when 360/θ is an integer (n − 1 for n even; n − 1 on
the bisector and n off it for n odd) and is ⌊n⌋ or ⌊n⌋ + 1 otherwise (θ = 50° on the
bisector gives 8, not 7).
"""

from __future__ import annotations

import math

import numpy as np

from ..protocol import Subject
from ..registry import check
from ..results import Outcome, worst_case
from ..scenes import two_mirror_scene
from ._imaging import MEASURED, PREDICTED, View, circle_mask, render_all, save_failure

#: Tolerance (in units of 360/θ or of degrees) for deciding that a ratio is an integer.
INTEGER_TOL = 1e-9


def _validate(theta_deg: float, alpha_deg: float) -> None:
    if not 0.0 < theta_deg <= 180.0:
        raise ValueError(f"mirror angle must be in (0, 180] degrees, got {theta_deg}")
    if not 0.0 < alpha_deg < theta_deg:
        raise ValueError(f"object angle must be in (0, {theta_deg}) degrees, got {alpha_deg}")


def _ceil(x: float) -> int:
    return math.ceil(x - INTEGER_TOL)


def _even_integer(x: float) -> bool:
    r = round(x)
    return abs(x - r) < INTEGER_TOL and r % 2 == 0


def mirror_image_count(theta_deg: float, alpha_deg: float) -> int:
    """Number of distinct images of a point between two plane mirrors.

    Parameters
    ----------
    theta_deg : float
        Angle between the mirrors, degrees, in (0, 180].
    alpha_deg : float
        Polar angle of the object measured from the first mirror, degrees, in (0, θ).

    Returns
    -------
    int
        Distinct virtual-image positions visible from somewhere (infinite mirrors). At
        the degenerate object positions (the bisector for odd 360/θ, or
        frac((180 − α)/θ) = frac(360/θ)) this is the value at that exact position.

    Notes
    -----
    Method of images: the chain starting at M1 has ⌈(180° − α)/θ⌉ images, the one
    starting at M2 ⌈(180° − β)/θ⌉ with β = θ − α, and the two last images coincide
    exactly when 360/θ is an even integer (docs/verification-methods.md §7).

    Examples
    --------
    >>> mirror_image_count(90, 45), mirror_image_count(72, 36), mirror_image_count(72, 20)
    (3, 4, 5)
    >>> mirror_image_count(50, 25)
    8
    """
    _validate(theta_deg, alpha_deg)
    n1 = _ceil((180.0 - alpha_deg) / theta_deg)
    n2 = _ceil((180.0 - theta_deg + alpha_deg) / theta_deg)
    return n1 + n2 - int(_even_integer(360.0 / theta_deg))


def _wrap(phi: float) -> float:
    """Angle in (−180, 180]."""
    p = math.fmod(phi, 360.0)
    if p <= -180.0:
        p += 360.0
    elif p > 180.0:
        p -= 360.0
    return p


def virtual_images(theta_deg: float, alpha_deg: float) -> list[float]:
    """Polar angles (degrees, in (−180, 180]) of the distinct images, by explicit reflection.

    Each chain reflects alternately in M1 (φ → −φ) and M2 (φ → 2θ − φ) while the current
    image lies strictly in front of the next mirror (φ ∈ (0°, 180°) for M1, (θ − 180°, θ)
    for M2); coincident positions are merged. An independent enumeration of what
    :func:`mirror_image_count` counts.
    """
    _validate(theta_deg, alpha_deg)
    tol = 1e-7

    def in_front(phi: float, mirror: int) -> bool:
        p = _wrap(phi)
        if mirror == 1:
            return tol < p < 180.0 - tol
        q = _wrap(p - theta_deg)
        return -180.0 + tol < q < -tol

    found: list[float] = []
    for first in (1, 2):
        phi, mirror = alpha_deg, first
        while in_front(phi, mirror):
            phi = -phi if mirror == 1 else 2.0 * theta_deg - phi
            found.append(_wrap(phi))
            mirror = 3 - mirror
    distinct: list[float] = []
    for p in found:
        if all(abs(_wrap(p - q)) > tol for q in distinct):
            distinct.append(p)
    return sorted(distinct)


def images_seen_from(theta_deg: float, alpha_deg: float, eye_deg: float) -> list[float]:
    """Images visible from an eye inside the wedge at polar angle ``eye_deg``.

    Unfolding the wedge, the copies of the object sit at 2kθ ± α; the eye sees the copy at
    ψ iff the straight line to it turns by less than 180° about the hinge,
    |ψ − eye| < 180°. A single eye sees a window of 360°, so for non-even 360/θ it may
    see fewer than :func:`mirror_image_count` images (which counts every eye position).

    Returns
    -------
    list of float
        Unfolded angles ψ of the visible images (the object itself excluded).
    """
    _validate(theta_deg, alpha_deg)
    if not 0.0 < eye_deg < theta_deg:
        raise ValueError(f"eye angle must be in (0, {theta_deg}) degrees, got {eye_deg}")
    kmax = int(360.0 / theta_deg) + 2
    seen = []
    for k in range(-kmax, kmax + 1):
        for psi in (2 * k * theta_deg + alpha_deg, 2 * k * theta_deg - alpha_deg):
            if abs(psi - eye_deg) < 180.0 and not (k == 0 and psi == alpha_deg):
                seen.append(psi)
    return sorted(seen)


def window_margin(theta_deg: float, alpha_deg: float, eye_deg: float) -> float:
    """Smallest angular distance (degrees) of any copy from the eye's 360° window edge."""
    kmax = int(360.0 / theta_deg) + 2
    psi = np.array([2 * k * theta_deg + s * alpha_deg for k in range(-kmax, kmax + 1)
                    for s in (1, -1)])
    return float(np.min(np.abs(np.abs(psi - eye_deg) - 180.0)))


#: (θ, α) rendered: the even cases 90°, 60°, 45°, 30°, the odd case 72° and the
#: non-integer case 50° (360/θ = 7.2), each on and off the bisector, and further
#: non-integer cases (70°, 100°, 80°).
RENDER_CONFIGS = ((90.0, 45.0), (90.0, 33.0), (60.0, 30.0), (60.0, 21.0), (45.0, 22.5),
                  (45.0, 16.0), (30.0, 15.0), (30.0, 11.0), (72.0, 36.0), (72.0, 29.0),
                  (50.0, 25.0), (50.0, 19.0), (70.0, 35.0), (100.0, 50.0), (80.0, 31.0))
#: Minimum margin (degrees) between a copy and an eye's window edge: rays to such a copy
#: pass close to the hinge, where a finite ball is only partly visible. The ball spans
#: ±4.6° as seen from the hinge (radius 0.08 at distance 1).
MIN_MARGIN = 8.0
RENDER_SIZE = 128
#: Pixels brighter than this (of radiance 1 for the object) belong to an image.
THRESHOLD = 0.5


def choose_eyes(theta_deg: float, alpha_deg: float, max_eyes: int = 3) -> list[float]:
    """Eye angles with a safe window margin, chosen greedily to see as many images as possible.

    For non-even 360/θ no single eye sees every image; the union of what the chosen eyes
    see is reported by the render check.
    """
    cands = [f * theta_deg for f in np.linspace(0.1, 0.9, 33)]
    cands = [e for e in cands if window_margin(theta_deg, alpha_deg, e) >= MIN_MARGIN]
    eyes: list[float] = []
    covered: set[float] = set()
    def seen(e: float) -> set[float]:
        return {round(_wrap(p), 6) for p in images_seen_from(theta_deg, alpha_deg, e)}

    for _ in range(max_eyes):
        gains = {e: len(seen(e) - covered) for e in cands}
        best = max(cands, key=lambda e: (gains[e], window_margin(theta_deg, alpha_deg, e)),
                   default=None)
        if best is None or (eyes and gains[best] == 0):
            break
        eyes.append(best)
        covered |= seen(best)
    return eyes


def count_blobs(image: np.ndarray, threshold: float = THRESHOLD) -> int:
    """Connected bright regions (8-connectivity) of an (H, W, 3) linear image."""
    from scipy import ndimage

    mask = image.max(axis=2) > threshold
    _, count = ndimage.label(mask, structure=np.ones((3, 3), dtype=bool))
    return int(count)


def _configs() -> list[tuple[float, float, float, str]]:
    return [(theta, alpha, eye, f"mirrors_{theta:g}_{alpha:g}_{eye:.3f}")
            for theta, alpha in RENDER_CONFIGS for eye in choose_eyes(theta, alpha)]


def required_depth(theta_deg: float, alpha_deg: float) -> int:
    """Smallest ``max_depth`` showing every image: the longer reflection chain, plus the
    level of the final (ambient) shading (level 1 = no reflection)."""
    n1 = _ceil((180.0 - alpha_deg) / theta_deg)
    n2 = _ceil((180.0 - theta_deg + alpha_deg) / theta_deg)
    return max(n1, n2) + 1


def check_scenes(s: Subject) -> dict[str, dict]:
    """The scenes this check renders (for :mod:`.render_energy_bound`); ``max_depth`` is
    :func:`required_depth`, so a renderer one bounce short loses the farthest images."""
    return {name: two_mirror_scene(theta, alpha, eye, max_depth=required_depth(theta, alpha))
            for theta, alpha, eye, name in _configs()}


@check("mirrors_image_count", ("render", "mirrors"), {"render"},
       "two plane mirrors at θ = 90°, 60°, 45°, 30°, 72° and non-integer 360/θ (50°, on and "
       "off the bisector; 70°, 80°, 100°): rendered images of a bright ball match the method "
       "of images")
def mirrors_image_count(s: Subject) -> Outcome:
    rows = []
    imgs = render_all(s, check_scenes(s))
    failed = []
    for theta, alpha, eye, name in _configs():
        img = imgs[name]
        expected = len(images_seen_from(theta, alpha, eye)) + 1  # + the object
        rows.append((theta, alpha, eye, mirror_image_count(theta, alpha), expected,
                     count_blobs(img)))
        if rows[-1][5] != expected:
            failed.append((name, img))
    if not rows:
        return Outcome(False, message="no eye position with a safe margin; nothing rendered")
    a = np.array(rows)
    err = np.abs(a[:, 5] - a[:, 4])
    out = worst_case(err, 0.5, {"theta_deg": a[:, 0], "alpha_deg": a[:, 1],
                                "eye_deg": a[:, 2], "images_from_somewhere": a[:, 3],
                                "expected_blobs_from_this_eye": a[:, 4],
                                "rendered_blobs": a[:, 5]}, "|blobs − expected|")
    covered = []
    for theta, alpha in RENDER_CONFIGS:
        seen = {round(_wrap(p), 6) for r in rows if (r[0], r[1]) == (theta, alpha)
                for p in images_seen_from(theta, alpha, r[2])}
        covered.append(f"{theta:g}/{alpha:g}: {len(seen)} of {mirror_image_count(theta, alpha)}")
    out.message += "; images covered by the rendered eyes (θ/α): " + ", ".join(covered)
    configs = {name: (theta, alpha, eye) for theta, alpha, eye, name in _configs()}
    for name, img in failed:
        out.message += "; " + save_failure(s, f"mirrors_image_count_{name}", img, [
            (img.max(axis=2) > THRESHOLD, MEASURED),
            (predicted_outlines(*configs[name], img.shape[1], img.shape[0]), PREDICTED)])
    return out


def predicted_outlines(theta_deg: float, alpha_deg: float, eye_deg: float, width: int,
                       height: int) -> np.ndarray:
    """Pixels (H, W) outlining where the ball and each image the eye sees must appear.

    A plane mirror's virtual image is the object reflected: the copy at unfolded angle ψ
    (:func:`images_seen_from`) sits at distance ``radius`` from the hinge, and the camera
    sees it where it projects (the ball's outline: a circle of its radius on z = 0)."""
    scene = two_mirror_scene(theta_deg, alpha_deg, eye_deg)
    view = View(**{k: tuple(v) if isinstance(v, list) else v
                   for k, v in scene["camera"].items()})
    ball = scene["objects"][2]
    radius = math.hypot(*ball["center"][:2])
    mask = np.zeros((height, width), dtype=bool)
    for psi in [alpha_deg, *images_seen_from(theta_deg, alpha_deg, eye_deg)]:
        centre = (radius * math.cos(math.radians(psi)), radius * math.sin(math.radians(psi)))
        mask |= circle_mask(view, width, height, centre, ball["radius"])
    return mask
