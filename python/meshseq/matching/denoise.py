"""Noise of a frame pair's surfaces, and the smoothing the rigid patches fit through under it.

roughness(V, F, C, surface, edge) -> how rough, in frame i+1's median edge lengths (edge), the
signed distances s of registered points C (n, 3; the patches', before projection) of frame
i's vertices (V, F) to frame i+1's surface are from vertex to vertex: the median over vertices
of |s_v - mean of s over v's neighbours|, s_v = (C_v - closest point) . normal there. A
registration's error is smooth (CPD's field, a patch's rigid motion), and so is the sag of flat
triangles over a curved surface: they change little from a vertex to its neighbour and cancel
in the difference; what each vertex's position carries alone, noise of either frame, does not.
Measured on the patches' points (docs/matching.md): clean generated tubes 0.007, the horse pair
0.009, the gears 0.010 and the camel 0.016 (medians over their pairs), the decimated horse
0.013-0.015 (its pairs 0.007-0.031: two frames decimated on their own disagree about the
detail); tubes with Gaussian noise of 0.02 / 0.05 / 0.1 / 0.2 % of the diagonal 0.018 / 0.036 /
0.064 / 0.115.

taubin(V, F, iterations) -> V smoothed by Taubin's lambda|mu filter (Taubin, SIGGRAPH 1995;
lambda 0.5, mu -0.53, umbrella weights): a low-pass filter that removes vertex-scale noise
without the shrinking of plain Laplacian smoothing.

smoothing_iterations(r) -> the Taubin iterations for a pair of roughness r: none below
ROUGH_FLOOR, and SMOOTHING_PER_ROUGHNESS x r above (see the constants).

Why: point-to-plane ICP on a noisy surface is held by the facets' noisy tilts (noise of 0.1 % of
the diagonal tilts the generated tubes' facets by about 5 degrees), so a patch keeps much of the slide it starts
from and wanders where it started right (docs/matching.md). Fitted on smoothed copies of both
frames, the motions are applied to the original vertices, and the points are then projected
onto the original surface; there a vertex takes the patches within ACCEPT_SMOOTHED of the best
(patches.py) rather than ACCEPT.
"""

from __future__ import annotations

import numpy as np
from scipy.sparse import coo_matrix, csr_matrix, diags

# Taubin's filter (Taubin 1995): lambda > 0 smooths, mu < -lambda undoes the shrinking; pass
# band k_PB = 1/lambda + 1/mu = 0.11, his recommended range.
TAUBIN_LAMBDA = 0.5
TAUBIN_MU = -0.53
# Roughness below which no smoothing is done: between the clean sequences' medians (0.016 at
# most, the camel) and noise of 0.05 % of the diagonal (0.036), near the geometric middle of
# the two. Around it smoothing neither helps nor hurts much (noise 0.02 %, roughness 0.018: the
# steps' error 0.171-0.198 % unsmoothed, 0.184-0.199 % with 2 iterations), so where exactly it
# sits matters little; well above it, it does (the decimated horse, smoothed on its 8-13 pairs
# over 0.02: ARI at frame 0 0.609 -> 0.524 over six decimations).
ROUGH_FLOOR = 0.024
# Iterations per unit of roughness. The best count grows with the noise, as a bias-variance
# trade-off says (the blur grows with the iterations, the noise left falls with them): the
# steps' error against the truth is lowest at about 2, 2-5 and 5-10 iterations for noise of
# 0.05, 0.1 and 0.2 %; on whole noisy sequences 150 (9-10 iterations at 0.1 %) did better than
# 60 or 100 and no worse than 250 or 400 (docs/matching.md).
SMOOTHING_PER_ROUGHNESS = 150.0


def umbrella(F: np.ndarray, n: int) -> csr_matrix:
    """(n, n) row-normalised adjacency of the mesh's vertices (each row: the mean over its
    neighbours; a vertex in no triangle has an empty row)."""
    e = np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
    e = np.concatenate([e, e[:, ::-1]])
    A = coo_matrix((np.ones(len(e)), (e[:, 0], e[:, 1])), shape=(n, n)).tocsr()
    A.data[:] = 1.0
    k = np.asarray(A.sum(axis=1)).ravel()
    return diags(1.0 / np.maximum(k, 1.0)) @ A


def roughness(V: np.ndarray, F: np.ndarray, C: np.ndarray, surface, edge: float, closest=None) -> float:
    """See the module doc. surface: SurfaceQueries of frame i+1; edge: its median edge;
    closest: surface.closest(C) when the caller has it already (None: queried here)."""
    P, N, _ = closest if closest is not None else surface.closest(C)
    s = ((C - P) * N).sum(axis=1)
    W = umbrella(F, len(V))
    has = np.asarray(W.sum(axis=1)).ravel() > 0
    if not has.any():
        return 0.0
    return float(np.median(np.abs(s - W @ s)[has]) / edge)


def taubin(V: np.ndarray, F: np.ndarray, iterations: int) -> np.ndarray:
    """See the module doc. Returns a new array; V unchanged."""
    X = V.copy()
    if iterations <= 0:
        return X
    W = umbrella(F, len(V))
    alone = np.asarray(W.sum(axis=1)).ravel() == 0   # a vertex in no triangle stays
    for _ in range(iterations):
        for c in (TAUBIN_LAMBDA, TAUBIN_MU):
            L = W @ X - X
            L[alone] = 0.0
            X += c * L
    return X


def smoothing_iterations(r: float) -> int:
    """See the module doc."""
    return 0 if not r >= ROUGH_FLOOR else int(round(SMOOTHING_PER_ROUGHNESS * r))
