"""Long dynamic sequences of small noisy steps: every frame against the derived stride.

Each generated sequence (synthetic.articulated_tube, noise 0.05 % of the diagonal unless
--noise) is segmented with every frame (stride 1, the peer run) and with the stride meshseq
derives (docs/method.md, "Slow motions: every k-th frame"). Printed for each: wall time, the
frame-0 ARI against the truth, the cluster count and the start frames; then peak memory.

  python benchmarks/bench_stride.py            # the sequences of docs/method.md's table, ~30 s
  python benchmarks/bench_stride.py --vertices 40000   # the 300-frame ones at 40k vertices
  python benchmarks/bench_stride.py --registered       # a registered 40-frame tube at strides 1, 2, 4
  python benchmarks/bench_stride.py --registered --noisy --seeds 0,1   # the noisy 40-frame tubes

--registered: synthetic.unconstrained_tube(frames=40, stretch_rate=0.02, angle_step=2.25 deg),
clean, matched once (CPD, two workers) and segmented from that matching at each stride and at
the derived one (the peer runs: every given stride; the derivation's text is printed); ARI per
frame over all 40 frames, as docs/method.md gives it (about 1 min). --noisy: the 40-frame tubes
of bench_unconstrained.py (--frames 40) at noise 0.1 % of the diagonal instead, about 3 min a
seed.
"""

from __future__ import annotations

import argparse
import time
import warnings

import meshseq
import numpy as np
from common import peak_rss_mb
from meshseq import synthetic

# name, articulated_tube's arguments (vertices scaled by --vertices when given)
SEQUENCES = [
    ("300 frames, 6 parts, 0.6 deg and 0.4 % a frame",
     dict(frames=300, parts=6, vertices=10000, angle_step=np.radians(0.6), stretch_rate=0.004, seed=0)),
    ("300 frames, 4 parts, 1 deg and 0.3 %", dict(frames=300, vertices=5000, angle_step=np.radians(1.0),
                                                   stretch_rate=0.003, seed=0)),
    ("120 frames, 4 parts, 1.2 deg and 0.4 %, seed 0",
     dict(frames=120, vertices=3000, angle_step=np.radians(1.2), stretch_rate=0.004, seed=0)),
    ("120 frames, 5 parts, seed 1",
     dict(frames=120, parts=5, vertices=3000, angle_step=np.radians(1.2), stretch_rate=0.004, seed=1)),
    ("60 frames, 4 parts, 2 deg and 0.6 %",
     dict(frames=60, vertices=2000, angle_step=np.radians(2.0), stretch_rate=0.006, seed=0)),
]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--noise", type=float, default=0.0005, help="sigma per coordinate, x diagonal (default 0.0005)")
    ap.add_argument("--vertices", type=int, default=None, help="vertices of every sequence (default: as listed)")
    ap.add_argument("--registered", action="store_true", help="a registered sequence at strides 1, 2, 4 instead")
    ap.add_argument("--noisy", action="store_true", help="with --registered: the noisy 40-frame tubes")
    ap.add_argument("--seeds", default="0", help="with --registered: seeds, comma-separated (default 0)")
    args = ap.parse_args()
    warnings.simplefilter("ignore")
    if args.registered:
        for seed in [int(x) for x in args.seeds.split(",")]:
            registered(seed, args.noisy)
        print(f"peak memory {peak_rss_mb():.0f} MB")
        return
    for name, kw in SEQUENCES:
        kw = dict(kw, noise=args.noise, **({"vertices": args.vertices} if args.vertices else {}))
        seq = synthetic.articulated_tube(**kw)
        rows = []
        for label, stride in (("every frame", 1), ("derived", None)):
            t = time.perf_counter()
            r = meshseq.segment(seq.frames, stride=stride)
            dt = time.perf_counter() - t
            ari = meshseq.adjusted_rand_index(r.labels[0], seq.parts)
            starts = sorted(r.cluster(c)["first_frame"] for c in r.final_clusters)
            rows.append((label, r.parameters["stride"], dt, ari, len(r.final_clusters), starts))
        print(f"{name}, {len(seq.frames[0][0])} vertices (truth: {len(seq.kinds)} parts, starts {seq.starts})")
        for label, k, dt, ari, n, starts in rows:
            print(f"  {label:12s} stride {k:3d}  {dt:6.2f} s  ARI {ari:.3f}  {n} clusters  starts {starts}")
        print(f"  derived / every frame: time x{rows[1][2] / rows[0][2]:.2f}, ARI {rows[0][3]:.3f} -> {rows[1][3]:.3f}",
              flush=True)
    print(f"peak memory {peak_rss_mb():.0f} MB")


def registered(seed: int, noisy: bool) -> None:
    import tempfile

    from bench_unconstrained import tube
    from meshseq.io.frames import FrameSource
    from meshseq.matching.pair import MatchOptions
    from meshseq.matching.sequence import match_sequence

    if noisy:
        seq = tube(40, seed, 3000, 0.001)
    else:
        seq = synthetic.unconstrained_tube(frames=40, stretch_rate=0.02, angle_step=np.radians(2.25), seed=seed)
    with tempfile.TemporaryDirectory() as d:
        t = time.perf_counter()
        match_sequence(FrameSource(seq.frames), MatchOptions(), d)
        print(f"registered 40-frame tube{' at noise 0.1 %' if noisy else ''}, seed {seed}, {len(seq.frames[0][0])} "
              f"vertices in frame 0: matched in {time.perf_counter() - t:.1f} s (truth starts {seq.starts})")
        for k in (1, 2, 4, None):
            t = time.perf_counter()
            r = meshseq.segment(seq.frames, matching=d, stride=k)
            dt = time.perf_counter() - t
            ari = np.mean([meshseq.adjusted_rand_index(r.labels[f], seq.parts[f]) for f in range(len(seq.frames))])
            starts = sorted(r.cluster(c)["first_frame"] for c in r.final_clusters)
            label = f"stride {k}" if k else f"derived {r.parameters['stride']}"
            print(f"  {label}: segmented in {dt:.2f} s, ARI per frame {ari:.3f}, {len(r.final_clusters)} clusters, "
                  f"starts {starts}", flush=True)
            if k is None:
                print(f"    {r.parameters['derived']['stride']}")


if __name__ == "__main__":
    main()
