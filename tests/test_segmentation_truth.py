"""Segmentation of generated sequences against their ground truth."""

import meshseq
import numpy as np
import pytest
from conftest import NOISY, majority_cluster
from meshseq import synthetic


def assert_exact(seq) -> None:
    """A clean dynamic sequence against its truth: ARI >= 0.95, every part's cluster of its kind
    and from its start frame."""
    result = meshseq.segment(seq.frames)
    assert meshseq.adjusted_rand_index(result.labels[0], seq.parts) >= 0.95
    for part, (kind, start) in enumerate(zip(seq.kinds, seq.starts)):
        c = majority_cluster(result, seq, part)
        assert c["kind"] == kind, f"part {part}"
        assert c["first_frame"] == start, f"part {part}: start frame"


def test_clean_sequence_matches_truth(clean_sequence):
    assert_exact(clean_sequence)


def test_noisy_sequences_agree_with_truth():
    """Noise of 0.1 % of the diagonal, four draws: every ARI >= 0.90."""
    scores = []
    for seed in range(4):
        seq = synthetic.articulated_tube(frames=12, vertices=4000, seed=seed, **NOISY)
        result = meshseq.segment(seq.frames)
        scores.append(meshseq.adjusted_rand_index(result.labels[0], seq.parts))
    assert min(scores) >= 0.90, scores


@pytest.mark.parametrize("noisy", [False, True])
def test_kinds_never_confused(noisy):
    """A translating or rotating part is never stretched; the stretched part is; the still part is static."""
    seq = synthetic.articulated_tube(frames=12, parts=5, vertices=5000, seed=3, **(NOISY if noisy else {}))
    result = meshseq.segment(seq.frames)
    labels = result.labels[0]
    for part, kind in enumerate(seq.kinds):
        ids, counts = np.unique(labels[seq.parts == part], return_counts=True)
        main = result.cluster(int(ids[counts.argmax()]))["kind"]
        if kind == "rigid":
            stretched = sum(n for i, n in zip(ids, counts) if result.cluster(int(i))["kind"] == "stretched")
            assert main != "stretched", f"part {part} (rigid) labelled stretched"
            assert stretched <= 0.05 * counts.sum(), f"part {part}: {stretched} vertices in stretched clusters"
        assert main == kind, f"part {part}: {main} instead of {kind}"


def test_start_frames_follow_the_generator():
    seq = synthetic.articulated_tube(frames=14, parts=5, vertices=5000, stretch_start=3, rotate_start=5,
                                     bend_start=7)
    assert seq.starts == [0, 3, 3, 7, 9]
    result = meshseq.segment(seq.frames)
    for part, start in enumerate(seq.starts):
        assert majority_cluster(result, seq, part)["first_frame"] == start, f"part {part}"


def test_parts_that_bend_before_the_stretch_starts_keep_the_still_part_static_from_frame_0():
    """The far parts bend from step 5, the stretched part and its neighbour start at step 7: the
    steps left the moving side with the cluster of frame 0 and cut the still part off a step
    late. Every start frame is exact, the still part's 0 (it was 7, the stretched part's 0)."""
    seq = synthetic.articulated_tube(frames=12, parts=6, vertices=2000, stretch_start=7, rotate_start=8,
                                     bend_start=5, stretch_rate=0.05, angle_step=np.radians(10.6), relief=0.14,
                                     seed=531)
    assert seq.starts == [0, 7, 7, 5, 7, 9]
    assert_exact(seq)


def test_the_still_side_of_a_split_stretched_cluster_is_static():
    """The stretched part starts at step 6 of 8, inside the still cluster of frame 0, which the
    steps then call stretched; the whole-sequence split cuts it off, and the side left, the
    still part, kept the stretched kind. It is static now, every other part of its kind."""
    seq = synthetic.articulated_tube(frames=8, parts=6, vertices=2000, stretch_start=6, rotate_start=2,
                                     bend_start=2, stretch_rate=0.0664, angle_step=0.124, relief=0.223, seed=103)
    assert_exact(seq)


def test_a_stretch_over_the_last_steps_is_not_merged_into_the_still_part():
    """Noise of 0.1 %, 8 frames: the stretched part stretches over the last two steps only. Its
    motion composed from frame 0 is diluted by the six steps before, when neither it nor the still
    part moved (ratio 0.63), and it was merged into the still part; over its own steps it parts by
    more than the noise could make, and it stays a cluster of its own, from step 6."""
    seq = synthetic.articulated_tube(frames=8, parts=5, vertices=2000, noise=0.001, stretch_start=6,
                                     rotate_start=3, bend_start=3, stretch_rate=0.0743, angle_step=0.126,
                                     relief=0.224, seed=335)
    assert seq.starts == [0, 6, 3, 3, 5]
    result = meshseq.segment(seq.frames)
    still, stretched = majority_cluster(result, seq, 0), majority_cluster(result, seq, 1)
    assert still["kind"] == "static" and still["first_frame"] == 0
    assert stretched["id"] != still["id"]
    assert stretched["first_frame"] == 6
    assert not any(m["into"] == still["id"] for m in result.document["merges"])


def test_the_slices_a_split_cuts_from_a_slow_stretch_are_joined_as_a_stretch():
    """Noise of 0.1 %, 8 frames: the stretched part stretches from step 3, by less than T_transf a
    step, so its far end is a rigid cluster; the whole-sequence splits cut it into three rigid
    slices (steps 3, 4 and 5), which the stretch merges before the splits never saw. After the
    splits they are joined as one stretched cluster: every part of its kind and from its frame."""
    seq = synthetic.articulated_tube(frames=8, parts=6, vertices=2000, noise=0.001, stretch_start=3,
                                     rotate_start=1, bend_start=2, stretch_rate=0.0603, angle_step=0.151,
                                     relief=0.143, seed=723)
    assert seq.starts == [0, 3, 1, 2, 4, 6]
    result = meshseq.segment(seq.frames)
    assert result.document["splits"]
    assert meshseq.adjusted_rand_index(result.labels[0], seq.parts) >= 0.90
    for part, (kind, start) in enumerate(zip(seq.kinds, seq.starts)):
        c = majority_cluster(result, seq, part)
        assert c["kind"] == kind, f"part {part}"
        assert c["first_frame"] == start, f"part {part}: start frame"


def test_a_part_cut_from_a_cluster_merged_later_is_dated_from_its_own_start():
    """Six parts under noise of 0.05 %: part 2 starts turning at step 2 with the parts beyond it,
    inside a cluster that also holds a slice of the stretched part; it is cut off at step 4, and
    that cluster is merged into the stretched one over the sequence. Dated against the cluster
    its parent went into, part 2 starts at 2 (it was dated 4), as every other part at its own."""
    seq = synthetic.articulated_tube(frames=20, parts=6, vertices=4000, noise=0.0005, seed=0)
    result = meshseq.segment(seq.frames)
    for part, start in enumerate(seq.starts):
        assert abs(majority_cluster(result, seq, part)["first_frame"] - start) <= 1, f"part {part}"
    assert majority_cluster(result, seq, 2)["first_frame"] == 2


def test_the_side_of_a_sequence_split_that_goes_on_keeps_the_cluster():
    """Five parts under noise of 0.1 %: the last two move as one from step 6 and the steps never
    part them; the whole-sequence split cuts part 3 off their cluster at step 8, when part 4
    starts turning on its own. Part 3 goes on with the motion the two shared, so it keeps the
    cluster and its step 6, and part 4 is the new cluster of step 8 (they were swapped)."""
    seq = synthetic.articulated_tube(frames=12, parts=5, vertices=4000, noise=0.001, seed=1)
    result = meshseq.segment(seq.frames)
    assert result.document["splits"]
    # A split the relaxation after it took back is reported undone; this one holds.
    for s in result.document["splits"]:
        assert not s["undone"] and s["piece"] in result.final_clusters, s
    for part, start in enumerate(seq.starts):
        assert majority_cluster(result, seq, part)["first_frame"] == start, f"part {part}"


def test_rigid_motion_is_reported(clean_sequence):
    """The recorded per-step rotation of the bending part is the generator's 9 degrees."""
    seq = clean_sequence
    result = meshseq.segment(seq.frames)
    c = majority_cluster(result, seq, 3)
    step = next(m for m in c["motions"] if m["frame"] == 8)
    R = np.array(step["rotation"])
    angle = np.degrees(np.arccos(np.clip((np.trace(R) - 1) / 2, -1, 1)))
    # part 3 turns 9 degrees a frame about y on top of part 2's 9 degrees about z
    assert 9.0 < angle < 18.0
    assert np.allclose(R @ R.T, np.eye(3), atol=1e-9)


def test_labels_are_connected_clusters(clean_sequence):
    import scipy.sparse as sp
    from scipy.sparse.csgraph import connected_components

    seq = clean_sequence
    result = meshseq.segment(seq.frames)
    V, F = seq.frames[0]
    labels = result.labels[0]
    for cid in np.unique(labels):
        sel = np.nonzero(labels == cid)[0]
        keep = np.isin(F, sel).all(axis=1)
        idx = {v: k for k, v in enumerate(sel)}
        f = np.vectorize(idx.get)(F[keep]) if keep.any() else np.zeros((0, 3), int)
        A = sp.coo_matrix((np.ones(3 * len(f)), (f.ravel(), np.roll(f, 1, axis=1).ravel())),
                          shape=(len(sel), len(sel)))
        assert connected_components(A, directed=False)[0] == 1, f"cluster {cid} is not connected"


def test_sequence_relaxation_moves_noisy_boundaries_to_the_truth():
    """Boundaries relaxed over the whole sequence agree better with the truth than per-step ones."""
    seq = synthetic.articulated_tube(frames=12, vertices=4000, seed=0, **NOISY)
    per_step = meshseq.segment(seq.frames, relax_rounds=0)
    relaxed = meshseq.segment(seq.frames)
    assert relaxed.parameters["relax_rounds"] == 2 and relaxed.parameters["derived"]["relax_rounds"]
    a = meshseq.adjusted_rand_index(per_step.labels[0], seq.parts)
    b = meshseq.adjusted_rand_index(relaxed.labels[0], seq.parts)
    assert b > a and b >= 0.98, (a, b)
    sizes = {c["id"]: c["size"] for c in relaxed.clusters if c["final"]}
    ids, counts = np.unique(relaxed.labels[0], return_counts=True)
    assert sizes == dict(zip(ids.tolist(), counts.tolist()))


def test_slow_stretch_under_noise_is_found_over_the_sequence():
    """A stretch of 8 % a frame under noise of 0.1 % of the diagonal: over one step the part looks
    static near its joint and moves with its neighbour at the far end, so the steps leave it
    rigid; over the sequence the stretch explains it (SequenceKinds)."""
    seq = synthetic.articulated_tube(frames=12, parts=5, vertices=4000, noise=0.001, seed=0)
    result = meshseq.segment(seq.frames)
    c = majority_cluster(result, seq, 1)
    assert c["kind"] == "stretched"
    # Found stretched over the sequence: the part's cluster, and any piece of it the steps left
    # static and SequenceStatic took back, which then merged into it.
    changed = [k["cluster"] for k in result.document["kinds_over_sequence"]]
    assert c["id"] in changed
    merged = {m["cluster"] for m in result.document["merges"] if m["into"] == c["id"]}
    assert set(changed) - {c["id"]} <= merged
    # The steps of every frame (a stride of 2 lets the steps see the stretch themselves).
    steps_only = meshseq.segment(seq.frames, relax_rounds=0, merge_limit=0, splits=0, stride=1)
    assert majority_cluster(steps_only, seq, 1)["kind"] == "rigid"
    for part in (2, 3, 4):
        assert majority_cluster(result, seq, part)["kind"] == "rigid"


def test_a_part_too_slow_for_the_noise_at_every_step_is_taken_out_of_the_still_cluster():
    """Noise of 0.2 % of the diagonal: the stretched part moves by less than T_static at most
    steps, so the steps leave most of it inside the still part's static cluster, and the frame-0
    ARI was 0.54. From frame 0 its vertices pass T_static, which no still vertex does in the whole
    sequence (SequenceStatic, dynamic meshes): it is cut off and found stretched."""
    seq = synthetic.articulated_tube(frames=12, parts=4, vertices=4000, noise=0.002, seed=2)
    result = meshseq.segment(seq.frames)
    moved = result.document["moved_apart"]
    assert moved and all(m["size"] >= result.parameters["min_cluster_vertices"] for m in moved)
    assert meshseq.adjusted_rand_index(result.labels[0], seq.parts) >= 0.95
    assert majority_cluster(result, seq, 0)["kind"] == "static"
    assert majority_cluster(result, seq, 1)["kind"] == "stretched"


def test_a_slow_part_inside_a_still_part_carried_along_is_taken_out_of_it():
    """The same kind of tube (seed 0) carried along by 2.5 % of the diagonal a frame: its still
    part is then the rigid root, with the stretched part inside it, and there was no static
    cluster to search (ARI 0.615). Against the root's own rigid motion the stretched part's
    vertices pass T_static (SequenceStatic on rigid roots where T_transf = T_static): it is cut
    off and found stretched."""
    seq = synthetic.articulated_tube(frames=12, parts=4, vertices=4000, noise=0.002, seed=0)
    V0 = seq.frames[0][0]
    step = np.array([0.025 * float(np.linalg.norm(V0.max(0) - V0.min(0))), 0.0, 0.0])
    result = meshseq.segment([(V + k * step, F) for k, (V, F) in enumerate(seq.frames)])
    assert result.parameters["t_transf"] == result.parameters["t_static"]
    moved = result.document["moved_apart"]
    root = majority_cluster(result, seq, 0)
    assert root["kind"] == "rigid" and root["parent"] is None
    assert any(m["parent"] == root["id"] for m in moved)
    assert meshseq.adjusted_rand_index(result.labels[0], seq.parts) >= 0.95
    assert majority_cluster(result, seq, 1)["kind"] == "stretched"


def test_late_joint_under_noise_is_cut_by_the_noise_test():
    """The last joint of a noisy 5-part tube bends for the last three steps only: the steps miss
    it, and the cut gains less than the weakest boundary weighs, but it leaves both sides rigid
    up to the noise (PartSplit's noise test, with the noise the thresholds measured)."""
    seq = synthetic.articulated_tube(frames=12, parts=5, vertices=4000, noise=0.001, seed=1)
    result = meshseq.segment(seq.frames)
    assert meshseq.adjusted_rand_index(result.labels[0], seq.parts) >= 0.95
    assert any(s["within_noise"] for s in result.document["splits"])
    # The same with the thresholds given by hand: the noise is still measured.
    given = meshseq.segment(seq.frames, t_static=result.parameters["t_static"],
                            t_transf=result.parameters["t_transf"], absolute=True)
    assert given.final_clusters == result.final_clusters


# A long sequence of small noisy steps: 120 frames whose parts stretch by 0.4 % and turn by
# 1.2 degrees a frame, with noise of 0.05 % of the diagonal; per step most of the motion is
# under the thresholds the noise sets.
SLOW = dict(frames=120, vertices=3000, stretch_rate=0.004, angle_step=np.radians(1.2), noise=0.0005)


def test_a_long_sequence_of_small_noisy_steps_is_segmented_on_longer_steps():
    from meshseq.segmentation.stride import stride_frames

    seq = synthetic.articulated_tube(seed=0, **SLOW)
    every = meshseq.segment(seq.frames, stride=1)
    assert meshseq.adjusted_rand_index(every.labels[0], seq.parts) < 0.9  # the steps miss parts
    result = meshseq.segment(seq.frames)
    k = result.parameters["stride"]
    assert k > 1
    assert result.parameters["derived"]["stride"].startswith(f"{k}: ")
    assert meshseq.adjusted_rand_index(result.labels[0], seq.parts) >= 0.95
    for part, kind in enumerate(seq.kinds):
        assert majority_cluster(result, seq, part)["kind"] == kind, f"part {part}"
    # Labels for every frame; steps given as the input frames they start at.
    assert len(result.labels) == len(seq.frames)
    kept = set(stride_frames(len(seq.frames), k))
    for c in result.clusters:
        assert c["first_frame"] in kept and c["last_frame"] in kept
        assert all(m["frame"] in kept for m in c["motions"])


def test_the_stride_tries_in_workers_give_what_they_give_one_after_the_other():
    """tries() runs the segmentations of the strides in forked worker processes: for every k the
    same labels and document as run in this process, and the try of k = 1 is the one given."""
    from meshseq.segmentation.stride import tries

    seq = synthetic.articulated_tube(seed=1, frames=17, vertices=800, noise=0.001)

    def run(k):
        return meshseq.segment(seq.frames, stride=k)

    first = run(1)
    runs = tries(run, [1, 2, 4], first)
    assert sorted(runs) == [1, 2, 4] and runs[1] is first
    for k in (2, 4):
        alone = run(k)
        assert runs[k].parameters["stride"] == k
        assert runs[k].document == alone.document
        assert all(np.array_equal(a, b) for a, b in zip(runs[k].labels, alone.labels))
        assert runs[k].frames is first.frames


def test_sequences_whose_steps_see_their_motion_keep_every_frame(clean_sequence):
    """The clean tube (every part moves by far more than T_static at a step) and the noisy
    ones of the tests above keep stride 1."""
    assert meshseq.segment(clean_sequence.frames).parameters["stride"] == 1
    seq = synthetic.articulated_tube(frames=12, vertices=4000, seed=0, **NOISY)
    assert meshseq.segment(seq.frames).parameters["stride"] == 1


def test_a_sequence_saved_unwelded_is_segmented_as_welded(clean_sequence):
    """Every triangle with its own three vertices (as STL saves a mesh): the adjacency takes
    vertices at one position as one, so the surface stays connected (it was 11 clusters, ARI
    0.62, and 50 times slower)."""
    seq = clean_sequence
    F = seq.frames[0][1]
    corners = F.ravel()
    frames = [(V[corners], np.arange(len(corners)).reshape(-1, 3)) for V, _ in seq.frames]
    welded = meshseq.segment(seq.frames)
    unwelded = meshseq.segment(frames)
    assert len(unwelded.final_clusters) == len(welded.final_clusters)
    assert meshseq.adjusted_rand_index(unwelded.labels[0], welded.labels[0][corners]) == 1.0
    assert sorted(c["first_frame"] for c in unwelded.clusters) == sorted(c["first_frame"] for c in welded.clusters)


def test_a_small_separate_part_that_turns_on_its_own_is_a_cluster_of_its_own(clean_sequence):
    """Beside the tube, a separate short tube of 34 vertices (0.8 %, under min_cluster) that turns
    about its own centre from frame 6 (the step from frame 5). Before, it joined the cluster
    whose motion mapped it best, whatever the residual, and spoiled that cluster's fit."""
    seq = clean_sequence
    V0 = seq.frames[0][0]
    B, BF = synthetic.tube_mesh(0.15, 0.05, 3, 8)
    B = B + V0.max(0) + np.array([0.1, 0.0, 0.0]) - B.min(0)
    c = B.mean(0)
    frames = []
    for f, (V, F) in enumerate(seq.frames):
        t = 0.15 * max(0, f - 5)
        R = np.array([[np.cos(t), -np.sin(t), 0.0], [np.sin(t), np.cos(t), 0.0], [0.0, 0.0, 1.0]])
        frames.append((np.vstack([V, (B - c) @ R.T + c]), np.vstack([F, BF + len(V)])))
    result = meshseq.segment(frames)
    labels = result.labels[0]
    n = len(V0)
    assert meshseq.adjusted_rand_index(labels[:n], seq.parts) >= 0.99
    for part, (kind, start) in enumerate(zip(seq.kinds, seq.starts)):
        ids, counts = np.unique(labels[:n][seq.parts == part], return_counts=True)
        cl = result.cluster(int(ids[counts.argmax()]))
        assert (cl["kind"], cl["first_frame"]) == (kind, start), f"part {part}"
    assert len(np.unique(labels[n:])) == 1 and labels[n] not in labels[:n]
    assert result.cluster(int(labels[n]))["kind"] == "rigid"
    assert result.cluster(int(labels[n]))["first_frame"] == 5
