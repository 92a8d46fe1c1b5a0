"""Photon mapping for caustics, used only by scenes with a ``[photons]`` table (docs/caustics.md).

Photons are emitted from the lights toward the target objects (:mod:`.emission`),
followed through mirror reflection and refraction with the chapter's weights
(:mod:`.tracing`), stored where they land on a diffuse surface in a k-d tree
(:mod:`.storage`), and turned into irradiance at shading points by a box-kernel density
estimate (:mod:`.estimate`). The map is built once per render, before the image is cut
into tiles, so every tile and worker reads the same map.
"""
