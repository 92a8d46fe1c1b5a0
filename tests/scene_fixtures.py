"""Small scenes for tests, as dictionaries in the TOML layout."""

from __future__ import annotations


def base_scene() -> dict:
    """A one-sphere-on-a-floor scene, small enough to render in milliseconds."""
    return {
        "camera": {"position": [0, -8, 5], "look_at": [0, 1, 0], "up": [0, 0, 1], "fov": 60},
        "image": {"width": 32, "height": 24, "max_depth": 3},
        "materials": {
            "floor": {"color": [0.8, 0.8, 0.8], "ks": 0.0},
            "ball": {"color": [0.2, 0.4, 1.0]},
        },
        "objects": [
            {"shape": "plane", "normal": [0, 0, 1], "material": "floor"},
            {"shape": "sphere", "center": [0, 0, 1], "radius": 1.0, "material": "ball"},
        ],
        "lights": [
            {"type": "ambient", "color": [1, 1, 1]},
            {"type": "point", "position": [3, -4, 8]},
        ],
    }
