"""The noise of a frame pair's surfaces and the smoothing the patches fit through under it
(meshseq.matching.denoise), on hand-checkable planes and generated tubes."""

import numpy as np
import pytest
from meshseq import _core, synthetic
from meshseq.matching import denoise
from meshseq.matching.pair import MatchOptions, match_pair, median_edge


def grid(n=40):
    """A flat square grid of (n + 1)^2 vertices in z = 0, edge 1 / n, two triangles a cell."""
    x = np.linspace(0.0, 1.0, n + 1)
    X, Y = np.meshgrid(x, x, indexing="ij")
    V = np.stack([X.ravel(), Y.ravel(), np.zeros(X.size)], 1)
    idx = np.arange(len(V)).reshape(n + 1, n + 1)
    a, b, c, d = idx[:-1, :-1], idx[1:, :-1], idx[1:, 1:], idx[:-1, 1:]
    F = np.concatenate([np.stack([a, b, c], -1).reshape(-1, 3), np.stack([a, c, d], -1).reshape(-1, 3)])
    return V, F.astype(np.int32)


def test_roughness_reads_the_noise_of_the_points_and_not_a_smooth_error():
    """Points over a plane with Gaussian heights of sigma: s_v - the mean of its k neighbours
    has sigma sqrt(1 + 1/k), so the median of its size is 0.6745 sigma sqrt(1 + 1/k) (k = 6 inside
    this grid). A smooth error of ten times that (a bump over the whole square) cancels."""
    V, F = grid()
    surface = _core.SurfaceQueries(V, F)
    edge = median_edge(V, F)
    sigma = 0.1 * edge
    rng = np.random.default_rng(0)
    noisy = V + np.c_[np.zeros((len(V), 2)), rng.normal(0.0, sigma, len(V))]
    expected = 0.6745 * sigma * np.sqrt(1 + 1 / 6) / edge
    assert denoise.roughness(V, F, noisy, surface, edge) == pytest.approx(expected, rel=0.1)
    bump = V + np.c_[np.zeros((len(V), 2)), 10 * sigma * np.sin(np.pi * V[:, 0]) * np.sin(np.pi * V[:, 1])]
    assert denoise.roughness(V, F, bump, surface, edge) < 0.05 * expected
    assert denoise.roughness(V, F, V, surface, edge) == 0.0


def test_taubin_removes_noise_without_shrinking_and_leaves_a_lone_vertex():
    """A closed tube with noise of 5 % of an edge on its radius: 10 iterations take out most of
    the noise, and the mean radius stays (plain Laplacian smoothing would shrink it). A vertex in
    no triangle stays where it is; 0 iterations copy."""
    V, F = synthetic.tube_mesh(3.0, 0.6, 60, 40)
    ring = V[:, 0] > 0.2
    ring &= V[:, 0] < 2.8                                             # away from the flat caps
    r = np.linalg.norm(V[:, 1:], axis=1)
    rng = np.random.default_rng(1)
    noisy = V.copy()
    noisy[:, 1:] *= (1 + rng.normal(0, 0.05 * median_edge(V, F) / 0.6, len(V)))[:, None]
    noisy = np.vstack([noisy, [[9.0, 9.0, 9.0]]])                     # a lone vertex
    smooth = denoise.taubin(noisy, F, 10)
    before = np.std(np.linalg.norm(noisy[:-1][ring, 1:], axis=1) - r[ring])
    after = np.std(np.linalg.norm(smooth[:-1][ring, 1:], axis=1) - r[ring])
    assert after < 0.4 * before, (before, after)
    assert np.mean(np.linalg.norm(smooth[:-1][ring, 1:], axis=1)) == pytest.approx(0.6, rel=0.003)
    np.testing.assert_array_equal(smooth[-1], [9.0, 9.0, 9.0])
    np.testing.assert_array_equal(denoise.taubin(noisy, F, 0), noisy)


def test_smoothing_only_above_the_floor_and_more_with_more_noise():
    assert denoise.smoothing_iterations(0.0) == 0
    assert denoise.smoothing_iterations(denoise.ROUGH_FLOOR * 0.99) == 0
    assert denoise.smoothing_iterations(float("nan")) == 0
    assert 0 < denoise.smoothing_iterations(0.04) < denoise.smoothing_iterations(0.1)


def test_a_noisy_pair_is_smoothed_and_matched_closer_a_clean_one_is_left_alone():
    """A generated tube pair (stretching, turning) with noise of 0.1 % of the diagonal: its
    roughness is over the floor, and the patches fitted through the smoothed frames land closer
    to the truth than without (measured: 0.27 % of the diagonal against 0.31 % on average).
    Above all the still part no longer slides as one body: its mean error, a slide along the
    tube of 0.41 % of the diagonal unsmoothed, is 0.05 %. Without noise the pair is not
    smoothed."""
    noisy = synthetic.unconstrained_tube(frames=5, vertices=3000, seed=0, noise=0.001)
    clean = synthetic.articulated_tube(frames=5, vertices=6000, seed=0)
    i = 3
    (V, F), (Vn, Fn) = noisy.frames[i], noisy.frames[i + 1]
    org = noisy.original[i]
    truth = clean.frames[i + 1][0][org] - clean.frames[i][0][org]
    still = noisy.parts[i] == 0
    diag = float(np.linalg.norm(np.ptp(V, axis=0)))
    auto = match_pair(V, F, Vn, Fn, MatchOptions())
    off = match_pair(V, F, Vn, Fn, MatchOptions(smoothing=0))
    assert auto.quality["roughness"] > denoise.ROUGH_FLOOR and auto.quality["smoothing"] > 0
    assert off.quality["smoothing"] == 0
    err_auto = np.linalg.norm(auto.displacement - truth, axis=1).mean() / diag
    err_off = np.linalg.norm(off.displacement - truth, axis=1).mean() / diag
    assert err_auto < err_off, (err_auto, err_off)
    slide_auto = np.linalg.norm((auto.displacement - truth)[still].mean(axis=0)) / diag
    slide_off = np.linalg.norm((off.displacement - truth)[still].mean(axis=0)) / diag
    assert slide_auto < 0.3 * slide_off, (slide_auto, slide_off)
    calm = synthetic.unconstrained_tube(frames=3, vertices=3000, seed=0)
    m = match_pair(*calm.frames[1], *calm.frames[2], MatchOptions())
    assert m.quality["roughness"] < denoise.ROUGH_FLOOR and m.quality["smoothing"] == 0
