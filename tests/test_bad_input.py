"""Bad input and output: one line naming the file, non-zero exit, nothing half-written."""

import os
import subprocess
import sys

import numpy as np
import pytest
from conftest import write_obj


def run(*args):
    return subprocess.run([sys.executable, "-m", "meshseq", "segment", *map(str, args)], capture_output=True, text=True)


def run_cpp(*args):
    return subprocess.run(["meshseq-segment", *map(str, args)], capture_output=True, text=True)


def assert_refused(proc, name, out):
    assert proc.returncode == 1, proc.stderr
    lines = [line for line in proc.stderr.splitlines() if line.strip()]
    assert len(lines) == 1, proc.stderr
    assert name in lines[0], lines[0]
    assert not os.path.exists(out) or not os.listdir(out)
    leftovers = [p for p in os.listdir(os.path.dirname(out)) if ".meshseq-" in p]
    assert not leftovers


@pytest.fixture
def good(tmp_path, clean_sequence):
    V, F = clean_sequence.frames[0]
    return write_obj(tmp_path / "good0.obj", V, F), write_obj(tmp_path / "good1.obj", *clean_sequence.frames[1])


def bad_cases(tmp_path, clean_sequence):
    V, F = clean_sequence.frames[0]
    cases = {}
    cases["missing"] = str(tmp_path / "missing.obj")
    p = tmp_path / "broken.obj"
    p.write_text("v 0 0 0\nv 1 0 zz\n")
    cases["broken"] = str(p)
    p = tmp_path / "empty.off"
    p.write_text("OFF\n0 0 0\n")
    cases["empty"] = str(p)
    Vn = V.copy()
    Vn[5, 1] = np.nan
    cases["nan"] = write_obj(tmp_path / "nan.obj", Vn, F)
    Fb = F.copy()
    Fb[3, 2] = len(V) + 10
    cases["range"] = write_obj(tmp_path / "range.obj", V, Fb)
    cases["fewer"] = write_obj(tmp_path / "fewer.obj", V[:-2], F[np.all(F < len(V) - 2, axis=1)])
    return cases


@pytest.mark.parametrize("case,runner", [(case, runner) for case in ("missing", "broken", "empty", "nan", "range")
                                         for runner in (run, run_cpp)] + [("fewer", run_cpp)])
def test_bad_frame_is_refused(tmp_path, clean_sequence, good, case, runner):
    """'fewer' (a frame with another vertex count) is an unconstrained sequence for Python; the
    C++ executable needs a saved matching for it and says so."""
    bad = bad_cases(tmp_path, clean_sequence)[case]
    out = str(tmp_path / "out")
    proc = runner(good[0], bad, "-o", out, "--quiet")
    assert_refused(proc, os.path.basename(bad), out)


@pytest.mark.parametrize("runner", [run, run_cpp])
def test_single_frame_is_refused(tmp_path, good, runner):
    out = str(tmp_path / "out")
    assert_refused(runner(good[0], "-o", out, "--quiet"), os.path.basename(good[0]), out)


@pytest.mark.parametrize("runner", [run, run_cpp])
def test_unwritable_output_is_refused(tmp_path, good, runner):
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    out = str(blocker / "out")
    proc = runner(good[0], good[1], "-o", out, "--quiet")
    assert proc.returncode == 1
    assert len(proc.stderr.strip().splitlines()) == 1 and "out" in proc.stderr
    assert blocker.read_text() == "not a folder"


def test_missing_parent_folders_are_made_and_removed_on_failure(tmp_path, clean_sequence, good):
    out = tmp_path / "a" / "b" / "out"
    assert run(good[0], good[1], "-o", out, "--quiet").returncode == 0
    assert (out / "segmentation.json").exists()
    bad = bad_cases(tmp_path, clean_sequence)["nan"]
    proc = run(good[0], bad, "-o", tmp_path / "c" / "d" / "out", "--quiet")
    assert proc.returncode == 1
    assert not (tmp_path / "c").exists()


def test_existing_output_is_left_alone_on_failure(tmp_path, clean_sequence, good):
    out = tmp_path / "out"
    out.mkdir()
    (out / "keep.txt").write_text("old")
    bad = bad_cases(tmp_path, clean_sequence)["nan"]
    proc = run(good[0], bad, "-o", out, "--quiet")
    assert proc.returncode == 1
    assert sorted(os.listdir(out)) == ["keep.txt"]


def test_api_refuses_arrays_with_nan(clean_sequence):
    import meshseq

    V, F = clean_sequence.frames[0]
    Vn = V.copy()
    Vn[0, 0] = np.inf
    with pytest.raises(meshseq.MeshError, match="frame 1: vertex 0"):
        meshseq.segment([(V, F), (Vn, F)])
    with pytest.raises(ValueError, match="error must be"):
        meshseq.segment([(V, F), (V, F)], error="median")


def test_polygons_are_triangulated(tmp_path):
    import meshseq

    p = tmp_path / "quads.obj"
    p.write_text("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\nf 1 2 3 4\nf 2 5 6 3\n")
    V, F = meshseq.read_mesh(p)
    assert F.shape == (4, 3)


def test_a_stride_is_a_whole_number(clean_sequence, obj_sequence, tmp_path):
    import meshseq

    with pytest.raises(ValueError, match="stride must be"):
        meshseq.segment(clean_sequence.frames[:4], stride=0)
    proc = subprocess.run(["meshseq-segment", str(obj_sequence), "-o", str(tmp_path / "o"), "--stride", "0"],
                          capture_output=True, text=True)
    assert proc.returncode == 2 and "--stride must be" in proc.stderr
    assert not (tmp_path / "o").exists()
