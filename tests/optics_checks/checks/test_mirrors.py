import math

import numpy as np
import pytest

from optics_checks.checks.mirrors import (
    choose_eyes,
    images_seen_from,
    mirror_image_count,
    virtual_images,
    window_margin,
)

#: (θ, α, N): textbook cases, the odd-n bisector rule, and docs/verification-methods.md §7's
#: non-integer examples (θ = 50° on the bisector gives 8, not 7).
HAND_PICKED = [
    (90, 45, 3), (90, 30, 3), (60, 30, 5), (60, 10, 5), (45, 22.5, 7), (30, 15, 11),
    (36, 18, 9), (120, 60, 2), (120, 30, 3), (72, 36, 4), (72, 20, 5),
    (50, 25, 8), (50, 1, 7), (50, 10, 7), (50, 45, 7), (100, 50, 4), (100, 20, 3),
    (80, 5, 5), (80, 40, 4), (70, 35, 6), (70, 3, 5), (144, 72, 2), (720 / 7, 50, 4),
    (720 / 7, 20, 3),
    (180, 90, 1),
]


@pytest.mark.parametrize("theta, alpha, expected", HAND_PICKED)
def test_image_count_matches_the_exact_rule(theta, alpha, expected):
    assert mirror_image_count(theta, alpha) == expected


@pytest.mark.parametrize("n", [2, 4, 6, 8, 12, 24])
def test_even_n_gives_n_minus_1_for_every_position(n):
    theta = 360 / n
    assert {mirror_image_count(theta, a) for a in np.linspace(0.01, 0.99, 37) * theta} == {n - 1}


@pytest.mark.parametrize("n", [3, 5, 7, 9])
def test_odd_n_gives_n_minus_1_on_the_bisector_and_n_off_it(n):
    theta = 360 / n
    assert mirror_image_count(theta, theta / 2) == n - 1
    assert mirror_image_count(theta, 0.3 * theta) == n
    assert mirror_image_count(theta, 0.8 * theta) == n


def test_non_integer_n_sees_ceil_n_for_a_fraction_frac_n_of_positions():
    theta = 50.0  # n = 7.2
    alphas = (np.arange(100_000) + 0.5) / 100_000 * theta
    counts = np.array([mirror_image_count(theta, a) for a in alphas[::100]])
    assert set(counts) == {7, 8}
    assert np.mean(counts == 8) == pytest.approx(0.2, abs=0.01)


def _configs():
    rng = np.random.default_rng(1)
    out = [(t, a) for t, a, _ in HAND_PICKED]
    while len(out) < len(HAND_PICKED) + 25:
        theta = float(rng.uniform(20, 170))
        alpha = float(rng.uniform(0.02, 0.98) * theta)
        x, n = (180 - alpha) / theta, 360 / theta
        if abs((x % 1) - (n % 1)) > 1e-6 and abs(alpha - theta / 2) > 1e-6:
            out.append((theta, alpha))
    return out


@pytest.mark.parametrize("theta, alpha", _configs())
def test_closed_form_agrees_with_explicit_reflection_chains(theta, alpha):
    assert len(virtual_images(theta, alpha)) == mirror_image_count(theta, alpha)


@pytest.mark.parametrize("theta, alpha", _configs())
def test_union_over_eye_positions_is_the_image_count(theta, alpha):
    eyes = np.concatenate([[1e-9, theta - 1e-9], np.linspace(0.001, 0.999, 97) * theta])
    seen = {round(math.remainder(p, 360.0), 6) for e in eyes
            for p in images_seen_from(theta, alpha, e)}
    assert len(seen) == mirror_image_count(theta, alpha)


def test_one_eye_sees_every_image_when_n_is_even():
    for theta in (90, 60, 45, 30):
        for eye in np.linspace(0.05, 0.95, 7) * theta:
            assert len(images_seen_from(theta, theta / 3, eye)) == 360 / theta - 1


@pytest.mark.parametrize("theta, alpha", [(0, 1), (190, 10), (60, 0), (60, 60)])
def test_invalid_geometry_is_rejected(theta, alpha):
    with pytest.raises(ValueError):
        mirror_image_count(theta, alpha)


def test_chosen_eyes_keep_a_safe_margin():
    from optics_checks.checks.mirrors import MIN_MARGIN, RENDER_CONFIGS

    for theta, alpha in RENDER_CONFIGS:
        eyes = choose_eyes(theta, alpha)
        assert eyes, (theta, alpha)
        assert all(window_margin(theta, alpha, e) >= MIN_MARGIN for e in eyes)


@pytest.mark.parametrize("theta, alpha", [(90.0, 33.0), (72.0, 29.0), (50.0, 25.0)])
def test_predicted_outlines_ring_every_blob_of_a_correct_render(theta, alpha, tmp_path):
    """The diagnostic's magenta marks: one ring per expected image, each around a bright
    blob of the reference's render and none around darkness."""
    from scipy import ndimage

    from optics_checks.adapters.reference import ReferenceAdapter
    from optics_checks.checks.mirrors import (
        RENDER_SIZE,
        THRESHOLD,
        choose_eyes,
        images_seen_from,
        predicted_outlines,
        required_depth,
    )
    from optics_checks.scenes import two_mirror_scene, write_scene

    eye = choose_eyes(theta, alpha)[0]
    path = write_scene(tmp_path / "m.toml", two_mirror_scene(
        theta, alpha, eye, max_depth=required_depth(theta, alpha)))
    img = ReferenceAdapter().render(str(path), RENDER_SIZE, RENDER_SIZE)
    rings = predicted_outlines(theta, alpha, eye, RENDER_SIZE, RENDER_SIZE)
    filled = ndimage.binary_fill_holes(rings)
    labels, n = ndimage.label(filled, structure=np.ones((3, 3), dtype=bool))
    assert n == len(images_seen_from(theta, alpha, eye)) + 1
    bright = img.max(axis=2) > THRESHOLD
    for k in range(1, n + 1):
        assert bright[labels == k].mean() > 0.3  # each ring holds its blob
    assert not (bright & ~ndimage.binary_dilation(filled, iterations=2)).any()
