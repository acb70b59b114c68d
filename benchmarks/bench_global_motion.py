"""Generated sequences moved as a whole: how much a carry or a turn of the whole object costs.

Each generated sequence is segmented as made (in place) and carried and/or turned as a whole
about its centre, a fixed amount a frame; printed: the ARI against the truth of each (frame 0 for
a dynamic mesh, the mean over the frames for an unconstrained one) with the parts whose start
frame it gives within one step, and the means with the in-place figure beside them (the peer run
of the same script).

  --kind dynamic       synthetic.articulated_tube (12 frames, 4000 vertices; one mesh), seconds
  --kind unconstrained synthetic.unconstrained_tube (10 frames, 3000 vertices, every frame
                       meshed on its own; registered with CPD on two workers), minutes

The figures of docs/method.md ("Slow parts inside still clusters", "Slices of a slow stretch"):

  python benchmarks/bench_global_motion.py --kind dynamic --noise 0.002 --parts 4,5 --seeds 0,1
  python benchmarks/bench_global_motion.py --kind unconstrained --noise 0,0.001 --seeds 0,1,2 \\
      --motions 0.025:0,0:3,0.025:3,0.1:0

and of "Refinement" (start frames of carried and turned tubes), about 5 s:

  python benchmarks/bench_global_motion.py --kind dynamic --noise 0,0.001,0.002 --parts 4,5 --seeds 0,1
"""

from __future__ import annotations

import argparse
import time
import warnings

import meshseq
import numpy as np
from common import majority_clusters
from meshseq import synthetic
from meshseq.matching.pair import MatchOptions


def turn_z(degrees: float) -> np.ndarray:
    a = np.radians(degrees)
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def moved(frames, carry: float, turn: float):
    """frames carried by `carry` x frame 0's diagonal along x and turned by `turn` degrees about
    z through frame 0's centroid, at every frame (k times at frame k)."""
    V0 = np.asarray(frames[0][0])
    diag = float(np.linalg.norm(V0.max(0) - V0.min(0)))
    c = V0.mean(0)
    return [((np.asarray(V) - c) @ turn_z(turn * k).T + c + np.array([carry * diag * k, 0.0, 0.0]), F)
            for k, (V, F) in enumerate(frames)]


def score(kind: str, seq, frames) -> tuple[float, int]:
    """ARI against the truth, and how many parts' start frames the segmentation gives within one
    step (the cluster holding most of each part at frame 0)."""
    if kind == "dynamic":
        r = meshseq.segment(frames)
        ari, parts0 = meshseq.adjusted_rand_index(r.labels[0], seq.parts), seq.parts
    else:
        r = meshseq.segment(frames, match_options=MatchOptions(workers=2))
        ari = float(np.mean([meshseq.adjusted_rand_index(r.labels[k], seq.parts[k]) for k in range(len(frames))]))
        parts0 = seq.parts[0]
    found = majority_clusters(r, parts0, len(seq.starts))
    return ari, sum(abs(c["first_frame"] - start) <= 1 for c, start in zip(found, seq.starts))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--kind", choices=("dynamic", "unconstrained"), default="dynamic")
    ap.add_argument("--noise", default="0.002", help="comma-separated noise levels, fractions of the diagonal")
    ap.add_argument("--seeds", default="0,1")
    ap.add_argument("--parts", default="4", help="comma-separated part counts (dynamic only)")
    ap.add_argument("--motions", default="0.025:0,0:3,0.1:5",
                    help="comma-separated carry:turn pairs (fraction of the diagonal : degrees, a frame)")
    a = ap.parse_args()
    warnings.simplefilter("ignore")
    motions = [tuple(float(x) for x in m.split(":")) for m in a.motions.split(",")]
    seeds = [int(s) for s in a.seeds.split(",")]
    parts = [int(p) for p in a.parts.split(",")] if a.kind == "dynamic" else [4]
    print(f"{a.kind} tubes; columns: in place, then carry:turn " + " ".join(a.motions.split(",")))
    for noise in (float(n) for n in a.noise.split(",")):
        still, carried = [], []
        within = starts = 0
        t0 = time.perf_counter()
        for n_parts in parts:
            for seed in seeds:
                if a.kind == "dynamic":
                    seq = synthetic.articulated_tube(frames=12, parts=n_parts, vertices=4000, noise=noise, seed=seed)
                else:
                    seq = synthetic.unconstrained_tube(frames=10, vertices=3000, seed=seed, noise=noise)
                row = [score(a.kind, seq, seq.frames)] + [score(a.kind, seq, moved(seq.frames, c, t)) for c, t in motions]
                still.append(row[0][0])
                carried.extend(x[0] for x in row[1:])
                within += sum(x[1] for x in row)
                starts += len(seq.starts) * len(row)
                print(f"  noise {noise:g}, {n_parts} parts, seed {seed}: "
                      + " ".join(f"{x:.3f} ({w}/{len(seq.starts)})" for x, w in row), flush=True)
        print(f"noise {noise:g}: moved mean {np.mean(carried):.3f} (lowest {min(carried):.3f}) against "
              f"{np.mean(still):.3f} in place, {len(carried)} moved sequences; start frames within one "
              f"{within} of {starts} (in place and moved), {time.perf_counter() - t0:.0f} s")


if __name__ == "__main__":
    main()
