"""Non-rigid Coherent Point Drift (Myronenko & Song, PAMI 2010), fast and without M x N matrices.

deformable_cpd(Y, X, ...) moves the points Y (M, 3) onto X (N, 3) by a smooth displacement
field v(z) = sum_j G(z, c_j) a_j, G(z, c) = exp(-|z - c|^2 / (2 beta^2)), and returns Y + v(Y).

Speed, following the method notes:
- the field lives on k inducing points c_j taken from Y, through the Nyström features of
  the kernel, so the M-step solves an r x r system (r <= k significant eigenpairs) instead
  of an M x M one;
- a coarse stage registers grid reductions of both sets (reduce_points) with a dense E-step (the large
  sigma of the first iterations couples every pair), then the field, evaluated at every
  point of Y, is refined on the full sets with the E-step truncated to the K nearest points
  of X (a k-d tree), valid once sigma is small.
Coordinates are normalised as in CPD (each set to zero mean and unit RMS radius, weighted); beta,
lam (lambda), w (outlier weight), tol and max_iter take CPD's meaning and defaults there.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import cho_factor, cho_solve
from scipy.spatial import cKDTree

# Iteration cap of the fine stage (every point, truncated E-step).
FINE_ITER = 10


@dataclass
class CPDResult:
    """registered: Y moved onto X (M, 3), in X's units; sigma2: final variance (normalised
    units); iterations: coarse + fine; converged: whether tol was reached before max_iter."""

    registered: np.ndarray
    sigma2: float
    iterations: int
    converged: bool


def _normalise(P: np.ndarray, weights: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
    mean = weights @ P / weights.sum()
    scale = float(np.sqrt(weights @ ((P - mean) ** 2).sum(axis=1) / weights.sum())) or 1.0
    return (P - mean) / scale, mean, scale


def _kernel(A: np.ndarray, B: np.ndarray, beta: float) -> np.ndarray:
    d2 = (A * A).sum(1)[:, None] + (B * B).sum(1)[None, :] - 2.0 * A @ B.T
    return np.exp(-np.maximum(d2, 0.0) / (2.0 * beta * beta))


def _sigma2(X: np.ndarray, T: np.ndarray, Pt1: np.ndarray, P1: np.ndarray, PX: np.ndarray, Np: float) -> float:
    s = (Pt1 * (X * X).sum(1)).sum() - 2.0 * (PX * T).sum() + (P1 * (T * T).sum(1)).sum()
    return max(float(s / (Np * 3)), 1e-12)


def _estep_dense(X, T, sigma2, w, a, pi):
    """Full E-step on (small) subsamples, in float32: P is M x N here, and the only M x N pass
    besides its product is the exponential.

    a (N,): weight of every point of X, pi (M,): mixture weight of every point of T (both
    mean 1); the uniform CPD has both 1. The exponent -|t - x|^2 / (2 sigma2) comes out of one
    product, [t, |t|^2, 1] . [x / sigma2, -1 / (2 sigma2), -|x|^2 / (2 sigma2)], clamped at 0
    (rounding can put it a hair above when sigma2 is tiny). With G that exponential, CPD's
    posterior is pi_m G_mn s_n, s_n = a_n / (sum_m pi_m G_mn + c), so the sums it needs come
    out of products with G, never a scaled copy of it: the column sums pi G, then
    P1 = pi * (G s), PX = pi * (G (s X)) in one product with [s X, s] (measured, 1000 x 1000
    points: 3.3 ms an E-step against 6.4 ms for scaling P in place and summing it).
    """
    M, N = len(T), len(X)
    k = 1.0 / (2.0 * sigma2)
    A = np.empty((M, 5), dtype=np.float32)
    A[:, :3], A[:, 3], A[:, 4] = T, (T * T).sum(1), 1.0
    B = np.empty((N, 5), dtype=np.float32)
    B[:, :3], B[:, 3], B[:, 4] = 2.0 * k * X, -k, -k * (X * X).sum(1)
    G = A @ B.T
    np.minimum(G, 0.0, out=G)
    np.exp(G, out=G)
    c = (2.0 * np.pi * sigma2) ** 1.5 * w / (1.0 - w) * M / N
    col = (pi.astype(np.float32) @ G).astype(np.float64)
    den = col + c
    scale = a / den
    S = np.empty((N, 4), dtype=np.float32)
    S[:, :3], S[:, 3] = scale[:, None] * X, scale
    GS = (G @ S).astype(np.float64) * pi[:, None]
    return GS[:, 3], col * scale, GS[:, :3], -(a * np.log(den)).sum()


def _estep_knn(tree, X, T, sigma2, w, K, a, pi):
    M, N = len(T), len(X)
    d, idx = tree.query(T, k=K, workers=-1)
    P = np.exp(-(d * d) / (2.0 * sigma2)) * pi[:, None]
    c = (2.0 * np.pi * sigma2) ** 1.5 * w / (1.0 - w) * M / N
    # A point of X that no point of T has among its K nearest gets no mass (den 0 when w = 0).
    den = np.maximum(np.bincount(idx.ravel(), weights=P.ravel(), minlength=N) + c, 1e-300)
    P *= (a / den)[idx]
    P1 = P.sum(1)
    Pt1 = np.bincount(idx.ravel(), weights=P.ravel(), minlength=N)
    PX = np.einsum("mk,mkd->md", P, X[idx])
    return P1, Pt1, PX, -(a * np.log(den)).sum()


def reduce_points(P: np.ndarray, weights: np.ndarray, target: int,
                  cell: float | None = None) -> tuple[np.ndarray, np.ndarray, float]:
    """About `target` representatives of the weighted points P: the weighted centroids of the
    occupied cells of a cubic grid anchored at the origin, each carrying its cell's total
    weight. Returns (centroids, weights, cell size).

    Unlike a random subsample, the reduced set follows the weighted density at the cell scale,
    so two samplings of one surface reduced on one grid (pass the first call's cell size as
    `cell`) give nearly the same points; a random subsample's counts fluctuate by about sqrt(n)
    per region, which CPD reads as the surface sliding along itself. Without `cell`, the cell
    size is searched so that the count lands between 85 % of target and target. P itself is
    returned (cell 0) when it has no more than target points and no cell is given.
    """
    if cell is None and len(P) <= target:
        return P, weights, 0.0

    def cells(h):
        _, inverse = np.unique(np.floor(P / h).astype(np.int64), axis=0, return_inverse=True)
        inverse = inverse.ravel()
        return int(inverse.max()) + 1, inverse

    if cell is not None and cell > 0:
        h = cell
        count, inverse = cells(h)
    else:
        h = (float(np.max(P.max(0) - P.min(0))) or 1.0) / np.sqrt(target)  # count ~ 1 / h^2 on a surface
        best = None
        for _ in range(12):
            count, inverse = cells(h)
            if count <= target and (best is None or count > best[0]):
                best = (count, inverse, h)
            if 0.85 * target <= count <= target:
                break
            h *= np.sqrt(count / target) * (1.02 if count > target else 1.0)
        while best is None:  # still above target: coarser cells until it fits (one cell at worst)
            h *= 2.0
            count, inverse = cells(h)
            if count <= target:
                best = (count, inverse, h)
        count, inverse, h = best
    wsum = np.bincount(inverse, weights=weights, minlength=count)
    C = np.stack([np.bincount(inverse, weights=weights * P[:, d], minlength=count) for d in range(3)], axis=1)
    return C / wsum[:, None], wsum, h


def vertex_areas(V: np.ndarray, F: np.ndarray) -> np.ndarray:
    """A third of the area of the triangles around every vertex, scaled to mean 1 (1 for a
    vertex in no triangle)."""
    area = 0.5 * np.linalg.norm(np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]]), axis=1)
    out = np.bincount(F.ravel(), weights=np.repeat(area / 3.0, 3), minlength=len(V))
    out[out <= 0] = out[out > 0].mean() if (out > 0).any() else 1.0
    return out / out.mean()


class _Field:
    """v(z) = Phi(z) B: the Gaussian kernel's Nyström features on inducing points C.

    G(z, z') ~ Phi(z) Phi(z')^T with Phi(z) = G(z, C) U S^(-1/2) over the eigenpairs (S, U) of
    G(C, C) above 1e-10 of the largest: the field's RKHS norm is |B|^2, so the CPD M-step is
    the r x r solve (Phi^T d(P1) Phi + lam sigma2 I) B = Phi^T (P X - d(P1) Y).
    """

    def __init__(self, C: np.ndarray, beta: float):
        S, U = np.linalg.eigh(_kernel(C, C, beta))
        keep = S > 1e-10 * S.max()
        self.C, self.beta = C, beta
        self.proj = U[:, keep] / np.sqrt(S[keep])
        self.B = np.zeros((int(keep.sum()), 3))

    def features(self, Z: np.ndarray) -> np.ndarray:
        return _kernel(Z, self.C, self.beta) @ self.proj

    def at(self, Phi: np.ndarray) -> np.ndarray:
        return Phi @ self.B

    def mstep(self, Y, Phi, P1, PX, sigma2, lam):
        lhs = Phi.T @ (P1[:, None] * Phi)
        lhs[np.diag_indices_from(lhs)] += lam * sigma2
        self.B = cho_solve(cho_factor(lhs), Phi.T @ (PX - P1[:, None] * Y))

    def energy(self, lam):
        return lam / 2.0 * float((self.B * self.B).sum())


def _em(estep, Y, X, Phi, field, sigma2, lam, tol, iterations):
    """CPD's EM iterations on Y -> X with the E-step given; returns (T, sigma2, iterations,
    converged). Stops when the objective changes by less than tol, relatively."""
    L_old, T = np.inf, Y + field.at(Phi)
    for it in range(1, iterations + 1):
        P1, Pt1, PX, L = estep(T, sigma2)
        L += 1.5 * P1.sum() * np.log(sigma2) + field.energy(lam)
        field.mstep(Y, Phi, P1, PX, sigma2, lam)
        T = Y + field.at(Phi)
        sigma2 = _sigma2(X, T, Pt1, P1, PX, P1.sum())
        if np.isfinite(L_old) and abs(L_old - L) <= tol * abs(L):
            return T, sigma2, it, True
        L_old = L
    return T, sigma2, iterations, False


def deformable_cpd(Y: np.ndarray, X: np.ndarray, *, beta: float = 2.0, lam: float = 2.0, w: float = 0.1,
                   tol: float = 1e-5, max_iter: int = 150, inducing: int = 300, coarse: int = 1000,
                   neighbours: int = 12, fine_iter: int = FINE_ITER, sigma2: float | None = None,
                   y_weights: np.ndarray | None = None, x_weights: np.ndarray | None = None,
                   seed: int = 0) -> CPDResult:
    """Register Y (M, 3, moving) onto X (N, 3, fixed); see the module doc.

    beta, lam, w, tol, max_iter: CPD's parameters (normalised units), max_iter for the coarse
    stage; y_weights, x_weights: surface area of every point (vertex_areas), which makes the
    fit independent of how densely each surface is sampled (None: uniform, plain CPD);
    sigma2: the starting variance (normalised units; None: CPD's, from all pairs);
    inducing: number k of inducing points of the field; coarse: about how many grid
    representatives of each set the coarse stage registers; neighbours: K of the
    truncated E-step; fine_iter: iteration cap of the fine stage. Deterministic for a given seed.
    """
    Y = np.asarray(Y, dtype=np.float64)
    X = np.asarray(X, dtype=np.float64)
    if Y.ndim != 2 or X.ndim != 2 or Y.shape[1] != 3 or X.shape[1] != 3:
        raise ValueError("Y and X must be (n, 3) arrays")
    if not 0 <= w < 1:
        raise ValueError("w must be in [0, 1)")
    rng = np.random.default_rng(seed)
    pi_all = np.ones(len(Y)) if y_weights is None else np.asarray(y_weights, float) / np.mean(y_weights)
    a_all = np.ones(len(X)) if x_weights is None else np.asarray(x_weights, float) / np.mean(x_weights)
    Yn, _, _ = _normalise(Y, pi_all)
    Xn, xmean, xscale = _normalise(X, a_all)

    # Coarse sets: each surface reduced on a grid, cells weighted by their area.
    # One grid for both (both are normalised), so that what did not move reduces alike.
    Ys, pi_s, cell = reduce_points(Yn, pi_all, coarse)
    Xs, a_s, _ = reduce_points(Xn, a_all, coarse, cell=cell or None)
    pi_s, a_s = pi_s / pi_s.mean(), a_s / a_s.mean()
    C = Ys[rng.choice(len(Ys), min(inducing, len(Ys)), replace=False)] if len(Ys) > inducing else Ys
    field = _Field(C, beta)

    # Coarse stage: reduced sets, dense E-step.
    # sigma2 = mean over all pairs of |x - y|^2 / 3, from the sums (CPD's start), unless given.
    if sigma2 is None:
        sigma2 = float(((Xs * Xs).sum(1).mean() + (Ys * Ys).sum(1).mean() - 2.0 * Xs.mean(0) @ Ys.mean(0)) / 3.0)
    T, sigma2, it, converged = _em(lambda T_, s2: _estep_dense(Xs, T_, s2, w, a_s, pi_s), Ys, Xs,
                                   field.features(Ys), field, sigma2, lam, tol, max_iter)

    # Fine stage: every point, E-step on the K nearest points of X.
    Phi = field.features(Yn)
    T = Yn + field.at(Phi)
    tree = cKDTree(Xn)
    # The coarse sets' sigma is larger than the full sets' spacing allows: restart it here.
    d, _ = tree.query(T, k=1)
    sigma2 = min(sigma2, max(float((d * d).mean()) / 3.0, 1e-10)) if converged else sigma2
    K = min(neighbours, len(Xn))
    T, sigma2, fit, fine_conv = _em(lambda T_, s2: _estep_knn(tree, Xn, T_, s2, w, K, a_all, pi_all), Yn, Xn,
                                    Phi, field, sigma2, lam, tol, fine_iter)
    return CPDResult(registered=T * xscale + xmean, sigma2=sigma2, iterations=it + fit,
                     converged=converged and fine_conv)
