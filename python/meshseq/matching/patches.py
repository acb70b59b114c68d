"""Rigid-patch refinement of a registration onto the next surface (our addition to paper 3.1).

refine_patches(V, F, R, Vn, Fn, size) takes frame i's mesh (V, F) and its vertices' registered
points R (CPD's, projected onto frame i+1's surface) and returns better registered points:

1. patches: about CENTRES_PER_PATCH x n / k centres spread evenly over frame i (patch_centres),
   each the centre of a patch of its k = size x n nearest vertices along the mesh
   (meshseq._core.surface_patches, Dijkstra over the edges); at most PATCH_POINTS of them,
   evenly spread in distance, do the fitting;
2. the patch moves as one rigid body: started from the Horn fit of its points V -> R, the
   motion is refined by point-to-plane ICP (Gauss-Newton) onto frame i+1's surface, so that
   the patch's own shape, not CPD's smooth field, decides where it lands. The surface is the
   Phong tessellation of frame i+1's triangles (SurfaceQueries.phong): frame i's vertices lie
   on the true surface, and against flat triangles, which are chords of it, a patch slides
   and turns to take up their sag;
3. every vertex takes the mean of the positions given it by the patches that fit about as
   well as the best where the vertex is (mean squared distance to the surface of the
   LOCAL_POINTS of a patch's points nearest the vertex, within ACCEPT x the best of the
   patches that hold it), a patch that leaves a motion unconstrained (a plane, which fits
   whatever its turn about its normal) only where no other holds it; a vertex no patch
   holds keeps R;
4. ROUNDS - 1 more rounds of steps 2-3, each patch started from the Horn fit onto the last
   round's points: these are sharp at joints where CPD's were blurred, so the patches that
   straddle a joint or slide along a featureless surface start closer to the truth. The
   queries of a round start from the triangles the round before ended on.

Why: CPD's field is smooth at the scale of beta (about half the object), so its error is
smooth too and blurs the motion across joints; a patch inside one part moves rigidly, and
point-to-plane fitting of a patch against the exact surface does not depend on how either
frame is sampled. Step 3 keeps the motion sharp at joints: a vertex next to a joint takes
patches lying on its own side (one straddling the joint fits worse on the vertex's side), as
edge-preserving filters do. It takes the mean of all that fit it about as well as the best,
not the best alone: each patch's fit has an error of its own (under noise mostly a roll or a
slide along the surface that its points hardly constrain), and the best fit near a vertex is
as likely as any to carry it, whereas a mean of several patches cancels part of it. Patches
grow along the mesh so that one never jumps across a gap to another part (two legs side by
side). The patch size defaults to the segmentation's smallest part (min_cluster, 3 % of the
vertices, docs/matching.md): the finest motion the output can resolve. A featureless patch
(a plane, a cylinder) leaves ICP free to slide along it; the damping then keeps it where CPD
put it. A surface that shears strongly inside a patch is not rigid there, and CPD alone does
better (docs/matching.md).
"""

from __future__ import annotations

import numpy as np

from .. import _core

# Points of a patch that take part in its fit: enough for a 6-parameter fit on a curved
# patch, few enough that n patches cost about 32 n closest-point queries an iteration.
PATCH_POINTS = 32
# Patch centres a patch's area holds (CENTRES_PER_PATCH x n / k centres for patches of k
# vertices): every vertex lies in the patches of about that many centres.
CENTRES_PER_PATCH = 24
# Points of a patch that judge its fit at one of its vertices: the half of its PATCH_POINTS
# nearest that vertex. A patch straddling a joint can fit well on average, its few points
# across the joint hardly counting, while it misplaces exactly the vertices there; judged by
# the points near each vertex, it loses them to a patch on their own side. Measured against
# the patch's mean over all its points (CPD matching; docs/matching.md): the decimated horse's
# steps 0.288 -> 0.279 % mean error, 1.88 -> 1.79 % at the 99th percentile; noisy tubes
# 0.626 -> 0.581 % mean; ARI per frame on generated tubes, 24 default seeds 0.9233 -> 0.9246,
# 12 of other shapes 0.894 -> 0.901. A quarter of the points (8) or a radius of 0.7 or 1 x
# the patch's RMS radius did worse on the default tubes (ARI 0.921, 0.911, 0.906).
LOCAL_POINTS = PATCH_POINTS // 2
# A vertex takes the mean of the patches whose misfit near it is within ACCEPT x the best:
# the 99th percentile of the ratio of two means of LOCAL_POINTS squared Gaussian residuals
# (F distribution, 16 and 16 degrees of freedom), that is patches that fit as well as the
# best up to the chance of which residuals they happen to have. Noise gives every patch an
# error of its own in the directions its surface hardly constrains (a noisy static tube:
# CPD's points 0.026 % of the diagonal from the truth, every best patch 0.51 %), and taking
# only the best one keeps that error whole. Measured against the best one alone (steps
# against the truth, docs/matching.md): horse pair 0.244 -> 0.207 % mean, 3.8 -> 2.8 % max;
# generated tubes 0.109 -> 0.102 % clean, 0.557 -> 0.428 % with noise of 0.1 %; the noisy
# static tube 0.51 -> 0.27 %. The 95th percentile (2.33) did about as well clean and worse
# with noise (0.440 %), all patches alike (no limit) worse clean (0.162 %).
ACCEPT = 3.372
# The same limit on frames smoothed under noise (denoise.py): the 95th percentile of F(16, 16).
# Chosen by measurement, not derived: one reading is that smoothed frames no longer level
# every patch's misfit with noise, so that a patch from across a joint (the stretched part's,
# next to the still part, which CPD's field drags) can be told and kept out of the mean, as on
# clean frames. Measured (docs/matching.md): the noisy tubes
# (noise 0.1 %, seeds 0-7) ARI 0.849 -> 0.899, lowest 0.740 -> 0.877. On unsmoothed frames the
# 99th stays: at 2.333 the decimated horse fell from 0.609 to 0.520 at frame 0 and the horse
# pair's error rose from 0.207 to 0.224 % (the clean tubes rose from 0.9235 to 0.9296).
ACCEPT_SMOOTHED = 2.333
# Threads of the closest-point queries (0: one a core; the sequence's worker processes set 1).
THREADS = 0
# Gauss-Newton iterations of every patch's ICP. Measured: 5 and 8 give the same error on the
# horse pair (0.336 / 0.337 %), 8 and 12 on the generated tubes (0.277 / 0.276 %). With the
# Phong tessellation and two rounds, 5 lower the horse pair's error (0.300 -> 0.269 %) and
# save 0.04 s, but two of the twelve tube seeds fall to ARI 0.755 and 0.724 (mean 0.924 ->
# 0.893): 8 stay.
ICP_ITERATIONS = 8
# Rounds of the refinement: round r + 1 starts every patch from the Horn fit of round r's
# points instead of CPD's. CPD's field blurs the motion across joints and flattens a stretch, so
# patches started from it keep part of that error in the directions the surface does not
# constrain (sliding along the tube); round 1's points are sharp where the best patches are.
# Measured on the generated tubes (benchmarks/bench_unconstrained.py, ARI per frame): 1 round
# 0.900, 2 rounds 0.913, 3 rounds 0.913; the horse pair's error stays 0.295 %.
ROUNDS = 2
# Gauss-Newton iterations of a later round, started from round 1's motions: 1, 2, 4 and 8
# give the same labels on the tubes (ARI 0.912-0.913); 2 keeps the horse pair under 1 s.
REFIT_ITERATIONS = 2
# A patch whose normal matrix (rotations in units of the patch's radius) has its smallest
# eigenvalue under DEGENERATE x its largest leaves a motion free: a plane (a gear's flat face
# turning in itself), an exact cylinder or sphere. Its misfit says nothing of that motion, so
# it loses to every patch that constrains all six. Measured: the planar patches of the gears
# 1e-9 to 2e-8; every other patch of the gears, the tubes and the decimated horse 2.5e-4 and
# more. The limit sits in that gap.
DEGENERATE = 1e-6
# Levenberg damping, relative to the patch's own normal matrix scale: directions the
# surface does not constrain (sliding along a cylinder) stay where CPD left them.
DAMPING = 1e-3


def _rotations(w: np.ndarray) -> np.ndarray:
    """Rotation matrices (n, 3, 3) of the rotation vectors w (n, 3) (Rodrigues)."""
    theta = np.linalg.norm(w, axis=1)
    k = w / np.maximum(theta, 1e-300)[:, None]
    K = np.zeros((len(w), 3, 3))
    K[:, 0, 1], K[:, 0, 2], K[:, 1, 2] = -k[:, 2], k[:, 1], -k[:, 0]
    K = K - K.transpose(0, 2, 1)
    s, c = np.sin(theta)[:, None, None], np.cos(theta)[:, None, None]
    return np.eye(3)[None] + s * K + (1.0 - c) * (K @ K)


def _horn(A: np.ndarray, B: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Best rotations R (n, 3, 3) and translations t (n, 3) with B ~ A R^T + t, patch by patch
    (A, B: (n, k, 3)); reflections excluded."""
    ma, mb = A.mean(1), B.mean(1)
    H = np.einsum("nki,nkj->nij", A - ma[:, None], B - mb[:, None])
    U, _, Vt = np.linalg.svd(H)
    d = np.sign(np.linalg.det(U @ Vt))
    D = np.ones((len(A), 3))
    D[:, 2] = np.where(d == 0, 1.0, d)
    R = np.einsum("nji,nj,nkj->nik", Vt, D, U)
    return R, mb - np.einsum("nij,nj->ni", R, ma)


def patch_centres(V: np.ndarray, count: int) -> np.ndarray:
    """About `count` vertices of V spread evenly over it: the first vertex of every occupied
    cell of a cubic grid, its cell size searched so that the count lands near `count`."""
    if count >= len(V):
        return np.arange(len(V))
    h = float(np.max(np.ptp(V, axis=0))) / np.sqrt(count) or 1.0   # count ~ 1 / h^2 on a surface
    for _ in range(8):
        _, first = np.unique(np.floor(V / h).astype(np.int64), axis=0, return_index=True)
        if 0.8 * count <= len(first) <= 1.25 * count:
            break
        h *= np.sqrt(len(first) / count)
    return np.sort(first)


def _fit(P: np.ndarray, T: np.ndarray, surface, iterations: int, hints=None
         ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Rigid motions (rot (c, 3, 3), t (c, 3)) of the patches whose points, about their centres,
    are P (c, m, 3), started from the Horn fit of P onto their targets T (c, m, 3) and refined by
    `iterations` damped Gauss-Newton steps of point-to-plane ICP onto the Phong tessellation of
    `surface` (SurfaceQueries); also the squared distance of every point to the surface at the
    end (c, m), each patch's conditioning (smallest over largest eigenvalue of its normal
    matrix, rotations in units of the patch's radius, c), and the triangles of the last closest
    points (the hints of a later call on the same points; `hints` are this call's first)."""
    c, m = P.shape[:2]
    rot, t = _horn(P, T)                                                  # t: where the centre goes
    scale = float(np.sqrt((P * P).sum(2).mean())) or 1.0
    for it in range(iterations + 1):
        Y = np.matmul(P, rot.transpose(0, 2, 1)) + t[:, None, :]
        C, N, hints = surface.closest(Y.reshape(-1, 3), hints, THREADS)    # each starts from its last answer
        C = surface.phong(C, hints)                                       # onto the curved surface
        C, N = C.reshape(c, m, 3), N.reshape(c, m, 3)
        d = ((Y - C) * N).sum(2)                                          # signed distances to the surface
        J = np.concatenate([np.cross(Y - t[:, None, :], N), N], axis=2)   # d d / d (w, dt)
        Jt = J.transpose(0, 2, 1)
        H = np.matmul(Jt, J)
        if it == iterations:
            break
        H[:, :3, :3] += DAMPING * m * scale * scale * np.eye(3)
        H[:, 3:, 3:] += DAMPING * m * np.eye(3)
        x = np.linalg.solve(H, -np.matmul(Jt, d[..., None]))[..., 0]
        rot = _rotations(x[:, :3]) @ rot
        t = t + x[:, 3:]
    unit = np.r_[np.full(3, 1.0 / scale), np.ones(3)]
    lam = np.linalg.eigvalsh(H * unit[None, :, None] * unit[None, None, :])
    return rot, t, d * d, lam[:, 0] / np.maximum(lam[:, -1], 1e-300), hints


def nearest_points(M: np.ndarray, P: np.ndarray, count: int, chunk: int = 64) -> np.ndarray:
    """For every member M[p, j] (c, k, 3) of patch p, the indices (c, k, count), uint8, of the
    `count` of the patch's points P[p] (c, m <= 256, 3) nearest it, in no order. Patches are
    taken `chunk` at a time, so that the distances never take more than chunk x k x m floats."""
    c, k, m = M.shape[0], M.shape[1], P.shape[1]
    count = min(count, m)
    out = np.empty((c, k, count), dtype=np.uint8)
    for a in range(0, c, chunk):
        Ms, Ps = M[a:a + chunk].astype(np.float32), P[a:a + chunk].astype(np.float32)
        d2 = (Ps * Ps).sum(2)[:, None, :] - 2.0 * np.matmul(Ms, Ps.transpose(0, 2, 1))  # + |M|^2: same order
        out[a:a + chunk] = np.argpartition(d2, count - 1, axis=2)[:, :, :count] if count < m else np.arange(m)
    return out


def local_fit(r2: np.ndarray, near: np.ndarray, chunk: int = 64) -> np.ndarray:
    """(c, k): the mean of the squared residuals r2 (c, m) of each patch's points over the
    points near (c, k, count) of each of its members (nearest_points)."""
    c, k = near.shape[:2]
    out = np.empty((c, k), dtype=np.float32)
    r = r2.astype(np.float32)
    for a in range(0, c, chunk):
        out[a:a + chunk] = np.take_along_axis(r[a:a + chunk, None, :], near[a:a + chunk].astype(np.intp), axis=2).mean(2)
    return out


def refine_patches(V: np.ndarray, F: np.ndarray, R: np.ndarray, Vn: np.ndarray, Fn: np.ndarray,
                   size: float, rounds: int = ROUNDS, surface=None, accept: float = ACCEPT) -> np.ndarray:
    """Registered points (n, 3) of frame i's vertices (V, F), refined from R (n, 3) by `rounds`
    rounds of rigid patches of size x n vertices fitted onto frame i+1's surface (Vn, Fn); see
    the module doc. surface: a SurfaceQueries of (Vn, Fn) already built (None: built here);
    accept: the limit of step 3 (ACCEPT; ACCEPT_SMOOTHED on smoothed frames, denoise.py).
    Returns R unchanged when size <= 0, rounds < 1 or the frame is too small for patches."""
    n = len(V)
    k = min(n, int(round(size * n)))
    if size <= 0 or rounds < 1 or k < 8:
        return R
    centre = patch_centres(V, max(1, (CENTRES_PER_PATCH * n) // k)).astype(np.int32)
    members = _core.surface_patches(V, F, centre, k)                      # (c, k), -1 padded
    cols = np.unique(np.linspace(0, k - 1, min(k, PATCH_POINTS)).astype(int))
    patch = members[:, cols]
    patch = np.where(patch < 0, centre[:, None], patch)                    # a small component
    at = V[centre]                                                        # (c, 3) the centres
    P = V[patch] - at[:, None, :]                                         # (c, m, 3), about each centre
    held = members >= 0
    owner, slot = np.nonzero(held)                                        # every (patch, member) pair
    vertex = members[owner, slot]
    near = nearest_points(V[np.where(held, members, centre[:, None])] - at[:, None, :], P, LOCAL_POINTS)
    if surface is None:
        surface = _core.SurfaceQueries(Vn, Fn)
    out, hints = R.copy(), None                                         # a vertex in no patch keeps R
    for iterations in (ICP_ITERATIONS,) + (REFIT_ITERATIONS,) * (rounds - 1):
        rot, t, r2, cond, hints = _fit(P, out[patch], surface, iterations, hints)
        local = local_fit(r2, near)[owner, slot]                          # each pair's fit near its vertex
        # Every vertex takes the mean of the positions that the patches fitting about as well
        # as the best near it give it (step 3); a degenerate patch counts only where no other
        # holds the vertex.
        full = cond[owner] >= DEGENERATE
        has_full = np.zeros(n, dtype=bool)
        has_full[vertex[full]] = True
        judged = full | ~has_full[vertex]
        best = np.full(n, np.inf)
        np.minimum.at(best, vertex[judged], local[judged])
        take = judged & (local <= accept * best[vertex])
        o, v = owner[take], vertex[take]
        moved = np.einsum("nij,nj->ni", rot[o], V[v] - at[o]) + t[o]
        count = np.bincount(v, minlength=n)
        ok = count > 0
        for axis in range(3):
            out[ok, axis] = np.bincount(v, moved[:, axis], minlength=n)[ok] / count[ok]
    return out
