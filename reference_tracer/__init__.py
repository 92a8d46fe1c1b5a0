"""A minimal, exact numpy reference ray tracer for the illumination chapter (6.4b).

Data flows scene → rays → hits → shading → image: :func:`load_scene` reads and
validates a TOML scene, :func:`render` traces it, :func:`write_png16` stores it.
"""

from .fields import SceneError
from .image import read_png, write_png16
from .render import render, render_file, with_overrides
from .scene import Scene, builtin_scenes, load_scene

__version__ = "0.1.0"
__all__ = ["SceneError", "Scene", "load_scene", "builtin_scenes", "render", "render_file",
           "with_overrides", "write_png16", "read_png", "__version__"]
