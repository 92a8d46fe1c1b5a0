"""Irradiance from the photon map: a box-kernel density estimate (docs/caustics.md §5).

At a shading point x with facing normal N, the photons within radius r that arrived on
the side N faces (``d·N < 0``) give

    E(x) = Σ Φ_p / (π r²),

the uniform (box) kernel POV-Ray uses. r is ``radius`` or, with ``gather = k``, the
distance to the k-th nearest photon, at most ``radius``. The integrator adds
``kd·color·E`` to the direct term, in the chapter's units: a light of colour C facing a
surface gives it the irradiance C, and its direct term is ``kd·color·C``.

Sums run over each point's photons in photon-index order (pairs sorted before
:func:`numpy.bincount`), so a point's value does not depend on which other points share
its batch: images are bit-identical under any tiling.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from .storage import PhotonMap

#: Shading points per query batch (bounds the memory of the neighbour lists).
QUERY_BATCH = 4096


def irradiance(pm: PhotonMap, points: np.ndarray, facing: np.ndarray) -> np.ndarray:
    """Caustic irradiance (3, M) at ``points`` (3, M) with facing normals ``facing`` (3, M)."""
    m = points.shape[1]
    out = np.zeros((3, m))
    if pm.size == 0 or m == 0:
        return out
    for a in range(0, m, QUERY_BATCH):
        b = min(a + QUERY_BATCH, m)
        p = np.asarray(points[:, a:b], dtype=np.float64).T
        nrm = np.asarray(facing[:, a:b], dtype=np.float64).T
        out[:, a:b] = (_knn if pm.settings.gather else _fixed)(pm, p, nrm)
    return out


def _fixed(pm: PhotonMap, p: np.ndarray, nrm: np.ndarray) -> np.ndarray:
    r = pm.settings.radius
    pairs = cKDTree(p).sparse_distance_matrix(pm.tree, r, output_type="ndarray")
    i, j = pairs["i"].astype(np.int64), pairs["j"].astype(np.int64)
    front = np.einsum("ij,ij->i", pm.direction[j], nrm[i]) < 0.0
    i, j = i[front], j[front]
    order = np.lexsort((j, i))
    i, j = i[order], j[order]
    area = np.pi * r * r
    return np.stack([np.bincount(i, pm.power[j, c], minlength=p.shape[0]) for c in range(3)]
                    ) / area


def _knn(pm: PhotonMap, p: np.ndarray, nrm: np.ndarray) -> np.ndarray:
    k = min(pm.settings.gather, pm.size)
    dist, idx = pm.tree.query(p, k=k, distance_upper_bound=pm.settings.radius)
    dist, idx = dist.reshape(p.shape[0], k), idx.reshape(p.shape[0], k)
    found = idx < pm.size
    r = np.where(found[:, -1], dist[:, -1], pm.settings.radius)
    jj = np.where(found, idx, 0)
    front = found & (np.einsum("mkc,mc->mk", pm.direction[jj], nrm) < 0.0)
    out = np.zeros((3, p.shape[0]))
    for c in range(3):
        w = np.where(front, pm.power[jj, c], 0.0)
        acc = w[:, 0].copy()
        for q in range(1, k):
            acc += w[:, q]
        out[c] = acc
    return out / (np.pi * np.where(r > 0, r, pm.settings.radius) ** 2)
