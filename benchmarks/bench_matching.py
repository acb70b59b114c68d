"""Benchmark of the matching of unconstrained sequences (issue: unconstrained sequences).

    python benchmarks/bench_matching.py [--skip-pycpd] [--skip-sequences] [--no-predict]

1. One pair: horse-gallop frame 01 (8431 vertices) onto frame 02 decimated to 7254 vertices
   (CGAL edge collapse keeping original vertices, so the undecimated frame 02 is the truth):
   wall time, peak memory, mean and max error against the true positions (fraction of the
   diagonal), before and after projection; pycpd's DeformableRegistration beside it, on a
   subsample, with the extrapolation to the full pair stated.
2. Whole sequences: the horse gallop with every frame decimated at random on its own to
   2600-4700 vertices (the paper's Fig. 8), matched and segmented: total wall time, and the
   adjusted Rand index of its frame-0 labels against the dynamic-mesh segmentation of the
   undecimated horse carried to the same vertices, for --decimations random decimations
   (default 6) and their mean, as that figure swings with the decimation; the camel and the gears: time, cluster
   count, previews written to benchmarks/out/. --no-predict matches the sequences without
   the pass that registers every pair again from the motion before it (MatchOptions.predict).
Each measurement runs in its own process, so that peak memory is its own.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from common import data_dir  # noqa: E402

PAIR = r"""
import json, resource, sys, time, numpy as np
from meshseq import _core
from meshseq.matching.pair import match_pair, MatchOptions
d = sys.argv[1]
V1, F1 = _core.read_mesh(d + "/horse-gallop-01.obj")
V2, F2 = _core.read_mesh(d + "/horse-gallop-02.obj")
Vd, Fd, orig = _core.decimate(V2, F2, 7254, 1)
diag = float(np.linalg.norm(V1.max(0) - V1.min(0)))
t = time.perf_counter()
m = match_pair(V1, F1, Vd, Fd, MatchOptions())
el = time.perf_counter() - t
t = time.perf_counter()
match_pair(V1, F1, Vd, Fd, MatchOptions())
warm = time.perf_counter() - t
e = np.linalg.norm(V1 + m.displacement - V2, axis=1) / diag
rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
print(json.dumps({"time": el, "warm": warm, "mean": float(e.mean()), "max": float(e.max()), "rss": rss,
                  "quality": m.quality, "vertices": [len(V1), len(Vd)]}))
"""

PYCPD = r"""
import json, resource, sys, time, numpy as np
from meshseq import _core
from pycpd import DeformableRegistration
d, m, n, iters = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
V1, F1 = _core.read_mesh(d + "/horse-gallop-01.obj")
V2, F2 = _core.read_mesh(d + "/horse-gallop-02.obj")
Vd, Fd, orig = _core.decimate(V2, F2, 7254, 1)
rng = np.random.default_rng(0)
ys = rng.choice(len(V1), m, replace=False); xs = rng.choice(len(Vd), n, replace=False)
diag = float(np.linalg.norm(V1.max(0) - V1.min(0)))
reg = DeformableRegistration(X=Vd[xs], Y=V1[ys], max_iterations=iters)
t = time.perf_counter(); TY, _ = reg.register(); el = time.perf_counter() - t
e = np.linalg.norm(TY - V2[ys], axis=1) / diag
print(json.dumps({"time": el, "iterations": int(reg.iteration), "mean": float(e.mean()), "max": float(e.max()),
                  "rss": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}))
"""

SEQUENCE = r"""
import glob, json, resource, sys, time, numpy as np
import meshseq
from meshseq import _core
from meshseq.matching.pair import MatchOptions
from meshseq.output.writer import save_segmentation
name, pattern, out, decimate = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4])
options = MatchOptions(predict=sys.argv[5] == "1")
files = sorted(glob.glob(pattern))
t = time.perf_counter()
if decimate:
    sys.path.insert(0, sys.argv[6])
    from common import decimated_frames
    full = [_core.read_mesh(f) for f in files]
    frames, origs = decimated_frames(full, decimate)
    t = time.perf_counter()
    result = meshseq.segment(frames, match_options=options)
else:
    result = meshseq.segment(files, match_options=options)
el = time.perf_counter() - t
save_segmentation(result, out)
counts = result.document["vertex_counts"]
info = {"time": el, "frames": len(result.labels), "vertices": [int(min(counts)), int(max(counts))],
        "clusters": len(result.final_clusters), "t_transf": result.parameters["t_transf_fraction"],
        "error": result.parameters["error"], "warnings": result.document["matching"].get("warnings", []),
        "rss": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}
if decimate:
    ref = meshseq.segment([f for f in full])
    info["ari_frame0"] = meshseq.adjusted_rand_index(result.labels[0], ref.labels[0][origs[0]])
    info["ari_mean"] = float(np.mean([meshseq.adjusted_rand_index(result.labels[k], ref.labels[0][origs[k]])
                                      for k in range(len(full))]))
    info["dynamic_clusters"] = len(ref.final_clusters)
print(json.dumps(info))
"""


def run(code, *args):
    proc = subprocess.run([sys.executable, "-c", code, *map(str, args)], capture_output=True, text=True)
    if proc.returncode != 0:
        raise RuntimeError(proc.stderr.strip().splitlines()[-1] if proc.stderr.strip() else "failed")
    return json.loads(proc.stdout.strip().splitlines()[-1])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--skip-pycpd", action="store_true")
    ap.add_argument("--skip-sequences", action="store_true")
    ap.add_argument("--decimations", type=int, default=6,
                    help="decimated horse sequences (random seeds 7, 8, ...): its ARI swings with the decimation")
    ap.add_argument("--no-predict", action="store_true",
                    help="match the sequences without registering every pair again from the motion before it")
    args = ap.parse_args()
    horse = data_dir("horse-gallop")
    if horse is None:
        print("../shared/data not found: nothing to measure")
        return
    r = run(PAIR, horse)
    print(f"pair horse 01 ({r['vertices'][0]}) -> 02 decimated ({r['vertices'][1]}): meshseq CPD + projection "
          f"{r['time']:.2f} s wall (first call in a fresh process; {r['warm']:.2f} s once warm), "
          f"peak RSS {r['rss']:.0f} MB, error mean {r['mean']:.3%} max {r['max']:.3%} "
          f"of the diagonal ({r['quality']['iterations']} iterations)")
    if not args.skip_pycpd:
        try:
            import pycpd  # noqa: F401
        except ImportError:
            print("  pycpd: not installed (pip install pycpd), skipped")
        else:
            m, n, iters = 2000, 1720, 100
            p = run(PYCPD, horse, m, n, iters)
            scale = (8431 * 7254) / (m * n)
            print(f"  pycpd DeformableRegistration on a {m} -> {n} subsample: {p['time']:.1f} s for {p['iterations']} "
                  f"iterations, peak RSS {p['rss']:.0f} MB, error mean {p['mean']:.3%} max {p['max']:.3%}; "
                  f"its cost per iteration grows with M x N, so the full pair would take about "
                  f"{p['time'] * scale:.0f} s for as many iterations ({scale:.1f} x), "
                  f"{p['time'] * scale / r['time']:.0f} x meshseq's time")
    if args.skip_sequences:
        return
    out = os.path.join(HERE, "out")
    os.makedirs(out, exist_ok=True)
    aris = []
    for seed in range(7, 7 + args.decimations):
        s = run(SEQUENCE, "horse", os.path.join(horse, "*.obj"), os.path.join(out, f"horse-decimated-{seed}"), seed,
                int(not args.no_predict), os.path.dirname(os.path.abspath(__file__)))
        aris.append((s["ari_frame0"], s["ari_mean"]))
        print(f"horse gallop, every frame decimated to {s['vertices'][0]}-{s['vertices'][1]} vertices (seed {seed}): "
              f"matched and segmented in {s['time']:.1f} s wall ({s['time'] / (s['frames'] - 1):.2f} s a pair), peak "
              f"RSS {s['rss']:.0f} MB, {s['clusters']} clusters (dynamic: {s['dynamic_clusters']}); ARI against the "
              f"dynamic segmentation carried to the same vertices: frame 0 {s['ari_frame0']:.3f}, mean over frames "
              f"{s['ari_mean']:.3f}; t_transf {s['t_transf']:.4f} of the diagonal; warnings {len(s['warnings'])}")
    if aris:
        print(f"decimated horse over {len(aris)} decimations: ARI frame 0 {np.mean([a for a, _ in aris]):.3f}, "
              f"mean over frames {np.mean([b for _, b in aris]):.3f}")
    for name, pattern in (("camel", "camel-gallop-decimated/*.off"), ("gears", "tvm-gears/*.obj")):
        d = data_dir(pattern.split("/")[0])
        if d is None:
            continue
        s = run(SEQUENCE, name, os.path.join(os.path.dirname(d), pattern), os.path.join(out, name), 0,
                int(not args.no_predict))
        print(f"{name}: {s['frames']} frames of {s['vertices'][0]}-{s['vertices'][1]} vertices, {s['time']:.1f} s wall, "
              f"peak RSS {s['rss']:.0f} MB, {s['clusters']} clusters, t_transf {s['t_transf']:.4f} of the diagonal, "
              f"warnings {len(s['warnings'])}; preview in {os.path.relpath(os.path.join(out, name, 'preview.png'))}")


if __name__ == "__main__":
    main()
