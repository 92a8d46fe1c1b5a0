"""POV-Ray 3.7 as the golden-image oracle: SDL export, headless rendering, golden cases."""

from .export import Export, ExportError, export_scene
from .run import PovrayError, PovrayResult, povray_available, povray_command, render_sdl

__all__ = ["Export", "ExportError", "export_scene", "PovrayError", "PovrayResult",
           "povray_available", "povray_command", "render_sdl"]
