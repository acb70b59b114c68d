"""Shared fixtures: generated sequences (no test reads ../shared)."""

import numpy as np
import pytest
from meshseq import synthetic


@pytest.fixture(scope="session")
def clean_sequence():
    return synthetic.articulated_tube(frames=12, vertices=4000)


# With noise of 0.1 % of the diagonal (sigma per coordinate) the tolerance derived from the
# data is about 1 % of the diagonal, so the generated motions per frame must be larger than
# that to be seen at all: a 15 % stretch and 15 degree turns per frame.
NOISY = dict(noise=0.001, stretch_rate=0.15, angle_step=np.radians(15.0))


def majority_cluster(result, seq, part):
    """The cluster (its dict) holding most of the part's vertices at frame 0."""
    ids, counts = np.unique(result.labels[0][seq.parts == part], return_counts=True)
    return result.cluster(int(ids[counts.argmax()]))


def write_obj(path, V, F):
    with open(path, "w") as f:
        for v in V:
            f.write(f"v {v[0]:.9g} {v[1]:.9g} {v[2]:.9g}\n")
        for t in np.asarray(F) + 1:
            f.write(f"f {t[0]} {t[1]} {t[2]}\n")
    return str(path)


@pytest.fixture
def obj_sequence(tmp_path, clean_sequence):
    """The clean sequence written as OBJ files frame_0.obj ... in tmp_path/seq."""
    d = tmp_path / "seq"
    d.mkdir()
    for k, (V, F) in enumerate(clean_sequence.frames[:6]):
        write_obj(d / f"frame_{k}.obj", V, F)
    return d
