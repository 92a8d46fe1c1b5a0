"""The ``[photons]`` table of a scene file (docs/caustics.md §1, docs/scene-format.md)."""

from __future__ import annotations

from dataclasses import dataclass

from ..fields import SceneError, Table, show

#: Most photons a scene may shoot in all (count × lights × targets): photons are traced in
#: chunks, so this bounds the time; the memory is bounded by :data:`MAX_STORED`.
MAX_COUNT = 4_000_000
#: Most photons a map may hold (about 100 bytes each with the k-d tree: 300 MB).
MAX_STORED = 3_000_000
#: Most specular bounces a photon path may take.
MAX_BOUNCES = 64
#: Most neighbours of a k-nearest gather.
MAX_GATHER = 10_000


@dataclass(frozen=True)
class PhotonSettings:
    """Validated ``[photons]`` keys.

    Attributes
    ----------
    count : int
        Photons shot at each target from each light.
    targets : tuple of int
        Object indices that receive photons (bounded shapes with ``kr`` or ``kt`` > 0).
    radius : float
        Gather radius of the box kernel (the largest radius when ``gather`` is set).
    gather : int
        0: fixed radius; k > 0: the radius is the distance to the k-th nearest photon,
        at most ``radius``.
    fresnel : bool
        Photon weights use unpolarised Fresnel reflectance R: reflection ``kr·R``,
        transmission ``filter·(1 − kr·R)`` (POV-Ray ``reflection {0, kr fresnel on}
        conserve_energy``); off: the chapter's ``kr`` and ``filter``.
    seed : int
        Seed of the emission directions.
    max_bounces : int
        Specular events after which a photon is dropped.
    min_weight : float
        A photon branch whose throughput falls below this is dropped.
    """

    count: int
    targets: tuple[int, ...]
    radius: float
    gather: int = 0
    fresnel: bool = False
    seed: int = 0
    max_bounces: int = 10
    min_weight: float = 1e-4


def read_photons(t: Table, objects: list) -> PhotonSettings:
    """Read and check a ``[photons]`` table against the scene's ``objects``."""
    raw = t.raw("targets")
    if raw is None:
        raise SceneError(f"{t.name('targets')} is required (a list of object indices)")
    if not isinstance(raw, list) or not raw or not all(
            isinstance(i, int) and not isinstance(i, bool) for i in raw):
        raise SceneError(f"{t.name('targets')} must be a non-empty list of object indices "
                         f"(got {show(raw)})")
    for k, i in enumerate(raw):
        where = f"{t.name('targets')}[{k}]"
        if not 0 <= i < len(objects):
            raise SceneError(f"{where} = {i} names no object (there are {len(objects)})")
        obj = objects[i]
        if obj.shape.bounding_sphere() is None:
            raise SceneError(f"{where} = {i}: objects[{i}] is unbounded; photons are shot at "
                             "a target's bounding sphere")
        if obj.material.kr <= 0.0 and obj.material.kt <= 0.0:
            raise SceneError(f"{where} = {i}: objects[{i}] has kr = kt = 0 and cannot cast "
                             "a caustic")
    if len(set(raw)) != len(raw):
        raise SceneError(f"{t.name('targets')} lists an object twice (got {show(raw)})")
    s = PhotonSettings(
        count=t.integer("count", min=1, max=MAX_COUNT),
        targets=tuple(raw),
        radius=t.number("radius", min=0.0, min_exclusive=True),
        gather=t.integer("gather", 0, min=0, max=MAX_GATHER),
        fresnel=t.boolean("fresnel", False),
        seed=t.integer("seed", 0, min=0, max=2**63 - 1),
        max_bounces=t.integer("max_bounces", 10, min=1, max=MAX_BOUNCES),
        min_weight=t.number("min_weight", 1e-4, min=0.0, max=1.0),
    )
    t.finish()
    return s


def check_total(s: PhotonSettings, n_lights: int) -> None:
    """Refuse a table whose count × lights × targets is over :data:`MAX_COUNT`."""
    total = s.count * n_lights * len(s.targets)
    if total > MAX_COUNT:
        raise SceneError(f"photons.count: {s.count:,} photons × {n_lights} lights × "
                         f"{len(s.targets)} targets = {total:,}, over the limit of {MAX_COUNT:,}")
