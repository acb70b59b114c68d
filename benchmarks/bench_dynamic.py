"""Benchmark of the dynamic-mesh segmentation (issue: segment dynamic meshes end to end).

    python benchmarks/bench_dynamic.py [--skip-dem-bones] [--sizes 10000,40000,160000] [--regions]

Prints, for the horse gallop of ../shared/data (when present): wall time of reading,
deriving thresholds, segmenting and writing, each apart; peak memory; cluster count;
reconstruction error of frame 0 re-posed by the clusters. Then the segmentation time on
generated sequences of growing size, and Dem Bones (py-dem-bones, optional) on the same
horse frames with one bone per vertex, at 20 bones and at our cluster count, in the same run.
Everything runs on one core (the core is single-threaded; Dem Bones gets OMP_NUM_THREADS=1).
--regions prints, instead, how rigidly the horse's head, neck and torso move together: the
RMS residual of each region under each region's rigid fit from frame 0 to every frame
(docs/method.md, "Parts the steps did not see": why no threshold cuts the neck alone).
"""

from __future__ import annotations

import argparse
import glob
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.dirname(__file__))
import meshseq  # noqa: E402
from common import data_dir, horn, peak_rss_mb, reposing_errors, timed  # noqa: E402
from meshseq import _core, synthetic  # noqa: E402
from meshseq.io.frames import FrameSource  # noqa: E402
from meshseq.output.writer import save_segmentation  # noqa: E402
from meshseq.segmentation.api import finish_over_sequence  # noqa: E402


def segment_arrays(frames, F, thresholds=None):
    """Segmentation only: thresholds (derived if None) then the steps. Returns (segmenter, times)."""
    V0 = frames[0]
    times = {}
    with timed(times, "thresholds"):
        if thresholds is None:
            est = _core.ThresholdEstimator(V0, F)
            for k in range(len(frames) - 1):
                est.add_step(frames[k], frames[k + 1] - frames[k])
            thresholds = est.estimate()
    p = _core.Params()
    p.t_static, p.t_transf = thresholds["t_static"], thresholds["t_transf"]
    seg = _core.Segmenter(V0, F, p)
    D = [frames[k + 1] - frames[k] for k in range(len(frames) - 1)]
    with timed(times, "segment"):
        for k in range(len(frames) - 1):
            seg.add_step(frames[k], D[k])
    src = FrameSource([(X, F) for X in frames])
    with timed(times, "relax"):
        finish_over_sequence(seg, src, None, V0)
    return seg, times, thresholds


def horse(args) -> int | None:
    d = data_dir("horse-gallop")
    if d is None:
        print("horse-gallop: ../shared/data not found, skipped")
        return None
    files = sorted(glob.glob(os.path.join(d, "*.obj")))
    rss0 = peak_rss_mb()
    t = {}
    with timed(t, "read"):
        meshes = [_core.read_mesh(f) for f in files]
    frames = [m[0] for m in meshes]
    F = meshes[0][1]
    diag = float(np.linalg.norm(frames[0].max(0) - frames[0].min(0)))
    seg, st, thr = segment_arrays(frames, F)
    t.update(st)
    # Whole API path (reads the files itself) for the writing figure and the labels.
    result = meshseq.segment(d)
    with tempfile.TemporaryDirectory() as tmp:
        with timed(t, "write"):
            save_segmentation(result, os.path.join(tmp, "out"))
    labels = result.labels[0]
    final = [c for c in result.clusters if c["final"]]
    err = reposing_errors(frames, labels, diag)
    print(f"horse gallop: {len(frames)} frames, {len(frames[0])} vertices, diagonal {diag:.4f}")
    print(f"  read {t['read']:.3f} s | thresholds {t['thresholds']:.3f} s | segment {t['segment']:.3f} s "
          f"({1000 * t['segment'] / (len(frames) - 1):.1f} ms a step) + whole-sequence stage {t['relax']:.3f} s "
          f"(frames in memory) | write {t['write']:.3f} s")
    print(f"  peak RSS {peak_rss_mb():.0f} MB (process baseline before reading {rss0:.0f} MB)")
    print(f"  t_static {thr['t_static'] / diag:.5f}, t_transf {thr['t_transf'] / diag:.5f} of the diagonal; "
          f"{len(final)} clusters ({', '.join(sorted(c['kind'] for c in final))})")
    print(f"  reconstruction RMSE (fraction of diagonal): per-frame fit of the final clusters {err['direct']:.4%}, "
          f"their per-step fits composed {err['accumulated']:.4%}, segmentation.json (over steps 1..N-1) "
          f"{result.document['reconstruction_rmse']:.4%}")
    if not args.skip_dem_bones:
        dem_bones(frames, F, diag, [20, len(final)])
    return len(final)


DEM_SCRIPT = r"""
import json, sys, time, numpy as np, py_dem_bones as pdb
data = np.load(sys.argv[1]); bones = int(sys.argv[2]); diag = float(sys.argv[3])
P, F = data["P"], data["F"]
t = time.perf_counter()
r = pdb.solve_skinning(P[0], P, bones, faces=F, max_influences=1, iterations=30)
el = time.perf_counter() - t
rest = np.c_[P[0], np.ones(len(P[0]))]
sse = 0.0
for f in range(len(P)):
    rec = np.einsum("bv,bij,vj->vi", r.weights, r.transforms[f], rest)[:, :3]
    sse += ((rec - P[f]) ** 2).sum()
import resource
print(json.dumps({"time": el, "bones": int(r.weights.shape[0]), "rmse": float(np.sqrt(sse / P[:, :, 0].size)) / diag,
                  "rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}))
"""


def dem_bones(frames, F, diag, bone_counts):
    try:
        import py_dem_bones  # noqa: F401
    except ImportError:
        print("  Dem Bones: py-dem-bones not installed (pip install py-dem-bones), skipped")
        return
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "seq.npz")
        np.savez(path, P=np.stack(frames), F=F)
        env = dict(os.environ, OMP_NUM_THREADS="1")
        for b in bone_counts:
            proc = subprocess.run([sys.executable, "-c", DEM_SCRIPT, path, str(b), str(diag)], env=env,
                                  capture_output=True, text=True)
            if proc.returncode != 0:
                print(f"  Dem Bones ({b} bones): failed: {proc.stderr.strip().splitlines()[-1:]}")
                continue
            r = json.loads(proc.stdout.strip().splitlines()[-1])
            print(f"  Dem Bones nnz=1, {b} bones asked ({r['bones']} found): {r['time']:.2f} s on one core, "
                  f"RMSE {r['rmse']:.4%} of the diagonal, peak RSS {r['rss_mb']:.0f} MB")


def scaling(sizes):
    print("generated tube, 12 frames (segmentation only, thresholds derived apart):")
    base = None
    for n in sizes:
        seq = synthetic.articulated_tube(frames=12, vertices=n)
        frames = [f[0] for f in seq.frames]
        F = seq.frames[0][1]
        seg, st, _ = segment_arrays(frames, F)
        nv = len(frames[0])
        per = st["segment"] / (nv * np.log(nv))
        base = base or per
        ari = meshseq.adjusted_rand_index(seg.labels(), seq.parts)
        print(f"  {nv:7d} vertices: segment {st['segment']:.3f} s + relaxation {st['relax']:.3f} s, "
              f"thresholds {st['thresholds']:.3f} s, "
              f"time / (n log n) relative to the smallest {per / base:.2f}, ARI {ari:.3f}, "
              f"peak RSS {peak_rss_mb():.0f} MB")


# Hand-picked regions of the horse, as boxes in frame 0's bounding box normalised to [0, 1]
# (z runs from the tail, 0, to the nose, 1; y from the hooves up).
HORSE_REGIONS = {
    "head": lambda N: (N[:, 2] > 0.86) & (N[:, 1] > 0.7),
    "neck": lambda N: (N[:, 2] > 0.68) & (N[:, 2] < 0.8) & (N[:, 1] > 0.6),
    "torso": lambda N: (N[:, 2] > 0.4) & (N[:, 2] < 0.6) & (N[:, 1] > 0.5),
}


def regions() -> None:
    """RMS residual (fraction of the diagonal, over frames 1..N-1) of each region of
    HORSE_REGIONS moved by each region's rigid fit from frame 0 to the frame."""
    d = data_dir("horse-gallop")
    if d is None:
        print("horse-gallop: ../shared/data not found, skipped")
        return
    frames = [_core.read_mesh(f)[0] for f in sorted(glob.glob(os.path.join(d, "*.obj")))]
    V0 = frames[0]
    lo, hi = V0.min(0), V0.max(0)
    diag = float(np.linalg.norm(hi - lo))
    masks = {k: sel((V0 - lo) / (hi - lo)) for k, sel in HORSE_REGIONS.items()}
    sq = {(a, b): [] for a in masks for b in masks}
    for V in frames[1:]:
        fits = {b: horn(V0[m], V[m]) for b, m in masks.items()}
        for a, m in masks.items():
            for b, (R, t) in fits.items():
                sq[(a, b)].append(((V0[m] @ R.T + t - V[m]) ** 2).sum(1).mean())
    print(f"horse gallop, rigid fits of regions from frame 0 ({len(frames) - 1} frames), "
          "RMS residual as a fraction of the diagonal:")
    for a, m in masks.items():
        row = ", ".join(f"by the {b}'s fit {np.sqrt(np.mean(sq[(a, b)])) / diag:.3%}" for b in masks)
        print(f"  {a} ({int(m.sum())} vertices): {row}")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--skip-dem-bones", action="store_true")
    ap.add_argument("--sizes", default="10000,40000,160000")
    ap.add_argument("--regions", action="store_true", help="only the horse's region fits (see the module doc)")
    args = ap.parse_args()
    if args.regions:
        regions()
        return
    horse(args)
    scaling([int(s) for s in args.sizes.split(",")])


if __name__ == "__main__":
    main()
