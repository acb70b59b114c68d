"""Matching of one frame pair (paper 3.1-3.3): registration, projection, mapping, displacement.

match_pair(V, Vn, Fn, options) registers the vertices V of frame i onto the vertices Vn of
frame i+1 (non-rigid CPD), projects the registered points onto frame i+1's surface (Fn),
maps every vertex of frame i to the vertex of frame i+1 nearest its registered point, and
returns the displacement D = P - V of every vertex of frame i.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from .. import _core
from .blas import one_blas_thread
from .cpd import FINE_ITER, deformable_cpd, vertex_areas
from .denoise import roughness, smoothing_iterations, taubin
# What a pair is asked and gives, defined apart (options.py) and named here too.
from .options import COVERAGE_LIMIT, DISTORTION_LIMIT, FLIP_LIMIT, PROJECTIONS, MatchOptions, PairMatch  # noqa: F401
from .patches import ACCEPT_SMOOTHED, refine_patches

# CPD's fine stage (truncated E-step on every point) when patches refine its result: one
# iteration. The patches do the fine fitting better; measured, horse pair 01 -> 02 decimated,
# refined error 0.337 % with 10 fine iterations and 0.338 % with 1, 0.38 s less; generated
# tubes 0.267 % and 0.268 % (docs/matching.md).
FINE_ITER_WITH_PATCHES = 1


def median_edge(V: np.ndarray, F: np.ndarray) -> float:
    e = np.concatenate([V[F[:, 0]] - V[F[:, 1]], V[F[:, 1]] - V[F[:, 2]], V[F[:, 2]] - V[F[:, 0]]])
    return float(np.median(np.linalg.norm(e, axis=1))) or 1.0


def predicted_motion(V: np.ndarray, V_prev: np.ndarray, D_prev: np.ndarray, k: int = 4) -> np.ndarray:
    """The displacement of frame i's vertices V if they moved on as the previous pair did:
    D_prev (the previous pair's displacements of frame i-1's vertices V_prev) carried to V by
    inverse-distance weights over the k registered points V_prev + D_prev nearest each."""
    d, idx = cKDTree(V_prev + D_prev).query(V, k=min(k, len(V_prev)))
    d, idx = d.reshape(len(V), -1), idx.reshape(len(V), -1)
    w = 1.0 / np.maximum(d, 1e-12)
    w /= w.sum(axis=1, keepdims=True)
    return np.einsum("nk,nkd->nd", w, D_prev[idx])


def vertex_normals(V: np.ndarray, F: np.ndarray) -> np.ndarray:
    """Area-weighted unit normals of the vertices (zero for a vertex in no triangle)."""
    fn = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    n = np.zeros_like(V)
    for k in range(3):
        np.add.at(n, F[:, k], fn)
    return n / np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-300)


def flipped_area(R: np.ndarray, F: np.ndarray, Vn: np.ndarray, Fn: np.ndarray, nearest_of=None) -> float:
    """Fraction of the area of the triangles F at the registered positions R that face against
    the surface (Vn, Fn) at the vertex nearest their centroid (nearest_of: a cKDTree of Vn)."""
    fn = np.cross(R[F[:, 1]] - R[F[:, 0]], R[F[:, 2]] - R[F[:, 0]])
    area = np.linalg.norm(fn, axis=1)
    _, near = (nearest_of or cKDTree(Vn)).query(R[F].mean(axis=1))
    against = (fn * vertex_normals(Vn, Fn)[near]).sum(axis=1) < 0
    total = float(area.sum())
    return float(area[against].sum() / total) if total > 0 else 0.0


def welded(V: np.ndarray, F: np.ndarray):
    """(W, FW, rep, first): W the distinct positions of V in the order they first occur, FW the
    triangles over them, rep (n,) the row of W of every vertex, first the vertex of V each row
    of W first is; (V, F, None, None) when no two vertices share a position."""
    _, first, inverse = np.unique(V, axis=0, return_index=True, return_inverse=True)
    if len(first) == len(V):
        return V, F, None, None
    order = np.argsort(first)
    row = np.empty_like(order)
    row[order] = np.arange(len(order))
    rep = row[inverse.ravel()]
    return V[first[order]], rep[F], rep, first[order]


def match_pair(V: np.ndarray, F: np.ndarray, Vn: np.ndarray, Fn: np.ndarray, options: MatchOptions,
               start: np.ndarray | None = None, cpd=None) -> PairMatch:
    """Match frame i (V, F) to frame i+1 (Vn, Fn); see the module doc. Points are weighted by
    their surface area, so that the registration does not depend on the sampling density.
    start: (n_i, 3) displacement the registration starts from (None: none; see
    predicted_motion); the displacement returned is still P - V. Vertices at exactly the same
    position (a mesh saved unwelded, or split along its seams) are registered as one (welded):
    each takes its position's map and displacement, and a map lands on the first vertex of its
    position in frame i+1. cpd: the `cpd` of an earlier match_pair of the same frames from the
    same start with the same CPD options, which CPD would give again (deterministic): taken
    instead of registering again. The result's `cpd` is CPD's result. Registers on one BLAS
    thread (blas.py): alone or in a sequence's worker, the same pair gives the same result."""
    with one_blas_thread():
        return _match_welded(V, F, Vn, Fn, options, start, cpd)


def _match_welded(V: np.ndarray, F: np.ndarray, Vn: np.ndarray, Fn: np.ndarray, options: MatchOptions,
                  start: np.ndarray | None, cpd) -> PairMatch:
    """match_pair: the frames welded, each vertex taking its position's match."""
    W, FW, rep, first = welded(V, F)
    Wn, FWn, _, first_n = welded(Vn, Fn)
    if rep is None and first_n is None:
        return _match_pair(V, F, Vn, Fn, options, start, cpd)
    if start is not None and rep is not None:
        start = start[first]
    m = _match_pair(W, FW, Wn, FWn, options, start, cpd)
    if first_n is not None:
        m.map = first_n[m.map].astype(np.int32)
    if rep is not None:
        m.map, m.displacement = m.map[rep], m.displacement[rep]
    return m


def _match_pair(V: np.ndarray, F: np.ndarray, Vn: np.ndarray, Fn: np.ndarray, options: MatchOptions,
                start: np.ndarray | None = None, cpd=None) -> PairMatch:
    """match_pair of welded frames."""
    moving = V if start is None else V + start
    reg = cpd if cpd is not None else deformable_cpd(
        moving, Vn, y_weights=vertex_areas(V, F), x_weights=vertex_areas(Vn, Fn),
        fine_iter=FINE_ITER_WITH_PATCHES if options.patch > 0 else FINE_ITER, **options.cpd())
    C = reg.registered
    # One AABB tree over frame i+1 serves the patches and the closest-point projections (none
    # is built for CPD alone projected onto tangent planes).
    surface = _core.SurfaceQueries(Vn, Fn) if options.patch > 0 or options.projection == "closest" else None
    edge = median_edge(Vn, Fn)
    smoothing, rough = max(options.smoothing, 0), None
    on_surface = None  # surface.closest(R) once computed for the R that is kept
    if options.patch > 0:
        if smoothing == 0:
            R = refine_patches(V, F, surface.closest(C)[0], Vn, Fn, options.patch, surface=surface)
            on_surface = surface.closest(R)
            rough = roughness(V, F, R, surface, edge, closest=on_surface)
            if options.smoothing < 0:
                smoothing = smoothing_iterations(rough)
        if smoothing > 0:  # noisy surfaces: the patches' motions fitted on smoothed copies of both
            Vs, Vns = taubin(V, F, smoothing), taubin(Vn, Fn, smoothing)
            smooth = _core.SurfaceQueries(Vns, Fn)
            R = refine_patches(Vs, F, smooth.closest(C)[0], Vns, Fn, options.patch, surface=smooth,
                               accept=ACCEPT_SMOOTHED) + (V - Vs)
            on_surface = None
    else:
        R = C
    if options.projection == "closest":
        P = (on_surface if on_surface is not None else surface.closest(R))[0]
    else:
        P = _core.project(Vn, Fn, R, options.projection)
    tree = cKDTree(Vn)
    _, nearest = tree.query(R)
    cover, _ = cKDTree(R).query(Vn)
    # Distortion and flips judge CPD's own field: rigid patches keep every edge and every
    # triangle's orientation whatever the field did, so after them neither would show.
    e = np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
    before = np.linalg.norm(V[e[:, 0]] - V[e[:, 1]], axis=1)
    after = np.linalg.norm(C[e[:, 0]] - C[e[:, 1]], axis=1)
    distortion = float(np.median(np.abs(np.log(np.maximum(after, 1e-300) / np.maximum(before, 1e-300)))))
    flipped = flipped_area(C, F, Vn, Fn, nearest_of=tree)
    off = np.linalg.norm(R - P, axis=1) / edge
    quality = {
        "coverage": float(cover.mean() / edge),
        "residual": float(off.mean()),
        "residual_sd": float(off.std()),
        "distortion": distortion,
        "flipped": flipped,
        "roughness": rough,
        "smoothing": smoothing,
        "start": "rest" if start is None else "predicted",
        "iterations": int(reg.iterations),
        "converged": bool(reg.converged),
    }
    return PairMatch(map=nearest.astype(np.int32), displacement=P - V, quality=quality,
                     failed=quality["coverage"] > COVERAGE_LIMIT or distortion > DISTORTION_LIMIT
                     or flipped > FLIP_LIMIT, cpd=reg)
