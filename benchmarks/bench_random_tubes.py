"""Generated unconstrained tubes of random shape and motion against their truth: how the defaults
hold on sequences no constant was measured on.

Each tube draws, from a seeded generator: 3-6 parts, 8, 12 or 16 frames, 2000-4000 vertices, noise
0, 0.1 % or 0.2 % of the diagonal, the frames at which the stretch, the turn and the bends start
(every part starts moving before the last frame), the stretch rate (4-10 % a frame), the angle a
frame (5-12 degrees) and the relief of the surface (0.1-0.3). Every frame is meshed on its own
(`unconstrained_tube`), matched by CPD with the defaults and segmented with the defaults. Printed
per tube: its draw, the adjusted Rand index per frame (mean and lowest frame), the clusters, the
start frame and kind of the cluster holding most of each part against the truth, and the wall
time of matching and of segmenting; then the means.

    python benchmarks/bench_random_tubes.py [--count 10] [--seed 1] [--cache DIR] [--dynamic]

--dynamic segments the same draws as dynamic meshes instead (`articulated_tube` at the same
resolution, no registration): the case of the dynamic-mesh issue. --cache keeps each tube's matching (and the tube) in DIR/<seed>_<i>, and reuses it on the next run:
a change to the segmentation alone is then measured in seconds. Needs no ../shared data.
"""

from __future__ import annotations

import argparse
import os
import pickle
import resource
import tempfile
import time

import meshseq
import numpy as np
from common import majority_clusters
from meshseq import synthetic
from meshseq.io.frames import FrameSource
from meshseq.matching.pair import MatchOptions
from meshseq.matching.sequence import match_sequence


def draw(rng: np.random.Generator) -> tuple[dict, int]:
    """One tube's keyword arguments for unconstrained_tube, and its vertex count. Part k >= 3
    bends from bend_start + 2 (k - 3) (articulated_tube), so parts are dropped until every part
    starts by the last step."""
    frames = int(rng.choice([8, 12, 16]))
    parts = int(rng.integers(3, 7))
    while parts > 3 and 2 + 2 * (parts - 4) > frames - 2:
        parts -= 1
    last = frames - 2  # the first frame of the last step
    bend_hi = max(2, last - 2 * (parts - 4)) if parts > 3 else last
    kw = dict(frames=frames, parts=parts, noise=float(rng.choice([0.0, 0.001, 0.002])),
              stretch_start=int(rng.integers(1, last + 1)), rotate_start=int(rng.integers(1, last + 1)),
              bend_start=int(rng.integers(2, bend_hi + 1)), stretch_rate=float(rng.uniform(0.04, 0.1)),
              angle_step=float(np.radians(rng.uniform(5.0, 12.0))), relief=float(rng.uniform(0.1, 0.3)),
              seed=int(rng.integers(100, 1000)))
    return kw, int(rng.choice([2000, 3000, 4000]))


def matched(kw: dict, vertices: int, folder: str, dynamic: bool = False) -> tuple[object, float]:
    """The tube and its matching in `folder` (made there unless it is already), and the matching's
    wall time (0 when reused). dynamic: the dynamic mesh of the draw, which needs no matching."""
    if dynamic:
        return synthetic.articulated_tube(vertices=vertices, **kw), 0.0
    path = os.path.join(folder, "tube.pkl")
    if os.path.exists(path):
        with open(path, "rb") as f:
            return pickle.load(f), 0.0
    seq = synthetic.unconstrained_tube(vertices=vertices, **kw)
    t = time.perf_counter()
    match_sequence(FrameSource(seq.frames), MatchOptions(), os.path.join(folder, "m"))
    wall = time.perf_counter() - t
    with open(path, "wb") as f:
        pickle.dump(seq, f)
    return seq, wall


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--count", type=int, default=10, help="tubes drawn")
    ap.add_argument("--seed", type=int, default=1, help="seed of the draws")
    ap.add_argument("--cache", help="keep and reuse the matchings in this folder")
    ap.add_argument("--dynamic", action="store_true", help="the draws as dynamic meshes")
    args = ap.parse_args()
    rng = np.random.default_rng(args.seed)
    aris, lowest, starts, parts, kinds, tubes_kinds = [], [], 0, 0, 0, 0
    match_wall = seg_wall = 0.0
    with tempfile.TemporaryDirectory(prefix="bench-random-") as scratch:
        for i in range(args.count):
            kw, vertices = draw(rng)
            folder = os.path.join(args.cache or scratch, f"{args.seed}_{i}")
            os.makedirs(folder, exist_ok=True)
            seq, mw = matched(kw, vertices, folder, args.dynamic)
            t = time.perf_counter()
            r = meshseq.segment(seq.frames, matching="auto" if args.dynamic else os.path.join(folder, "m"))
            sw = time.perf_counter() - t
            truth = [seq.parts] * len(seq.frames) if args.dynamic else seq.parts
            per = [meshseq.adjusted_rand_index(r.labels[k], truth[k]) for k in range(len(seq.frames))]
            found = majority_clusters(r, truth[0], len(seq.starts))
            got = [c["first_frame"] for c in found]
            ok = sum(abs(a - b) <= 1 for a, b in zip(got, seq.starts))
            kd = sum(c["kind"] == k for c, k in zip(found, seq.kinds))
            aris.append(float(np.mean(per)))
            lowest.append(float(np.min(per)))
            starts += ok
            parts += len(seq.starts)
            kinds += kd
            tubes_kinds += kd == len(seq.kinds)
            match_wall += mw
            seg_wall += sw
            draw_text = ", ".join(f"{k} {v:.3g}" if isinstance(v, float) else f"{k} {v}" for k, v in kw.items())
            print(f"tube {args.seed}_{i} ({draw_text}, {vertices} vertices):\n"
                  f"    ARI {aris[-1]:.3f} (lowest frame {lowest[-1]:.3f}), {len(r.final_clusters)} clusters for "
                  f"{len(seq.kinds)} parts, start frames {got} (truth {seq.starts}, {ok} within one), kinds "
                  f"{'/'.join(c['kind'][:3] for c in found)} (truth {'/'.join(k[:3] for k in seq.kinds)}), "
                  f"matching {mw:.1f} s, segmenting {sw:.1f} s", flush=True)
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"{args.count} tubes (seed {args.seed}): mean ARI per frame {np.mean(aris):.4f} (lowest tube "
          f"{np.min(aris):.3f}, lowest frame {np.min(lowest):.3f}; {sum(a >= 0.9 for a in aris)} of {args.count} "
          f"at 0.90 or more), start frames within one {starts} of {parts}, parts of their kind {kinds} of {parts} "
          f"(every part on {tubes_kinds} of {args.count} tubes); matching {match_wall:.1f} s, segmenting "
          f"{seg_wall:.1f} s; peak memory of this process {peak:.0f} MB")


if __name__ == "__main__":
    main()
