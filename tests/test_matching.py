"""Matching (paper Section 3) against known deformations, and the unconstrained pipeline."""

import json
import os
import subprocess
import sys
import warnings

import meshseq
import numpy as np
import pytest
from meshseq import _core, synthetic
from meshseq.io.frames import FrameSource
from meshseq.matching import blas as matching_blas
from meshseq.matching import sequence as matching_sequence
from meshseq.matching.cpd import deformable_cpd, reduce_points, vertex_areas
from meshseq.matching.pair import MatchOptions, PairMatch, flipped_area, match_pair, predicted_motion
from meshseq.matching.patches import local_fit, nearest_points, refine_patches
from meshseq.matching.sequence import RegistrationWarning, keeps_predicted, match_sequence, spread_pairs
from meshseq.matching.store import MatchDir


@pytest.fixture(scope="module")
def surfaces():
    """One generated surface sampled twice on its own (1200 and 1000 vertices)."""
    V, F = synthetic.tube_mesh(3.0, 0.6, 60, 30, relief=0.2)
    A, FA, _ = _core.decimate(V, F, 1200, 1)
    B, FB, _ = _core.decimate(V, F, 1000, 2)
    return A, FA, B, FB, float(np.linalg.norm(V.max(0) - V.min(0)))


def bend(P):
    Q = P.copy()
    Q[:, 1] += 0.25 * np.sin(1.2 * P[:, 0])
    Q[:, 2] += 0.1 * P[:, 0]
    return Q


def rigid(P):
    a = np.radians(10.0)
    R = np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1.0]])
    return P @ R.T + np.array([0.2, -0.1, 0.05])


@pytest.mark.parametrize("deform", [bend, rigid])
def test_cpd_recovers_known_deformation(surfaces, deform):
    A, FA, B, FB, diag = surfaces
    r = deformable_cpd(A, deform(B), y_weights=vertex_areas(A, FA), x_weights=vertex_areas(B, FB))
    err = np.linalg.norm(r.registered - deform(A), axis=1) / diag
    assert err.mean() <= 0.01, err.mean()


def test_patches_take_a_smooth_error_out_of_a_registration(surfaces):
    """A rigid motion registered with a smooth error along the surface (as CPD's field errs):
    the rigid patches, fitted onto the next surface, halve it."""
    A, FA, B, FB, diag = surfaces
    truth, X = rigid(A), rigid(B)
    error = np.stack([0.03 * np.sin(2 * A[:, 0]) + 0.02, 0.02 * np.cos(A[:, 0]), 0 * A[:, 0]], axis=1)
    R = _core.project(X, FB, truth + error)
    refined = _core.project(X, FB, refine_patches(A, FA, R, X, FB, 0.03))
    before = np.linalg.norm(R - truth, axis=1).mean() / diag
    after = np.linalg.norm(refined - truth, axis=1).mean() / diag
    assert before > 0.005 and after <= 0.5 * before, (before, after)
    assert refine_patches(A, FA, R, X, FB, 0.0) is R  # patch 0: CPD alone


def test_a_patch_is_judged_at_a_vertex_by_its_points_nearest_it():
    """Points at x = 0, 1, 2, 3 of one patch, with squared residuals 1, 2, 4, 8: its members at
    x = 0.1, 1.6 and 2.9 are judged by the two points nearest each ({0, 1}, {1, 2}, {2, 3}),
    their mean 1.5, 3 and 6; asking for all the points gives their mean, 3.75, everywhere."""
    P = np.array([[[0.0, 0, 0], [1, 0, 0], [2, 0, 0], [3, 0, 0]]])
    M = np.array([[[0.1, 0, 0], [1.6, 0.2, 0], [2.9, 0, 0.1]]])
    r2 = np.array([[1.0, 2, 4, 8]])
    near = nearest_points(M, P, 2)
    assert near.shape == (1, 3, 2) and near.dtype == np.uint8
    assert [sorted(n) for n in near[0].tolist()] == [[0, 1], [1, 2], [2, 3]]
    np.testing.assert_allclose(local_fit(r2, near), [[1.5, 3.0, 6.0]])
    np.testing.assert_allclose(local_fit(r2, nearest_points(M, P, 4)), [[3.75, 3.75, 3.75]])


def test_under_noise_a_vertex_takes_the_mean_of_the_patches_that_fit_as_well_as_the_best():
    """A generated tube that does not move between two frames, with noise of 0.1 % of the
    diagonal on both: every patch's fit rolls or slides a little its own way, so the one that
    fits best near a vertex carries its whole error (measured: 0.51 % of the diagonal from the
    truth), the mean of those that fit as well a part of it (0.27 %)."""
    noisy = synthetic.articulated_tube(frames=3, vertices=3000, noise=0.001, seed=0)
    clean = synthetic.articulated_tube(frames=3, vertices=3000, seed=0)
    (V, F), (W, FW) = noisy.frames[1], noisy.frames[2]
    diag = float(np.linalg.norm(np.ptp(V, axis=0)))
    start = _core.SurfaceQueries(W, FW).closest(V)[0]
    out = refine_patches(V, F, start, W, FW, 0.03)
    truth = V + clean.frames[2][0] - clean.frames[1][0]           # the noise of V carried along
    error = float(np.linalg.norm(out - truth, axis=1).mean()) / diag
    assert error < 0.004, error


def test_a_plane_turning_in_itself_takes_the_motion_of_patches_that_see_the_turn():
    """A square tray (a flat floor, walls at 56 degrees) turned by 4 degrees about its axis, the
    registration starting from no motion: a patch on the floor fits whatever its turn, so the
    floor's vertices take the patches that reach the walls' corners (measured: the floor's error
    halves, 0.016 -> 0.008; when the floor's own patches could win, as their misfit is 0,
    0.015)."""
    n = 30
    x = np.linspace(0, 1, n + 1)
    X, Y = np.meshgrid(x, x, indexing="ij")
    Z = 1.5 * np.maximum(0, np.maximum(np.abs(X - 0.5), np.abs(Y - 0.5)) - 0.3)
    V = np.stack([X.ravel(), Y.ravel(), Z.ravel()], 1)
    idx = np.arange(len(V)).reshape(n + 1, n + 1)
    a, b, c, d = idx[:-1, :-1], idx[1:, :-1], idx[1:, 1:], idx[:-1, 1:]
    F = np.concatenate([np.stack([a, b, c], -1).reshape(-1, 3), np.stack([a, c, d], -1).reshape(-1, 3)])
    F = F.astype(np.int32)
    t = np.radians(4.0)
    W = (V - [0.5, 0.5, 0]) @ np.array([[np.cos(t), -np.sin(t), 0], [np.sin(t), np.cos(t), 0], [0, 0, 1.0]]).T
    W += [0.5, 0.5, 0]
    out = refine_patches(V, F, V.copy(), W, F, 0.03)
    floor = V[:, 2] == 0
    before = np.linalg.norm(V - W, axis=1)[floor].mean()
    after = np.linalg.norm(out - W, axis=1)[floor].mean()
    assert after <= 0.7 * before, (before, after)


def articulate(P):
    """The tube's far half (x > 1.5) turned by 20 degrees about the joint at x = 1.5."""
    a = np.radians(20.0)
    R = np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1.0]])
    Q = P.copy()
    far = P[:, 0] > 1.5
    Q[far] = (P[far] - [1.5, 0, 0]) @ R.T + [1.5, 0, 0]
    return Q


def test_match_pair_is_closer_with_patches_and_judges_cpd_itself(surfaces):
    A, FA, B, FB, diag = surfaces
    plain = match_pair(A, FA, articulate(B), FB, MatchOptions(patch=0.0))
    patched = match_pair(A, FA, articulate(B), FB, MatchOptions())
    err = [np.linalg.norm(A + m.displacement - articulate(A), axis=1).mean() / diag for m in (plain, patched)]
    assert err[1] < err[0], err
    assert patched.quality["distortion"] > 0.0  # CPD's field, not the rigid patches', is judged
    with pytest.raises(ValueError):
        MatchOptions(patch=1.0)


def unweld(V, F, every=2):
    """V and F with the corners of every other triangle moved to copies of their vertices,
    appended after V (a mesh saved unwelded, or split along seams)."""
    F = F.copy()
    split = F[::every].ravel()
    F[::every] = (len(V) + np.arange(len(split))).reshape(-1, 3)
    return np.vstack([V, V[split]]), F, np.concatenate([np.arange(len(V)), split])


def test_a_pair_saved_unwelded_is_matched_as_welded(surfaces):
    """Vertices at one position are registered as one: every copy takes the map and the
    displacement of its position, and a map lands on the first vertex of its position."""
    A, FA, B, FB, diag = surfaces
    Bt = rigid(B)
    welded = match_pair(A, FA, Bt, FB, MatchOptions())
    UA, UFA, of_a = unweld(A, FA)
    UB, UFB, _ = unweld(Bt, FB, every=3)
    unwelded = match_pair(UA, UFA, UB, UFB, MatchOptions())
    assert len(unwelded.map) == len(UA)
    np.testing.assert_array_equal(unwelded.map, welded.map[of_a])
    np.testing.assert_array_equal(unwelded.displacement, welded.displacement[of_a])
    assert unwelded.quality == welded.quality
    # With a start (the predicted pass), welded onto unwelded and unwelded onto welded alike: the
    # start was dropped when only the next frame had copies.
    start = 0.5 * welded.displacement
    from_start = match_pair(A, FA, Bt, FB, MatchOptions(), start)
    for a, fa, b, fb, of in ((A, FA, UB, UFB, np.arange(len(A))), (UA, UFA, Bt, FB, of_a)):
        m = match_pair(a, fa, b, fb, MatchOptions(), start[of])
        assert m.quality["start"] == "predicted"
        np.testing.assert_array_equal(m.displacement, from_start.displacement[of])


def test_cpd_with_outlier_weight_survives_outliers(surfaces):
    A, FA, B, FB, diag = surfaces
    X = bend(B)
    rng = np.random.default_rng(0)
    outliers = rng.uniform(X.min(0), X.max(0), size=(len(X) // 10, 3))
    r = deformable_cpd(A, np.vstack([X, outliers]), w=0.1)
    err = np.linalg.norm(r.registered - bend(A), axis=1) / diag
    assert err.mean() <= 0.01, err.mean()


def test_cpd_never_builds_dense_full_matrices(surfaces, monkeypatch):
    """The E-step on all points is the k-NN one; the dense one sees only the subsamples."""
    import meshseq.matching.cpd as cpd

    A, FA, B, FB, _ = surfaces
    seen = []
    dense = cpd._estep_dense

    def spy(X, T, *args):
        seen.append(len(X) * len(T))
        return dense(X, T, *args)

    monkeypatch.setattr(cpd, "_estep_dense", spy)
    deformable_cpd(A, B, coarse=300)
    assert max(seen) <= 300 * 300


def test_grid_reduction_follows_the_surface_not_the_sampling(surfaces):
    """Two samplings of one surface reduced on one grid give about the same weighted points:
    their centroids lie far closer than the sampling spacing; the total weight is kept and the
    count of a searched grid never exceeds the target."""
    from scipy.spatial import cKDTree

    A, FA, B, FB, diag = surfaces
    ra, wa, cell = reduce_points(A, vertex_areas(A, FA), 300)
    rb, wb, _ = reduce_points(B, vertex_areas(B, FB), 300, cell=cell)
    assert 0.85 * 300 <= len(ra) <= 300 and 0.8 * 300 <= len(rb) <= 1.2 * 300
    assert np.isclose(wa.sum(), len(A)) and np.isclose(wb.sum(), len(B))
    spacing = np.median(cKDTree(A).query(A, k=2)[0][:, 1])
    assert np.average(cKDTree(rb).query(ra)[0], weights=wa) < 0.5 * spacing
    assert np.allclose(wa @ ra / wa.sum(), vertex_areas(A, FA) @ A / len(A))
    P, w, _ = reduce_points(A[:10], np.ones(10), 300)
    assert len(P) == 10


def test_projection_lands_on_the_surface(surfaces):
    _, _, B, FB, _ = surfaces
    Q = B[::7] + np.random.default_rng(1).normal(scale=0.05, size=B[::7].shape)
    P = _core.project(B, FB, Q, "closest")
    again = _core.project(B, FB, P, "closest")
    assert np.abs(again - P).max() < 1e-9  # closest points are fixed points
    T = _core.project(B, FB, Q, "tangent")
    assert np.isfinite(T).all() and np.linalg.norm(T - Q, axis=1).max() < np.linalg.norm(Q - P, axis=1).max() * 3


def test_a_mirrored_registration_is_seen_inside_out(surfaces):
    """Mirroring a symmetric surface onto itself keeps every edge length (the distortion sees
    nothing) but turns its triangles inside out; a registration that follows the surface
    does not."""
    V, F = synthetic.tube_mesh(3.0, 0.6, 40, 24)  # symmetric under y -> -y
    mirrored = V * np.array([1.0, -1.0, 1.0])
    assert flipped_area(V, F, V, F) == 0.0
    assert flipped_area(mirrored, F, V, F) > 0.99
    A, FA, B, FB, _ = surfaces
    r = deformable_cpd(A, bend(B), y_weights=vertex_areas(A, FA), x_weights=vertex_areas(B, FB))
    assert flipped_area(r.registered, FA, bend(B), FB) < 0.02


@pytest.mark.parametrize("predict", [True, False])
def test_a_failed_pair_is_registered_again_from_the_motion_before_it(surfaces, monkeypatch, predict):
    """Frames that move on at constant velocity: the prediction from the pair before is the
    next displacement; a pair whose first registration failed is registered again from it, and
    the better result replaces it without a warning: by the pass that starts every pair from
    the motion before (predict), or else by the retry of failed pairs."""
    import meshseq.matching.pair as pair_module
    import meshseq.matching.sequence as sequence_module

    A, FA, _, _, _ = surfaces
    v = np.array([0.05, 0.0, 0.02])
    frames = [(A + k * v, FA) for k in range(3)]
    assert np.allclose(predicted_motion(frames[1][0], frames[0][0], np.tile(v, (len(A), 1))), v)
    real = pair_module.match_pair
    starts = []

    def first_fails(V, F, Vn, Fn, options, start=None, cpd=None):
        m = real(V, F, Vn, Fn, options, start=start, cpd=cpd)
        starts.append(start)
        if start is None and np.allclose(V, frames[1][0]):
            m.failed = True  # as if the registration had mirrored a region
        return m

    monkeypatch.setattr(sequence_module, "match_pair", first_fails)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        result = meshseq.segment(frames, matching="cpd", match_options=MatchOptions(workers=1, predict=predict))
    assert not any(issubclass(w.category, RegistrationWarning) for w in caught)
    pairs = result.document["matching"]["pairs"]
    assert [p["failed"] for p in pairs] == [False, False]
    assert pairs[1]["start"] == "predicted" and bool(pairs[1].get("retried")) != predict
    assert np.allclose(starts[-1], v, atol=0.01)  # registered again from the motion before


def test_a_prediction_is_kept_unless_it_fits_significantly_worse():
    """keeps_predicted: a tie or a better fit keeps the registration from the predicted motion;
    one whose mean residual is over 2 standard errors of the difference larger does not; when
    either failed, the one that did not (or the less inside out) wins."""
    rest = {"failed": False, "residual": 0.050, "residual_sd": 0.04, "flipped": 0.01, "distortion": 0.03}
    se = np.sqrt(2 * 0.04 ** 2 / 1000)  # 0.00179 for 1000 vertices
    for residual, kept in ((0.050, True), (0.040, True), (0.050 + 1.9 * se, True), (0.050 + 2.1 * se, False)):
        assert keeps_predicted({**rest, "residual": residual}, rest, 1000) == kept, residual
    assert keeps_predicted({**rest, "residual": 0.09}, {**rest, "failed": True}, 1000)
    assert not keeps_predicted({**rest, "failed": True}, rest, 1000)
    assert keeps_predicted({**rest, "failed": True, "flipped": 0.2}, {**rest, "failed": True, "flipped": 0.3}, 1000)


def test_the_pass_from_the_motion_before_replaces_a_slid_pair_and_keeps_a_good_one(surfaces, monkeypatch, tmp_path):
    """Four frames of a surface translating at constant velocity v. The registration from rest
    of pair 1 is made to slide by 0.3 v (as CPD does along a surface that slides in itself) at an
    unchanged residual: the registration from the motion before (v) ties, and replaces it. At
    pair 2 the one from the motion before is made to fit the surface far worse: the one from
    rest stays. The staging folder is gone afterwards."""
    import meshseq.matching.sequence as sequence_module

    A, FA, _, _, _ = surfaces
    v = np.array([0.04, 0.01, 0.0])
    frames = [(A + k * v, FA) for k in range(4)]
    real = sequence_module.match_pair

    def doctored(V, F, Vn, Fn, options, start=None, cpd=None):
        m = real(V, F, Vn, Fn, options, start=start, cpd=cpd)
        i = int(np.argmin([np.abs(V - f[0]).max() for f in frames]))
        if i == 1 and start is None:
            m.displacement = m.displacement + 0.3 * v
        if i == 2 and start is not None:
            m.quality["residual"] += 0.5
        return m

    monkeypatch.setattr(sequence_module, "match_pair", doctored)
    store = sequence_module.match_sequence(FrameSource(frames), MatchOptions(workers=1), str(tmp_path / "m"))
    starts = [p["start"] for p in sorted(store.doc["pairs"], key=lambda p: p["pair"])]
    assert starts == ["rest", "predicted", "rest"]
    D1 = MatchDir.open(str(tmp_path / "m")).displacement(1)
    assert np.abs(D1 - v).max() < 0.1 * np.linalg.norm(v)  # the slide is gone
    assert not os.path.exists(tmp_path / "m" / ".predicted")


def test_unrelated_shapes_are_reported(surfaces, tmp_path):
    A, FA, B, FB, _ = surfaces
    S, FS = synthetic.tube_mesh(0.8, 0.8, 20, 30, relief=0.1)
    assert not match_pair(A, FA, bend(B), FB, MatchOptions()).failed
    assert match_pair(A, FA, S, FS, MatchOptions()).failed
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        result = meshseq.segment([(A, FA), (bend(B), FB), (S, FS)], matching="cpd",
                                 match_options=MatchOptions(workers=1))
    assert any(issubclass(w.category, RegistrationWarning) for w in caught)
    found = result.document["matching"]["warnings"]
    assert len(found) == 1 and found[0].startswith("frames 1 -> 2 could not be registered")
    assert [p["failed"] for p in result.document["matching"]["pairs"]] == [False, True]


def test_remapping_labels_every_vertex():
    """Majority, neighbourhood voting, and a component with no matched vertex."""
    V, F = synthetic.tube_mesh(2.0, 0.3, 20, 12)
    V2 = V + np.array([5.0, 0, 0])  # a second, separate component
    Vall, Fall = np.vstack([V, V2]), np.vstack([F, F + len(V)])
    tracked = np.full(len(V), -1, dtype=np.int32)
    tracked[::9] = np.arange(0, len(V), 9)  # a few frame-0 vertices reach component one only
    labels0 = (V[:, 0] > 1.0).astype(np.int32)
    labels, stats = _core.remap_labels(Vall, Fall.astype(np.int32), tracked, labels0)
    assert (labels >= 0).all()
    assert stats["matched"] == len(range(0, len(V), 9)) and stats["nearest"] > 0
    assert set(np.unique(labels[len(V):])) <= {0, 1}
    # voting follows the matched labels on the first component
    assert (labels[: len(V)][V[:, 0] < 0.5] == 0).all() and (labels[: len(V)][V[:, 0] > 1.5] == 1).all()


def perfect_matching(seq, path):
    """The true matching of a generated unconstrained sequence, saved as a MatchDir."""
    from scipy.spatial import cKDTree

    store = MatchDir.create(str(path), [], [len(f[0]) for f in seq.frames], MatchOptions())
    for k in range(len(seq.frames) - 1):
        truth = seq.dynamic.frames[k + 1][0][seq.original[k]]
        _, m = cKDTree(seq.frames[k + 1][0]).query(truth)
        store.put(k, PairMatch(map=m.astype(np.int32), displacement=truth - seq.frames[k][0],
                               quality={"coverage": 0.0, "residual": 0.0, "distortion": 0.0, "iterations": 0,
                                        "converged": True}, failed=False))
    store.close()
    return str(path)


def test_unconstrained_sequence_with_known_matching(tmp_path):
    """Tracking, segmentation and remapping on frames meshed on their own, given the true
    matching: ARI >= 0.90 per frame on average, start frames within one frame."""
    seq = synthetic.unconstrained_tube(frames=10, vertices=3000, seed=0)
    counts = [len(f[0]) for f in seq.frames]
    assert min(abs(a - b) / max(a, b) for a, b in zip(counts, counts[1:])) >= 0.10
    result = meshseq.segment(seq.frames, matching=perfect_matching(seq, tmp_path / "m"))
    assert [len(lab) for lab in result.labels] == counts
    scores = [meshseq.adjusted_rand_index(result.labels[k], seq.parts[k]) for k in range(len(counts))]
    assert np.mean(scores) >= 0.90, scores
    for part, start in enumerate(seq.starts):
        ids, n = np.unique(result.labels[0][seq.parts[0] == part], return_counts=True)
        assert abs(result.cluster(int(ids[n.argmax()]))["first_frame"] - start) <= 1, part


def _scored(seq, result) -> tuple[float, list[dict]]:
    """A generated unconstrained sequence's ARI per frame against its truth, averaged over the
    frames, and per part the cluster (its dict) holding most of the part's vertices at frame 0."""
    ari = float(np.mean([meshseq.adjusted_rand_index(result.labels[k], seq.parts[k]) for k in range(len(seq.frames))]))
    found = []
    for part in range(len(seq.starts)):
        ids, n = np.unique(result.labels[0][seq.parts[0] == part], return_counts=True)
        found.append(result.cluster(int(ids[n.argmax()])))
    return ari, found


def test_unconstrained_sequence_with_cpd_against_the_truth():
    """CPD, patches, tracking, segmentation and remapping on generated tubes meshed on their
    own (the first two seeds): ARI >= 0.90 per frame on average, as the issue asks (0.934 and
    0.930 measured on 2026-12-20; 0.950 and 0.956 on saved matchings since the boundaries are
    read on the frames' surfaces, docs/method.md), every start frame within one, the part that
    never moves static, no rigid part stretched, and the stretched part stretched: on seed 0 it
    stayed one rigid cluster (ARI 0.893) until the kinds were read on positions averaged within
    the clusters (docs/method.md, "Registered: the stretch read through the tracking's own
    error"; 0.934 now)."""
    scores = []
    for seed in (0, 1):
        seq = synthetic.unconstrained_tube(frames=10, vertices=3000, seed=seed)
        result = meshseq.segment(seq.frames, match_options=MatchOptions(workers=2))
        ari, found = _scored(seq, result)
        scores.append(ari)
        for part, (start, c) in enumerate(zip(seq.starts, found)):
            assert abs(c["first_frame"] - start) <= 1, (seed, part, c)
            if seq.kinds[part] == "static":
                assert c["kind"] == "static", (seed, part, c)
            if seq.kinds[part] == "rigid":
                assert c["kind"] == "rigid", (seed, part, c)
            if seq.kinds[part] == "stretched":
                assert c["kind"] == "stretched", (seed, part, c)
        # No confetti: a cluster the per-step relaxation shrank below min_cluster is merged
        # (seed 0 kept one of 24 vertices, under the 102 of min_cluster, before).
        _, sizes = np.unique(result.labels[0], return_counts=True)
        assert sizes.min() >= result.parameters["min_cluster_vertices"], (seed, sizes)
    assert np.mean(scores) >= 0.90, scores


def test_noisy_unconstrained_sequences_meet_the_issue_with_their_kinds_and_start_frames():
    """The same tubes with noise of 0.1 % of the diagonal (the first two seeds): the pairs are
    rough, so they are matched through smoothed frames (denoise.py); ARI >= 0.90 per frame on
    average, as the issue asks, every start frame within one, and every part of its kind. The
    stretched part came out rigid on both (ARI 0.865 and 0.864) until its kind was also read on
    the frames' own surfaces, which the matching's flattening of the stretch does not reach
    (SurfaceKinds, docs/method.md, "Kinds over the whole sequence": 0.904 and 0.909), and every
    frame holds 0.90 since the boundaries and every frame's labels are also read there
    (docs/method.md, "Boundaries on the frames' surfaces": 0.939 and 0.938, every frame 0.93 or
    more, on saved matchings; the labels had drifted from the joints over the frames, seed 18
    from 0.880 at frame 0 to 0.847 at frame 9). Without the smoothing the still part came out
    rigid, its start frame late, and seed 0's ARI was 0.809."""
    scores = []
    for seed in (0, 1):
        seq = synthetic.unconstrained_tube(frames=10, vertices=3000, seed=seed, noise=0.001)
        result = meshseq.segment(seq.frames, match_options=MatchOptions(workers=2))
        assert result.document["matching"]["smoothing"]["iterations"] > 0
        ari, found = _scored(seq, result)
        per_frame = [meshseq.adjusted_rand_index(result.labels[k], seq.parts[k]) for k in range(len(seq.frames))]
        assert min(per_frame) >= 0.90, (seed, per_frame)
        scores.append(ari)
        for part, (start, c) in enumerate(zip(seq.starts, found)):
            assert abs(c["first_frame"] - start) <= 1, (seed, part, c)
            assert c["kind"] == seq.kinds[part], (seed, part, c)
    assert np.mean(scores) >= 0.90, scores


def test_a_still_end_the_matching_drags_along_is_found_still_on_the_surfaces():
    """Noisy tube 9 (noise 0.1 % of the diagonal): a step cut an end of the still part off as a
    rigid cluster (348 of its 884 vertices; ARI 0.848, five clusters). The matching drags that
    end along (its tracked fit moves it by 2.7 x T_static), but on the frames' own surfaces no
    motion brings it 4 x closer than where it lies, so it is made static and merged into the
    still part (SurfaceKinds, docs/method.md, "Static over the sequence"; 0.920 measured)."""
    seq = synthetic.unconstrained_tube(frames=10, vertices=3000, seed=9, noise=0.001)
    result = meshseq.segment(seq.frames, match_options=MatchOptions(workers=2))
    ari, found = _scored(seq, result)
    assert len(result.final_clusters) == 4 and ari >= 0.90, (result.final_clusters, ari)
    assert [c["kind"] for c in found] == seq.kinds
    still = seq.kinds.index("static")
    held = np.mean(result.labels[0][seq.parts[0] == still] == found[still]["id"])
    assert held >= 0.9, held
    assert any(k["kind"] == "static" and k["read"] == "surfaces" for k in result.document["kinds_over_sequence"])


def test_a_part_that_moves_only_over_the_last_step_is_kept_apart_from_the_still_part():
    """Eight frames meshed on their own; the stretched part stretches only over the last step.
    Its motion composed from frame 0 is within what the steps' registration errors could make
    (ratio 0.66), and it was merged into the still part. On the frames' own surfaces it is seen
    moving, so it stays a cluster of its own, from step 6 (ARI 0.635 -> 0.679 measured)."""
    seq = synthetic.unconstrained_tube(frames=8, parts=6, vertices=2000, noise=0.0, stretch_start=6,
                                       rotate_start=2, bend_start=2, stretch_rate=0.0664, angle_step=0.124,
                                       relief=0.223, seed=103)
    assert seq.starts == [0, 6, 2, 2, 4, 6]
    result = meshseq.segment(seq.frames, match_options=MatchOptions(workers=2))
    _, found = _scored(seq, result)
    assert found[0]["kind"] == "static" and found[0]["first_frame"] == 0
    assert found[1]["id"] != found[0]["id"]
    assert found[1]["first_frame"] == 6


def test_a_tube_carried_along_as_a_whole_keeps_its_still_part_apart():
    """The generated tube (seed 0) carried along by 2.5 % of the diagonal a frame, as a captured
    object on the move: its still part is then a rigid cluster, and one stretch of it and the
    stretched part beside it fitted them better than their rigid motions, so the stretch merge
    joined them (ARI 0.65; unmoved 0.89). A stretch of the stretched part alone fits it far
    better, which the merge now asks (docs/method.md, "Slices of a slow stretch"): ARI 0.90, the still
    part and the stretched part apart, every start frame within one."""
    seq = synthetic.unconstrained_tube(frames=10, vertices=3000, seed=0)
    V0 = seq.frames[0][0]
    step = np.array([0.025 * float(np.linalg.norm(V0.max(0) - V0.min(0))), 0.0, 0.0])
    frames = [(V + k * step, F) for k, (V, F) in enumerate(seq.frames)]
    result = meshseq.segment(frames, match_options=MatchOptions(workers=2))
    ari = np.mean([meshseq.adjusted_rand_index(result.labels[k], seq.parts[k]) for k in range(len(frames))])
    majority = []
    for part, start in enumerate(seq.starts):
        ids, n = np.unique(result.labels[0][seq.parts[0] == part], return_counts=True)
        majority.append(int(ids[n.argmax()]))
        assert abs(result.cluster(majority[-1])["first_frame"] - start) <= 1, (part, result.cluster(majority[-1]))
    still, stretched = seq.kinds.index("static"), seq.kinds.index("stretched")
    assert majority[still] != majority[stretched]
    assert result.cluster(majority[still])["kind"] == "rigid"  # it moves with the whole
    assert ari >= 0.85, ari


def test_a_noisy_still_surface_registered_frame_by_frame_is_one_static_cluster():
    """A tube that never moves, every frame decimated on its own (1500-1800 vertices) with noise
    of 0.05 % of the diagonal, as a capture of a still object would be. Registered pair by
    pair, about one still vertex in twenty moves by more than T_static at a step, and the steps
    cut the surface into four rigid pieces that each move by about the error; over the sequence
    their tracked positions stay where they were (the rigid fit from frame 0 moves each by
    0.13-0.50 T_static RMS), so each is found static and the static pieces merge."""
    tube = synthetic.articulated_tube(frames=2, vertices=2000, seed=0)
    V0, F0 = tube.frames[0]
    diag = float(np.linalg.norm(V0.max(0) - V0.min(0)))
    rng = np.random.default_rng(1)
    frames = []
    for k in range(6):
        V, F, _ = _core.decimate(V0, F0, 1500 + 100 * (k % 4), k)
        frames.append((V + rng.normal(0.0, 0.0005 * diag, V.shape), F))
    result = meshseq.segment(frames, match_options=MatchOptions(workers=2))
    assert len(result.final_clusters) == 1
    assert result.cluster(int(result.final_clusters[0]))["kind"] == "static"
    assert all(len(np.unique(labels)) == 1 for labels in result.labels)
    found = [k for k in result.document["kinds_over_sequence"] if k["kind"] == "static"]
    assert found and all(0.0 <= k["ratio"] < 1.0 for k in found)


def test_unconstrained_sequence_with_cpd_labels_every_frame():
    seq = synthetic.unconstrained_tube(frames=4, vertices=1500, seed=1)
    result = meshseq.segment(seq.frames, match_options=MatchOptions(workers=2))
    assert result.document["matching"]["mode"] == "cpd"
    assert result.parameters["error"] == "average"
    final = set(result.final_clusters)
    for k, (V, _) in enumerate(seq.frames):
        assert len(result.labels[k]) == len(V)
        assert set(np.unique(result.labels[k])) <= final


def test_saved_matching_is_read_by_both_programs(tmp_path):
    from conftest import write_obj

    seq = synthetic.unconstrained_tube(frames=4, vertices=1200, seed=2)
    d = tmp_path / "seq"
    d.mkdir()
    for k, (V, F) in enumerate(seq.frames):
        write_obj(d / f"f{k}.obj", V, F)
    m = tmp_path / "match"
    proc = subprocess.run([sys.executable, "-m", "meshseq", "match", str(d), "-o", str(m), "--quiet",
                           "--workers", "1"], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    doc = json.loads((m / "matching.json").read_text())
    assert doc["frames"] == 4 and len(doc["pairs"]) == 3
    assert np.load(m / "pair_0000.map.npy").dtype == np.int32
    py = subprocess.run([sys.executable, "-m", "meshseq", "segment", "--matching", str(m), "-o",
                         str(tmp_path / "py"), "--quiet"], capture_output=True, text=True)
    cpp = subprocess.run(["meshseq-segment", "--matching", str(m), "-o", str(tmp_path / "cpp"), "--quiet"],
                         capture_output=True, text=True)
    assert py.returncode == 0 and cpp.returncode == 0, py.stderr + cpp.stderr
    a = json.loads((tmp_path / "py" / "segmentation.json").read_text())
    b = json.loads((tmp_path / "cpp" / "segmentation.json").read_text())
    assert a["final_clusters"] == b["final_clusters"] and a["vertex_counts"] == b["vertex_counts"]
    assert a["parameters"]["merge_limit"] == b["parameters"]["merge_limit"] == 1.0 and a["merges"] == b["merges"]
    labels = np.load(tmp_path / "py" / "labels.npz")
    from test_outputs import read_ply_cluster

    for k in range(4):
        assert np.array_equal(read_ply_cluster(tmp_path / "cpp" / "frames" / f"frame_{k:04d}.ply")["cluster"],
                              labels[f"frame_{k:04d}"])
    # With a stride both compose the saved pairs alike (kept frames 0, 2, 3), every frame labelled.
    for prog, out in (([sys.executable, "-m", "meshseq", "segment"], "py2"), (["meshseq-segment"], "cpp2")):
        proc = subprocess.run(prog + ["--matching", str(m), "-o", str(tmp_path / out), "--quiet", "--stride", "2"],
                              capture_output=True, text=True)
        assert proc.returncode == 0, proc.stderr
    a = json.loads((tmp_path / "py2" / "segmentation.json").read_text())
    b = json.loads((tmp_path / "cpp2" / "segmentation.json").read_text())
    assert a["parameters"]["stride"] == b["parameters"]["stride"] == 2
    assert a["final_clusters"] == b["final_clusters"]
    assert [c["first_frame"] for c in a["clusters"]] == [c["first_frame"] for c in b["clusters"]]
    labels = np.load(tmp_path / "py2" / "labels.npz")
    for k in range(4):
        assert np.array_equal(read_ply_cluster(tmp_path / "cpp2" / "frames" / f"frame_{k:04d}.ply")["cluster"],
                              labels[f"frame_{k:04d}"])


def test_broken_matching_is_refused(tmp_path):
    seq = synthetic.unconstrained_tube(frames=3, vertices=800, seed=3)
    m = tmp_path / "m"
    meshseq.segment(seq.frames, matching="cpd")  # sanity: works in memory
    store = MatchDir.create(str(m), [], [len(f[0]) for f in seq.frames], MatchOptions())
    store.close()  # no pair files
    with pytest.raises(meshseq.MeshError, match="pair_0000.displacement.npy: cannot read"):
        meshseq.segment(seq.frames, matching=str(m))
    proc = subprocess.run(["meshseq-segment", "--matching", str(m), "-o", str(tmp_path / "o")], capture_output=True,
                          text=True)
    assert proc.returncode == 1 and len(proc.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "o").exists()


def test_cli_reports_an_unregistrable_pair_in_one_line(tmp_path, surfaces):
    A, FA, B, FB, _ = surfaces
    S, FS = synthetic.tube_mesh(0.8, 0.8, 20, 30, relief=0.1)
    d = tmp_path / "seq"
    d.mkdir()
    for k, (V, F) in enumerate([(A, FA), (bend(B), FB), (S, FS)]):
        _core.write_ply(str(d / f"f{k}.ply"), V, F.astype(np.int32), np.zeros(len(V), np.int32),
                        np.zeros((len(V), 3), np.uint8))
    proc = subprocess.run([sys.executable, "-m", "meshseq", "segment", str(d), "-o", str(tmp_path / "o"), "--quiet",
                           "--workers", "1"], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("meshseq: warning: frames 1 -> 2 could not be registered")
    doc = json.loads((tmp_path / "o" / "segmentation.json").read_text())
    assert len(doc["matching"]["warnings"]) == 1


def test_a_registered_sequence_with_a_stride_labels_every_frame():
    """Stride 2: every pair is matched as without a stride, each step between kept frames sums
    its two pairs' displacements along the tracks, and every frame is labelled through the
    tracking, the frames between as well as the kept ones."""
    from meshseq.segmentation.stride import stride_frames

    seq = synthetic.unconstrained_tube(frames=13, vertices=2000, seed=0, stretch_rate=0.04,
                                       angle_step=np.radians(4.5))
    result = meshseq.segment(seq.frames, stride=2)
    assert result.parameters["stride"] == 2
    assert len(result.labels) == 13
    ari = [meshseq.adjusted_rand_index(result.labels[k], seq.parts[k]) for k in range(13)]
    assert np.mean(ari[0::2]) >= 0.85 and np.mean(ari[1::2]) >= 0.85
    for k, lab in enumerate(result.labels):
        assert len(lab) == len(seq.frames[k][0]) and np.isin(lab, result.final_clusters).all()
    kept = set(stride_frames(13, 2))
    assert all(c["first_frame"] in kept for c in result.clusters)
    assert len(result.document["matching"]["pairs"]) == 12  # every consecutive pair


def test_both_programs_derive_a_registered_sequence_s_stride_alike(tmp_path):
    """Without --stride, a registered sequence of 9 frames or more is segmented at every stride
    that leaves 4 steps, and the one whose clusters leave the fewest vertices off the frames' own
    surfaces (within 2 x) is kept (SurfaceMisfit): both programs read the same saved matching to
    the same stride, text and clusters. 17 frames: k = 2 and 4 are tried, side by side (worker
    processes in Python, threads in C++)."""
    from conftest import write_obj

    seq = synthetic.unconstrained_tube(frames=17, vertices=1000, seed=1)
    d = tmp_path / "seq"
    d.mkdir()
    paths = []
    for k, (V, F) in enumerate(seq.frames):
        paths.append(str(d / f"f{k}.obj"))
        write_obj(paths[-1], V, F)
    m = tmp_path / "m"
    match_sequence(FrameSource(paths), MatchOptions(workers=2), str(m))
    py = meshseq.segment(paths, matching=str(m))
    derived = py.parameters["derived"]["stride"]
    assert "k = 1: " in derived and "k = 2: " in derived and "k = 4: " in derived and "k = 8" not in derived
    assert derived.startswith(f"{py.parameters['stride']}: ")
    proc = subprocess.run(["meshseq-segment", *paths, "--matching", str(m), "-o",
                           str(tmp_path / "cpp"), "--quiet"], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    cpp = json.loads((tmp_path / "cpp" / "segmentation.json").read_text())
    assert cpp["parameters"]["stride"] == py.parameters["stride"]
    assert cpp["parameters"]["derived"]["stride"] == derived
    assert cpp["final_clusters"] == py.final_clusters


def test_the_matching_is_the_same_in_workers_and_in_this_process(tmp_path):
    """A sequence matched by two worker processes and in this process alone (workers=1): the same
    maps and displacements to the bit, as both register on one BLAS thread (on several, the sums
    round otherwise), and this process's BLAS threads as they were after."""
    seq = synthetic.unconstrained_tube(frames=4, vertices=600, seed=0)
    before = [n for _, n in matching_blas.blas_threads()]
    apart = match_sequence(FrameSource(seq.frames), MatchOptions(workers=2), str(tmp_path / "w2"))
    here = match_sequence(FrameSource(seq.frames), MatchOptions(workers=1), str(tmp_path / "w1"))
    assert [n for _, n in matching_blas.blas_threads()] == before
    for i in range(len(apart)):
        assert np.array_equal(apart.map(i), here.map(i)) and np.array_equal(apart.displacement(i), here.displacement(i))


def test_a_pair_matched_alone_is_the_pair_of_the_sequence(tmp_path):
    """match_pair called alone (the API, the pair benchmark) gives the first pair of a sequence
    matched by worker processes to the bit: both register on one BLAS thread, and this
    process's BLAS threads are as they were after."""
    seq = synthetic.unconstrained_tube(frames=3, vertices=600, seed=0)
    store = match_sequence(FrameSource(seq.frames), MatchOptions(workers=2), str(tmp_path / "m"))
    before = [n for _, n in matching_blas.blas_threads()]
    (V, F), (Vn, Fn) = seq.frames[0], seq.frames[1]
    alone = match_pair(V, F, Vn, Fn, MatchOptions())
    assert [n for _, n in matching_blas.blas_threads()] == before
    assert np.array_equal(alone.map, store.map(0)) and np.array_equal(alone.displacement, store.displacement(0))


def _segment_in_a_pool(which: str):
    """meshseq.segment of a small sequence that starts worker processes of its own: the matching of
    a registered one, or the stride's tries of a long dynamic one of small noisy steps."""
    if which == "registered":
        r = meshseq.segment(synthetic.unconstrained_tube(frames=4, vertices=600, seed=0).frames)
    else:
        r = meshseq.segment(synthetic.articulated_tube(seed=0, frames=120, vertices=1500, stretch_rate=0.004,
                                                       angle_step=np.radians(1.2), noise=0.0005).frames)
    return r.parameters["stride"], r.labels


def test_segment_runs_in_a_pool_worker():
    """In a multiprocessing.Pool's worker (a daemon, which may not start processes) the matching
    and the stride's tries run in that process instead, with the labels they give in workers."""
    import multiprocessing as mp

    with mp.get_context("fork").Pool(1) as pool:
        (r_stride, r_labels), (d_stride, d_labels) = pool.map(_segment_in_a_pool, ["registered", "dynamic"])
    here_stride, here_labels = _segment_in_a_pool("registered")
    assert r_stride == here_stride and all(np.array_equal(a, b) for a, b in zip(r_labels, here_labels))
    here_stride, here_labels = _segment_in_a_pool("dynamic")
    assert d_stride == here_stride > 1  # strides were tried
    assert all(np.array_equal(a, b) for a, b in zip(d_labels, here_labels))


def test_the_smoothed_pass_takes_the_sample_s_cpd(tmp_path, monkeypatch):
    """A noisy sequence is matched unsmoothed (to read its roughness), then smoothed: the smoothed
    pass takes CPD's result of the pairs already read instead of registering them again, as the
    smoothing changes the patches only. Taken or registered again, a pair's displacements and map
    are the same; over the sequence CPD runs once a pair, and once more a pair the prediction
    pass registers (pairs 1 .. 4 of 5)."""
    from meshseq.matching import pair as matching_pair

    noisy = synthetic.unconstrained_tube(frames=6, vertices=600, seed=0, noise=0.001)
    (V, F), (Vn, Fn) = noisy.frames[1], noisy.frames[2]
    options = MatchOptions(smoothing=8)
    m = match_pair(V, F, Vn, Fn, options)
    again = match_pair(V, F, Vn, Fn, options, cpd=m.cpd)
    assert np.array_equal(again.displacement, m.displacement) and np.array_equal(again.map, m.map)
    calls = []
    real = matching_pair.deformable_cpd
    monkeypatch.setattr(matching_pair, "deformable_cpd", lambda *a, **k: calls.append(1) or real(*a, **k))
    store = match_sequence(FrameSource(noisy.frames), MatchOptions(workers=1), str(tmp_path / "m"))
    assert store.doc["smoothing"]["iterations"] > 0
    assert not any(p["failed"] for p in store.doc["pairs"])  # so no retry registers again
    assert len(calls) == 5 + 4


def test_the_smoothing_is_decided_on_a_sample_of_the_pairs(tmp_path, monkeypatch):
    """A 16-frame noisy tube (15 pairs): ROUGHNESS_PAIRS of its pairs, spread evenly, are read
    unsmoothed, and their median asks for the same smoothing as all 15 would; every pair is
    then matched through it, in pair order, with every frame's vertex count, and the sampled
    pairs keep the roughness they were read at. Clean, the other pairs are matched unsmoothed
    as the sample was, each with its own roughness."""
    assert spread_pairs(15, 12) == [0, 1, 3, 4, 5, 6, 8, 9, 10, 11, 13, 14] and spread_pairs(9, 12) == list(range(9))
    noisy = synthetic.unconstrained_tube(frames=16, vertices=600, seed=0, noise=0.001)
    store = match_sequence(FrameSource(noisy.frames), MatchOptions(workers=2), str(tmp_path / "sample"))
    smoothing = store.doc["smoothing"]
    assert smoothing["pairs_read"] == matching_sequence.ROUGHNESS_PAIRS < 15 and smoothing["iterations"] > 0
    assert [p["pair"] for p in store.doc["pairs"]] == list(range(15))
    assert store.doc["vertex_counts"] == [len(V) for V, _ in noisy.frames]
    read = [p["pair"] for p in store.doc["pairs"] if p["roughness"] is not None]
    assert read == spread_pairs(15, matching_sequence.ROUGHNESS_PAIRS)
    assert all(p["smoothing"] == smoothing["iterations"] for p in store.doc["pairs"])
    monkeypatch.setattr(matching_sequence, "ROUGHNESS_PAIRS", 100)
    every = match_sequence(FrameSource(noisy.frames), MatchOptions(workers=2), str(tmp_path / "every"))
    assert every.doc["smoothing"]["pairs_read"] == 15
    assert every.doc["smoothing"]["iterations"] == smoothing["iterations"]
    monkeypatch.undo()
    clean = synthetic.unconstrained_tube(frames=16, vertices=600, seed=0)
    store = match_sequence(FrameSource(clean.frames), MatchOptions(workers=2), str(tmp_path / "clean"))
    assert store.doc["smoothing"]["iterations"] == 0 and store.doc["smoothing"]["pairs_read"] == 12
    assert all(p["roughness"] is not None and p["smoothing"] == 0 for p in store.doc["pairs"])
    assert [p["pair"] for p in store.doc["pairs"]] == list(range(15))
