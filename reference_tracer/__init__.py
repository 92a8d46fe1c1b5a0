"""A minimal, exact numpy reference ray tracer for the illumination chapter (6.4b).

Data flows scene → rays → hits → shading → image: :func:`load_scene` reads and
validates a TOML scene, :func:`render` traces it, :func:`write_png16` stores it.

The names below load on first use (PEP 562), so importing a submodule, the command
line's among them, does not import numpy before that submodule wants it.
"""

from __future__ import annotations

import importlib
import sys
import types
from typing import Any

__version__ = "0.1.0"

#: public name -> submodule that defines it
_EXPORTS = {"SceneError": "fields", "read_png": "image", "write_png16": "image",
            "render_file": "render", "with_overrides": "render",
            "Scene": "scene", "builtin_scenes": "scene", "load_scene": "scene"}

__all__ = ["SceneError", "Scene", "load_scene", "builtin_scenes", "render", "render_file",
           "with_overrides", "write_png16", "read_png", "__version__"]


def __getattr__(name: str) -> Any:
    if name in _EXPORTS:
        value = getattr(importlib.import_module(f".{_EXPORTS[name]}", __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_EXPORTS) | {"render"})


class _Package(types.ModuleType):
    """The package's module type: ``reference_tracer.render`` is the function, as an
    eager ``from .render import render`` made it, even after the submodule of the same
    name is imported (the import system then binds the submodule here; it is ignored,
    and ``sys.modules`` keeps it)."""

    @property
    def render(self):
        return importlib.import_module(".render", __name__).render

    @render.setter
    def render(self, value) -> None:
        pass


sys.modules[__name__].__class__ = _Package
