"""Generated unconstrained sequences against their truth: the figure the unconstrained issue asks for.

For seeds 0..N-1, `unconstrained_tube(frames=10, vertices=3000, seed)` (every frame meshed on
its own, vertex counts alternating about 25 % apart) is matched and segmented with the
defaults, and compared with the truth: the adjusted Rand index of every frame's labels
(averaged over the frames), the start frame and kind of the cluster holding most of each part,
the cluster count and the wall time (matching on both cores, then segmenting). Side by side,
the same with `--patch 0 --no-predict` (CPD alone, as the paper), and with --rest the same without the
pass that registers every pair again from the motion before it (`--no-predict`).
Needs no ../shared data.

    python benchmarks/bench_unconstrained.py [--seeds 6] [--first-seed 0] [--skip-plain] [--rest] [--noise 0.001]

--noise adds Gaussian noise of that fraction of the diagonal to every coordinate of the
full-resolution sequence before it is decimated (the generator's noise).
"""

from __future__ import annotations

import argparse
import time

import meshseq
import numpy as np
from common import majority_clusters
from meshseq import synthetic
from meshseq.matching.pair import MatchOptions


def run(seq, options: MatchOptions) -> dict:
    t = time.perf_counter()
    r = meshseq.segment(seq.frames, match_options=options)
    wall = time.perf_counter() - t
    ari = np.mean([meshseq.adjusted_rand_index(r.labels[k], seq.parts[k]) for k in range(len(seq.frames))])
    found = majority_clusters(r, seq.parts[0], len(seq.starts))
    starts, kinds = [c["first_frame"] for c in found], [c["kind"] for c in found]
    return {"ari": ari, "starts": starts, "kinds": kinds, "clusters": len(r.final_clusters), "wall": wall}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seeds", type=int, default=6)
    ap.add_argument("--first-seed", type=int, default=0)
    ap.add_argument("--skip-plain", action="store_true", help="no --patch 0 run")
    ap.add_argument("--rest", action="store_true", help="also without the start from the motion before (--no-predict)")
    ap.add_argument("--noise", type=float, default=0.0, help="noise, a fraction of the diagonal")
    args = ap.parse_args()
    modes = ([("patches", MatchOptions())] + ([("from rest", MatchOptions(predict=False))] if args.rest else [])
             + ([] if args.skip_plain else [("CPD alone", MatchOptions(patch=0.0, predict=False))]))
    totals = {name: [] for name, _ in modes}
    starts = {name: 0 for name, _ in modes}
    seeds = range(args.first_seed, args.first_seed + args.seeds)
    for seed in seeds:
        seq = synthetic.unconstrained_tube(frames=10, vertices=3000, seed=seed, noise=args.noise)
        for name, options in modes:
            m = run(seq, options)
            totals[name].append(m["ari"])
            exact = sum(abs(a - b) <= 1 for a, b in zip(m["starts"], seq.starts))
            starts[name] += exact
            print(f"seed {seed} {name:9s}: ARI {m['ari']:.3f}, {m['clusters']} clusters, start frames "
                  f"{m['starts']} (truth {seq.starts}, {exact}/{len(seq.starts)} within one), kinds "
                  f"{'/'.join(k[:3] for k in m['kinds'])} (truth {'/'.join(k[:3] for k in seq.kinds)}), "
                  f"{m['wall']:.1f} s")
    for name, scores in totals.items():
        print(f"{name}: mean ARI per frame over seeds {seeds[0]}-{seeds[-1]}: {np.mean(scores):.4f} "
              f"(lowest {np.min(scores):.3f}), start frames within one {starts[name]} of {4 * len(seeds)}")
    names = list(totals)
    for other in names[1:]:
        print(f"ratio of means, patches / {other}: {np.mean(totals['patches']) / np.mean(totals[other]):.3f}")


if __name__ == "__main__":
    main()
