"""A closed triangle mesh of an implicit surface, by marching tetrahedra (numpy only).

isosurface(f, lo, hi, cells) samples f on a regular grid over the box [lo, hi] and returns
the surface f = 0 (f < 0 inside) as (V, F), F oriented outwards (along increasing f). Every
grid cube is cut into six tetrahedra around its main diagonal (Kuhn's triangulation, shared
faces cut alike in neighbouring cubes), so the surface is closed and manifold wherever f has
no zero at a grid point (those are nudged off). Each vertex lies on a grid edge, placed by
linear interpolation of f, and is shared by the triangles of every tetrahedron around it.
Slivers are left to the caller's decimation.
"""

from __future__ import annotations

from typing import Callable

import numpy as np

# Corners of a cube by bits (x = 1, y = 2, z = 4), and its six tetrahedra around corner 0 - 7.
_TETS = np.array([[0, 7, 1, 3], [0, 7, 3, 2], [0, 7, 2, 6], [0, 7, 6, 4], [0, 7, 4, 5], [0, 7, 5, 1]])
_OTHERS = np.array([[1, 2, 3], [0, 2, 3], [0, 1, 3], [0, 1, 2]])


def isosurface(f: Callable[[np.ndarray], np.ndarray], lo, hi, cells: int) -> tuple[np.ndarray, np.ndarray]:
    """f: (m, 3) points -> (m,) values, vectorised; lo, hi: the box's corners (the surface
    must lie inside it); cells: grid cells along the box's longest side.
    Returns V (k, 3) float64, F (t, 3) int64."""
    lo, hi = np.asarray(lo, dtype=np.float64), np.asarray(hi, dtype=np.float64)
    h = float((hi - lo).max()) / cells
    dims = np.ceil((hi - lo) / h).astype(int) + 1
    G = np.stack(np.meshgrid(*[lo[i] + h * np.arange(dims[i]) for i in range(3)], indexing="ij"), -1).reshape(-1, 3)
    val = f(G)
    val = np.where(np.abs(val) < 1e-9 * h, 1e-9 * h, val)
    ny, nz = dims[1], dims[2]
    base = np.arange(len(G)).reshape(dims)[:-1, :-1, :-1].ravel()
    corner = np.array([(c & 1) * ny * nz + ((c >> 1) & 1) * nz + ((c >> 2) & 1) for c in range(8)])
    cube = val[base[:, None] + corner[None, :]]
    base = base[(cube.min(1) < 0) & (cube.max(1) > 0)]  # the cubes the surface crosses
    tets = (base[:, None, None] + corner[_TETS][None]).reshape(-1, 4)
    inside = val[tets] < 0
    count = inside.sum(1)
    cut = (count > 0) & (count < 4)
    tets, inside, count = tets[cut], inside[cut], count[cut]

    def edge(a, b):  # a grid edge's key
        return np.minimum(a, b) * len(G) + np.maximum(a, b)

    tris = []
    for lone_inside in (True, False):  # one corner apart: a triangle on its three edges
        sel = count == (1 if lone_inside else 3)
        T, lone = tets[sel], np.argmax(inside[sel] if lone_inside else ~inside[sel], 1)
        a = T[np.arange(len(T)), lone]
        b = np.take_along_axis(T, _OTHERS[lone], 1)
        tris.append(np.stack([edge(a, b[:, j]) for j in range(3)], 1))
    sel = count == 2  # two and two: a quad on the four edges between them
    P = np.take_along_axis(tets[sel], np.argsort(~inside[sel], 1, kind="stable"), 1)  # inside first
    quad = np.stack([edge(P[:, 0], P[:, 2]), edge(P[:, 0], P[:, 3]), edge(P[:, 1], P[:, 3]), edge(P[:, 1], P[:, 2])], 1)
    tris += [quad[:, [0, 1, 2]], quad[:, [0, 2, 3]]]
    keys, F = np.unique(np.concatenate(tris).ravel(), return_inverse=True)
    a, b = keys // len(G), keys % len(G)
    t = val[a] / (val[a] - val[b])
    V = G[a] + t[:, None] * (G[b] - G[a])
    F = F.reshape(-1, 3)
    # Outwards: along f's gradient at each triangle's centre (central differences).
    centre = V[F].mean(1)
    normal = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    e = 1e-3 * h
    grad = np.stack([f(centre + e * np.eye(3)[i]) - f(centre - e * np.eye(3)[i]) for i in range(3)], 1)
    flip = (normal * grad).sum(1) < 0
    F[flip] = F[flip][:, [0, 2, 1]]
    area = np.linalg.norm(normal, axis=1)
    keep = (area > 1e-14 * h * h) & (F[:, 0] != F[:, 1]) & (F[:, 1] != F[:, 2]) & (F[:, 0] != F[:, 2])
    return V, F[keep].astype(np.int64)
