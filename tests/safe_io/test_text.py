"""safe_io.text.show: values in one-line messages read as the numbers a user typed."""

from __future__ import annotations

import numpy as np
import pytest

from safe_io.text import show


@pytest.mark.parametrize(("value", "shown"), [
    ([np.float64(0.0), np.float64(0.0), np.float64(-5.0)], "[0.0, 0.0, -5.0]"),
    (np.float32(1.5), "1.5"),
    (np.int64(3), "3"),
    (np.True_, "True"),
    (np.array(2.0), "2.0"),  # a 0-d array is a number too
    ([0, 0, -5.0], "[0, 0, -5.0]"),
    ("camera", "'camera'"),
])
def test_numpy_scalars_are_shown_as_plain_numbers(value, shown):
    """numpy 2 writes a scalar as ``np.float64(-5.0)``; a message shows ``-5.0``, which
    pastes back into a scene file or Python."""
    assert show(value) == shown


def test_the_camera_message_names_plain_numbers(tmp_path):
    """The loader's camera.up message (it formats ``look_at - position``, a numpy array)."""
    from reference_tracer.fields import SceneError
    from reference_tracer.scene import load_scene

    path = tmp_path / "s.toml"
    path.write_text('[camera]\nposition = [0, 0, 5]\nlook_at = [0, 0, 0]\n'
                    '[[lights]]\ntype = "ambient"\n', encoding="utf-8")
    with pytest.raises(SceneError) as e:
        load_scene(path)
    assert str(e.value) == ("camera.up must not be parallel to the view direction "
                            "(look_at - position = [0.0, 0.0, -5.0])")
