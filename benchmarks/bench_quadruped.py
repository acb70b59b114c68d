"""Galloping quadrupeds: a branching figure whose parts swing back and forth.

Each sequence is synthetic.quadruped (16 frames, twelve parts: a still body, neck, head, a
stretching tail, an upper and a lower segment of each leg), with its own starts, swings and
periods per seed. Printed for each: wall time of the segmentation, ARI against the truth (frame
0 for a dynamic mesh, per frame over all frames for a registered one), the cluster count, the
parts whose cluster's first frame is more than one step off their start (name, truth, found),
and a total of start frames within one; then peak memory.

  python benchmarks/bench_quadruped.py                # 12 dynamic gallops, clean and at noise 0.1 %, ~30 s
  python benchmarks/bench_quadruped.py --registered   # 6 gallops, every frame decimated on its own, ~2 min

--registered: each gallop at 8000 vertices, every frame decimated on its own to about 4000
(synthetic.decimated, frames differing by 25 %), matched (CPD, every core) and segmented.
"""

from __future__ import annotations

import argparse
import time
import warnings

import meshseq
import numpy as np
from common import majority_clusters, peak_rss_mb
from meshseq import synthetic


def judge(r, parts: np.ndarray, starts: list[int]) -> tuple[int, list]:
    """Start frames within one of the truth (the cluster holding most of each part), and the
    parts that are not."""
    firsts = [c["first_frame"] for c in majority_clusters(r, parts, len(starts))]
    off = [(synthetic.PART_NAMES[i], start, first) for i, (start, first) in enumerate(zip(starts, firsts))
           if abs(first - start) > 1]
    return len(starts) - len(off), off


def run(label: str, made) -> None:
    """made yields (seed, frames, parts, starts), parts: the truth of the frames judged (frame 0
    alone, or every frame); one line per sequence, then the totals."""
    total = within = 0
    aris = []
    for seed, frames, parts, starts in made:
        t = time.perf_counter()
        r = meshseq.segment(frames)
        dt = time.perf_counter() - t
        ari = float(np.mean([meshseq.adjusted_rand_index(r.labels[k], truth) for k, truth in enumerate(parts)]))
        ok, off = judge(r, parts[0], starts)
        total += len(starts)
        within += ok
        aris.append(ari)
        print(f"{label} seed {seed:2d}  {dt:5.2f} s  ARI {ari:.4f}  {len(r.final_clusters):2d} clusters  off: {off}",
              flush=True)
    print(f"{label}: mean ARI {np.mean(aris):.4f}, start frames within one {within} of {total}\n")


def dynamic(seeds: int) -> None:
    for noise in (0.0, 0.001):
        made = ((seed, seq.frames, [seq.parts], seq.starts)
                for seed in range(seeds) for seq in [synthetic.quadruped(noise=noise, seed=seed)])
        run(f"noise {noise:.3%}", made)


def registered(seeds: int) -> None:
    made = ((seed, seq.frames, seq.parts, seq.starts) for seed in range(seeds)
            for seq in [synthetic.decimated(synthetic.quadruped(vertices=8000, seed=seed), 4000, 0.25, seed)])
    run("registered (matching included)", made)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--registered", action="store_true", help="decimated frames, matched by CPD, instead")
    ap.add_argument("--seeds", type=int, default=None, help="gallops (default 12, registered 6)")
    args = ap.parse_args()
    warnings.simplefilter("ignore")
    if args.registered:
        registered(args.seeds or 6)
    else:
        dynamic(args.seeds or 12)
    print(f"peak memory {peak_rss_mb():.0f} MB")


if __name__ == "__main__":
    main()
