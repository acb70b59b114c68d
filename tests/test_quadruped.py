"""The galloping quadruped: a branching surface whose parts swing back and forth."""

import meshseq
import numpy as np
import pytest
from conftest import majority_cluster
from meshseq import synthetic
from meshseq.synthetic.isosurface import isosurface


def edge_counts(F):
    E = np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), 1)
    return np.unique(E, axis=0, return_counts=True)


def assert_every_part_of_its_kind_and_start(result, seq):
    """The cluster holding most of each part is of the part's kind and starts within one step."""
    for part, (kind, start) in enumerate(zip(seq.kinds, seq.starts)):
        c = majority_cluster(result, seq, part)
        name = synthetic.PART_NAMES[part]
        assert c["kind"] == kind, name
        assert abs(c["first_frame"] - start) <= 1, f"{name}: first frame {c['first_frame']}, truth {start}"


def test_isosurface_of_a_sphere_is_closed_and_faces_out():
    V, F = isosurface(lambda p: np.linalg.norm(p, axis=1) - 1.0, [-1.2] * 3, [1.2] * 3, 30)
    edges, counts = edge_counts(F)
    assert np.all(counts == 2)                                    # closed, manifold
    assert len(V) - len(edges) + len(F) == 2                      # a sphere's Euler characteristic
    assert np.allclose(np.linalg.norm(V, axis=1), 1.0, atol=0.01)
    volume = np.einsum("ij,ij->i", V[F[:, 0]], np.cross(V[F[:, 1]], V[F[:, 2]])).sum() / 6
    assert volume == pytest.approx(4 / 3 * np.pi, rel=0.01)       # positive: faces point out


def test_quadruped_truth():
    seq = synthetic.quadruped(frames=12, vertices=4000, seed=2)
    V, F = seq.frames[0]
    _, counts = edge_counts(F)
    assert np.all(counts == 2)
    assert len(V) - len(counts) + len(F) == 2                     # one closed surface, genus 0
    assert sorted(np.unique(seq.parts)) == list(range(len(synthetic.PART_NAMES)))
    assert seq.kinds[0] == "static" and seq.starts[0] == 0
    assert seq.kinds[synthetic.PART_NAMES.index("tail")] == "stretched"
    assert all(1 <= s <= 6 for s in seq.starts[1:])
    assert all(np.array_equal(f[1], F) for f in seq.frames)       # a dynamic mesh
    body = seq.parts == 0
    assert np.allclose(seq.frames[-1][0][body], V[body])          # the body never moves


@pytest.mark.parametrize("seed", [1, 3, 6])
def test_swinging_legs_are_cut_and_dated_under_noise(seed):
    """Noise of 0.1 % of the diagonal. On these gallops the steps had kept the older cluster on
    a lower leg and dated its upper leg from the knee's start, or stopped dating a part back at
    a pause of its swing (docs/method.md, "First steps over the sequence")."""
    seq = synthetic.quadruped(noise=0.001, seed=seed)
    result = meshseq.segment(seq.frames)
    assert meshseq.adjusted_rand_index(result.labels[0], seq.parts) >= 0.99
    assert_every_part_of_its_kind_and_start(result, seq)


@pytest.mark.parametrize("seed", [3, 11])
def test_a_lower_leg_that_starts_late_is_cut_on_a_clean_gallop(seed):
    """Its knee starts at step 8 of 15: per step its leg stays within T_transf, and over the
    sequence the split pays by the noise test, whose budget a clean sequence takes from
    T_static's floor (docs/method.md, "Clean, the same test")."""
    seq = synthetic.quadruped(seed=seed)
    result = meshseq.segment(seq.frames)
    assert len(result.final_clusters) == len(synthetic.PART_NAMES)
    assert meshseq.adjusted_rand_index(result.labels[0], seq.parts) >= 0.999


def test_a_carried_gallop_keeps_its_first_cluster_on_the_body():
    """The whole figure moves forward 2.5 % of its body length a frame. When a leg is cut off
    the first cluster at step 5, the body is the piece that goes on with the carry: the spread
    (E_T difference) had read the leg, off by a near-uniform offset, as explained as well, and
    the body was dated 5 (docs/method.md, "Refinement")."""
    seq = synthetic.quadruped(seed=3, carry=0.025)
    result = meshseq.segment(seq.frames)
    assert meshseq.adjusted_rand_index(result.labels[0], seq.parts) >= 0.999
    assert_every_part_of_its_kind_and_start(result, seq)
