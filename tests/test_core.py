"""The C++ core through its bindings: Horn fits, I/O order, adjusted Rand index."""

import os

import meshseq
import numpy as np
import pytest
from meshseq import _core


def random_rotation(rng):
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    w, x, y, z = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def test_fit_rigid_recovers_transform():
    rng = np.random.default_rng(0)
    X = rng.normal(size=(30, 3))
    R, t = random_rotation(rng), rng.normal(size=3) * 5
    m = _core.fit_rigid(X, X @ R.T + t)
    assert np.abs(m["rotation"] - R).max() < 1e-9
    assert np.abs(m["translation"] - t).max() < 1e-9


def test_fit_rigid_degenerate_is_finite():
    for X in (np.zeros((1, 3)), np.array([[0, 0, 0], [1, 0, 0.0]]), np.outer(np.arange(5.0), [1, 2, 3])):
        m = _core.fit_rigid(X, X + 1)
        assert np.isfinite(m["rotation"]).all()
        assert np.allclose(m["rotation"] @ m["rotation"].T, np.eye(3))
        assert np.allclose(X @ m["rotation"].T + m["translation"], X + 1)


def test_adjusted_rand_index():
    a = np.array([0, 0, 1, 1, 2, 2])
    assert meshseq.adjusted_rand_index(a, a + 5) == 1.0
    assert meshseq.adjusted_rand_index(a, [0, 1, 0, 1, 0, 1]) < 0.1


def test_inputs_in_natural_order(tmp_path, clean_sequence):
    from conftest import write_obj

    V, F = clean_sequence.frames[0]
    for k in (10, 2, 1):
        write_obj(tmp_path / f"f{k}.obj", V, F)
    files = _core.expand_inputs([str(tmp_path)])
    assert [f.rsplit("/", 1)[1] for f in files] == ["f1.obj", "f2.obj", "f10.obj"]
    files = _core.expand_inputs([str(tmp_path / "f*.obj")])
    assert len(files) == 3


def test_frames_are_parsed_once_then_read_from_their_copies(tmp_path, clean_sequence):
    from conftest import write_obj
    from meshseq.io.frames import FrameSource

    for k, (V, F) in enumerate(clean_sequence.frames[:3]):
        write_obj(tmp_path / f"f{k}.obj", V, F)
    V0, F0 = clean_sequence.frames[0]
    one = V0.nbytes + F0.astype(np.int32).nbytes  # raw binary copies
    src = FrameSource(str(tmp_path), budget=one)  # room for one copy
    a = src.mesh(0)
    b = src.mesh(1)
    assert src.copied_bytes == one  # the second did not fit
    (tmp_path / "f0.obj").write_text("garbage\n")  # frame 0 now comes from its copy ...
    (tmp_path / "f1.obj").write_text("garbage\n")  # ... frame 1 is parsed again
    again = src.mesh(0)
    assert np.array_equal(again[0], a[0]) and np.array_equal(again[1], a[1])
    assert np.array_equal(src.vertices(0), a[0])
    assert np.allclose(b[0], clean_sequence.frames[1][0], atol=1e-5)
    with pytest.raises(meshseq.MeshError, match="f1.obj"):
        src.mesh(1)
    folder = src._folder.name
    del src
    import gc

    gc.collect()
    assert not os.path.exists(folder)  # the copies go with the source


def test_a_copy_gone_short_is_parsed_again(tmp_path, clean_sequence):
    """A frame copy cut short (a disk that filled up) is not read as a frame: the file is parsed
    again, and frame k's vertices read alone are its mesh's."""
    from conftest import write_obj
    from meshseq.io.frames import FrameSource

    V0, F0 = clean_sequence.frames[0]
    write_obj(tmp_path / "f0.obj", V0, F0)
    src = FrameSource([str(tmp_path / "f0.obj")])
    V, F = src.mesh(0)
    path = src._copies[0][0]
    with open(path, "r+b") as f:
        f.truncate(os.path.getsize(path) - 24)
    assert np.array_equal(src.vertices(0), V)
    assert np.array_equal(src.mesh(0)[1], F)
