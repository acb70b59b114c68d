"""The output folder: segmentation.json, labels.npz, frames/*.ply, preview.png."""

import json
import subprocess
import sys

import meshseq
import numpy as np
import pytest
from meshseq import synthetic
from meshseq.output.png import decode_png_size


def ply_header(path):
    with open(path, "rb") as f:
        data = f.read()
    return data[: data.index(b"end_header")].decode()


def read_ply_cluster(path):
    """The 'cluster' vertex property of a meshseq PLY (x y z float, rgb uchar, cluster int)."""
    with open(path, "rb") as f:
        data = f.read()
    head = data[: data.index(b"end_header\n") + len(b"end_header\n")]
    n = int(head.split(b"element vertex ")[1].split(b"\n")[0])
    rec = np.dtype([("xyz", "<f4", 3), ("rgb", "u1", 3), ("cluster", "<i4")])
    return np.frombuffer(data, dtype=rec, count=n, offset=len(head))


@pytest.fixture(scope="module")
def demo_out(tmp_path_factory):
    out = tmp_path_factory.mktemp("demo") / "out"
    proc = subprocess.run([sys.executable, "-m", "meshseq", "demo", "-o", str(out), "--quiet", "--frames", "10"],
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    return out, proc.stdout


def test_demo_reports_agreement(demo_out):
    _, stdout = demo_out
    ari = float(stdout.split("adjusted Rand index against the truth:")[1].split()[0])
    assert ari >= 0.95


def test_json_document(demo_out):
    out, _ = demo_out
    doc = json.loads((out / "segmentation.json").read_text())
    assert doc["frames"] == 10 and len(doc["vertex_counts"]) == 10
    p = doc["parameters"]
    for key in ("t_static", "t_transf", "error", "neighbours", "min_cluster"):
        assert key in p
    assert p["derived"]["t_transf"] and "percentile" in p["derived"]["t_transf"]
    kinds = set()
    for c in doc["clusters"]:
        for key in ("id", "kind", "first_frame", "parent", "size"):
            assert key in c
        kinds.add(c["kind"])
        for m in c["motions"]:
            assert np.array(m["rotation"]).shape == (3, 3)
            if m["kind"] == "stretched":
                assert "stretch" in m
    assert {"static", "stretched", "rigid"} <= kinds
    assert set(doc["final_clusters"]) <= {c["id"] for c in doc["clusters"]}
    # The demo's parts are rigid: no whole-sequence split pays, and the document says so.
    assert p["splits"] == -1 and p["derived"]["splits"] and doc["splits"] == []
    # The demo's parts move apart: nothing merges over the sequence.
    assert p["merge_limit"] == 1 and p["derived"]["merge_limit"] and doc["merges"] == []
    final = [c for c in doc["clusters"] if c["final"]]
    for c in final:
        # Motions refitted to the final clusters: one a step from the cluster's first moving step on.
        frames = [m["frame"] for m in c["motions"]]
        assert frames == sorted(frames) and len(set(frames)) == len(frames)


def test_labels_and_frames_agree(demo_out):
    out, _ = demo_out
    labels = np.load(out / "labels.npz")
    assert sorted(labels.files) == [f"frame_{k:04d}" for k in range(10)]
    for k in (0, 9):
        ply = out / "frames" / f"frame_{k:04d}.ply"
        assert "property int cluster" in ply_header(ply)
        rec = read_ply_cluster(ply)
        assert np.array_equal(rec["cluster"], labels[f"frame_{k:04d}"])
        # one colour per cluster
        for cid in np.unique(rec["cluster"]):
            assert len(np.unique(rec["rgb"][rec["cluster"] == cid], axis=0)) == 1


def test_preview_is_a_png(demo_out):
    out, _ = demo_out
    w, h = decode_png_size((out / "preview.png").read_bytes())
    assert w > 2 * h > 0


def test_api_save_and_reload(tmp_path, obj_sequence):
    result = meshseq.segment(str(obj_sequence))
    result.save(tmp_path / "o")
    labels = np.load(tmp_path / "o" / "labels.npz")
    assert np.array_equal(labels["frame_0000"], result.labels[0])
    assert len(result.frames) == 6


def test_cpp_executable_agrees_with_python(tmp_path, obj_sequence):
    proc = subprocess.run(["meshseq-segment", str(obj_sequence), "-o", str(tmp_path / "c"), "--quiet"],
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    cpp = json.loads((tmp_path / "c" / "segmentation.json").read_text())
    py = meshseq.segment(str(obj_sequence))
    assert cpp["final_clusters"] == py.final_clusters
    assert cpp["parameters"]["t_transf"] == pytest.approx(py.parameters["t_transf"])
    rec = read_ply_cluster(tmp_path / "c" / "frames" / "frame_0000.ply")
    assert np.array_equal(rec["cluster"], py.labels[0])


def test_reconstruction_figure_is_the_reported_motions_replayed():
    """reconstruction_rmse is frame 0 re-posed, step by step, by the motions segmentation.json
    reports for the final clusters: replaying them gives the same figure. On the noisy tube the
    whole-sequence stage moves boundaries, so the final clusters are not those of every step."""
    from conftest import NOISY

    seq = synthetic.articulated_tube(frames=8, vertices=2000, seed=1, **NOISY)
    result = meshseq.segment(seq.frames)
    doc, labels = result.document, np.asarray(result.labels[0])
    V = [f[0] for f in seq.frames]
    X = V[0].copy()
    sq, count = 0.0, 0
    for i in range(len(V) - 1):
        for c in doc["clusters"]:
            if not c["final"]:
                continue
            sel = labels == c["id"]
            m = next((m for m in c["motions"] if m["frame"] == i), None)
            if m is not None:
                L = np.array(m.get("linear", m["rotation"]))
                X[sel] = X[sel] @ L.T + np.array(m["translation"])
        sq += ((X - V[i + 1]) ** 2).sum()
        count += len(X)
    diag = np.linalg.norm(V[0].max(0) - V[0].min(0))
    assert np.sqrt(sq / count) / diag == pytest.approx(doc["reconstruction_rmse"], rel=1e-4)


def test_cpp_executable_takes_the_same_stride(tmp_path, obj_sequence):
    proc = subprocess.run(["meshseq-segment", str(obj_sequence), "-o", str(tmp_path / "c"), "--quiet",
                           "--stride", "2"], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    cpp = json.loads((tmp_path / "c" / "segmentation.json").read_text())
    py = meshseq.segment(str(obj_sequence), stride=2)
    assert cpp["parameters"]["stride"] == py.parameters["stride"] == 2
    assert cpp["final_clusters"] == py.final_clusters
    assert [c["first_frame"] for c in cpp["clusters"]] == [c["first_frame"] for c in py.clusters]
    assert {m["frame"] for c in py.clusters for m in c["motions"]} <= {0, 2, 4}  # frames 0, 2, 4 and 5
    assert len(list((tmp_path / "c" / "frames").glob("*.ply"))) == 6  # every frame is written


def test_cpp_executable_derives_the_same_stride(tmp_path):
    """A 60-frame tube turning 2 degrees and stretching 0.6 % a frame under noise of 0.05 % of the
    diagonal: both programs choose every 2nd frame and cut the same clusters."""
    from conftest import write_obj

    seq = synthetic.articulated_tube(frames=60, vertices=2000, stretch_rate=0.006, angle_step=np.radians(2.0),
                                     noise=0.0005, seed=0)
    d = tmp_path / "seq"
    d.mkdir()
    for k, (V, F) in enumerate(seq.frames):
        write_obj(d / f"frame_{k:03d}.obj", V, F)
    proc = subprocess.run(["meshseq-segment", str(d), "-o", str(tmp_path / "c"), "--quiet"],
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    cpp = json.loads((tmp_path / "c" / "segmentation.json").read_text())
    py = meshseq.segment(str(d))
    assert cpp["parameters"]["stride"] == py.parameters["stride"] == 2
    assert cpp["parameters"]["derived"]["stride"] == py.parameters["derived"]["stride"]
    assert cpp["final_clusters"] == py.final_clusters
    assert meshseq.adjusted_rand_index(py.labels[0], seq.parts) >= 0.95


def test_both_programs_write_the_same_frames_of_an_unwelded_sequence(tmp_path):
    """Every triangle on its own three vertices: both programs take the copies of a vertex as one
    (for the segmentation and for the colours, adjacent clusters apart) and write the same PLY."""
    from conftest import write_obj

    seq = synthetic.articulated_tube(frames=8, vertices=1500, seed=1)
    d = tmp_path / "seq"
    d.mkdir()
    for k, (V, F) in enumerate(seq.frames):
        corners = F.ravel()
        write_obj(d / f"frame_{k:02d}.obj", V[corners], np.arange(len(corners)).reshape(-1, 3))
    for cmd, out in (([sys.executable, "-m", "meshseq", "segment"], "py"), (["meshseq-segment"], "c")):
        proc = subprocess.run(cmd + [str(d), "-o", str(tmp_path / out), "--quiet"], capture_output=True, text=True)
        assert proc.returncode == 0, proc.stderr
    for k in (0, 7):
        name = f"frame_{k:04d}.ply"
        assert (tmp_path / "py" / "frames" / name).read_bytes() == (tmp_path / "c" / "frames" / name).read_bytes()
    rec = read_ply_cluster(tmp_path / "py" / "frames" / "frame_0000.ply")
    assert meshseq.adjusted_rand_index(rec["cluster"], seq.parts[seq.frames[0][1].ravel()]) == 1.0
