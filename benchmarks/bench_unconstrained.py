"""Generated unconstrained sequences against their truth: the figure the unconstrained issue asks for.

For seeds 0..N-1, `unconstrained_tube(frames=10, vertices=3000, seed)` (every frame meshed on
its own, vertex counts alternating about 25 % apart) is matched and segmented with the
defaults, and compared with the truth: the adjusted Rand index of every frame's labels
(averaged over the frames), the start frame and kind of the cluster holding most of each part,
the cluster count and the wall time (matching on both cores, then segmenting). Side by side,
the same with `--patch 0 --no-predict` (CPD alone, as the paper), and with --rest the same without the
pass that registers every pair again from the motion before it (`--no-predict`).
Needs no ../shared data.

    python benchmarks/bench_unconstrained.py [--seeds 6] [--first-seed 0] [--skip-plain] [--rest] [--noise 0.001] [--pairs]
                                             [--frames 10] [--all-roughness]

--noise adds Gaussian noise of that fraction of the diagonal to every coordinate of the
full-resolution sequence before it is decimated (the generator's noise). --pairs also prints
how well the matching itself follows each part: the mean distance of the matched displacements
from the true ones, per part (fraction of the diagonal, over the pairs), and how much of the
stretched part's stretch the matching recovers: per pair after the stretch starts, the slope of
the matched displacement along the tube against the position along it, over the true slope
(1: all of it; 0: the part moved as one rigid piece). --frames N makes the tubes N frames long
with the same motion in all: each frame moves N / 10 times less, and every part starts at the
same fraction of the sequence (a capture at a higher frame rate); each line then also gives the
whole-sequence splits made and those the relaxation after them took back (undone).
--all-roughness adds a run whose smoothing is decided on the roughness of every pair instead of
ROUGHNESS_PAIRS of them (matching/sequence.py): the peer of that sample, its time and labels.
"""

from __future__ import annotations

import argparse
import tempfile
import time

import meshseq
import meshseq.matching.sequence as matching_sequence
import numpy as np
from common import majority_clusters
from meshseq import synthetic
from meshseq.io.frames import FrameSource
from meshseq.matching.pair import MatchOptions
from meshseq.matching.sequence import match_sequence


def pair_errors(seq, store, truth) -> tuple[np.ndarray, float]:
    """Per part, the mean distance of the matched displacements from the true ones over the
    pairs (fraction of the diagonal); the mean, over the pairs in which part 1 stretches, of the
    slope of the matched x displacement against x over part 1, over the true slope. truth: the
    noise-free full-resolution sequence."""
    V0 = seq.frames[0][0]
    diag = float(np.linalg.norm(V0.max(0) - V0.min(0)))
    parts = len(seq.kinds)
    error, recovered = np.zeros(parts), []
    for i in range(len(seq.frames) - 1):
        o, part = seq.original[i], seq.parts[i]
        X = truth.frames[i][0][o]
        true = truth.frames[i + 1][0][o] - X
        D = store.displacement(i)
        off = np.linalg.norm(D - true, axis=1) / diag
        error += [off[part == p].mean() for p in range(parts)]
        s = part == 1
        slope = np.polyfit(X[s, 0], true[s, 0], 1)[0]
        if slope > 1e-3:
            recovered.append(np.polyfit(X[s, 0], D[s, 0], 1)[0] / slope)
    return error / (len(seq.frames) - 1), float(np.mean(recovered))


def tube(frames: int, seed: int, vertices: int, noise: float = 0.0, registered: bool = True):
    """The generated tube of `frames` frames with the motion of the default 10 (module doc)."""
    slower = frames / 10
    kw = dict(frames=frames, seed=seed, noise=noise, stretch_rate=0.08 / slower, angle_step=np.radians(9.0) / slower,
              stretch_start=round(2 * slower), rotate_start=round(4 * slower), bend_start=round(6 * slower))
    return (synthetic.unconstrained_tube(vertices=vertices, **kw) if registered
            else synthetic.articulated_tube(vertices=2 * vertices, **kw))


def run(seq, options: MatchOptions, truth=None, every_roughness: bool = False) -> dict:
    t = time.perf_counter()
    sample = matching_sequence.ROUGHNESS_PAIRS
    with tempfile.TemporaryDirectory(prefix="bench-match-") as folder:
        matching_sequence.ROUGHNESS_PAIRS = len(seq.frames) if every_roughness else sample
        try:
            store = match_sequence(FrameSource(seq.frames), options, folder)
        finally:
            matching_sequence.ROUGHNESS_PAIRS = sample
        r = meshseq.segment(seq.frames, matching=folder)
        wall = time.perf_counter() - t
        pairs = pair_errors(seq, store, truth) if truth is not None else None
    ari = np.mean([meshseq.adjusted_rand_index(r.labels[k], seq.parts[k]) for k in range(len(seq.frames))])
    found = majority_clusters(r, seq.parts[0], len(seq.starts))
    starts, kinds = [c["first_frame"] for c in found], [c["kind"] for c in found]
    splits = r.document["splits"]
    return {"ari": ari, "starts": starts, "kinds": kinds, "clusters": len(r.final_clusters), "wall": wall,
            "pairs": pairs, "splits": (sum(not s["undone"] for s in splits), sum(s["undone"] for s in splits))}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seeds", type=int, default=6)
    ap.add_argument("--first-seed", type=int, default=0)
    ap.add_argument("--skip-plain", action="store_true", help="no --patch 0 run")
    ap.add_argument("--rest", action="store_true", help="also without the start from the motion before (--no-predict)")
    ap.add_argument("--noise", type=float, default=0.0, help="noise, a fraction of the diagonal")
    ap.add_argument("--frames", type=int, default=10, help="frames a tube, the same motion in all")
    ap.add_argument("--all-roughness", action="store_true", help="also a run reading every pair's roughness")
    ap.add_argument("--pairs", action="store_true", help="also the matching's error per part and the stretch it recovers")
    args = ap.parse_args()
    modes = ([("patches", MatchOptions(), False)]
             + ([("every pair's roughness", MatchOptions(), True)] if args.all_roughness else [])
             + ([("from rest", MatchOptions(predict=False), False)] if args.rest else [])
             + ([] if args.skip_plain else [("CPD alone", MatchOptions(patch=0.0, predict=False), False)]))
    totals = {name: [] for name, *_ in modes}
    starts = {name: 0 for name, *_ in modes}
    kinds = {name: 0 for name, *_ in modes}
    recovered = {name: [] for name, *_ in modes}
    walls = {name: 0.0 for name, *_ in modes}
    seeds = range(args.first_seed, args.first_seed + args.seeds)
    for seed in seeds:
        seq = tube(args.frames, seed, 3000, args.noise)
        truth = tube(args.frames, seed, 3000, registered=False) if args.pairs else None
        for name, options, every in modes:
            m = run(seq, options, truth, every)
            totals[name].append(m["ari"])
            exact = sum(abs(a - b) <= 1 for a, b in zip(m["starts"], seq.starts))
            starts[name] += exact
            kinds[name] += m["kinds"] == seq.kinds
            walls[name] += m["wall"]
            print(f"seed {seed} {name:9s}: ARI {m['ari']:.3f}, {m['clusters']} clusters, start frames "
                  f"{m['starts']} (truth {seq.starts}, {exact}/{len(seq.starts)} within one), kinds "
                  f"{'/'.join(k[:3] for k in m['kinds'])} (truth {'/'.join(k[:3] for k in seq.kinds)}), "
                  f"{m['wall']:.1f} s"
                  + (f", splits {m['splits'][0]} made, {m['splits'][1]} undone" if args.frames != 10 else ""))
            if m["pairs"] is not None:
                error, got = m["pairs"]
                recovered[name].append(got)
                print(f"    matching: mean error per part {' / '.join(f'{100 * e:.3f}' for e in error)} % of the "
                      f"diagonal, stretch recovered {got:.2f}")
    for name, scores in totals.items():
        print(f"{name}: mean ARI per frame over seeds {seeds[0]}-{seeds[-1]}: {np.mean(scores):.4f} "
              f"(lowest {np.min(scores):.3f}), start frames within one {starts[name]} of {4 * len(seeds)}, "
              f"every part of its kind on {kinds[name]} of {len(seeds)}"
              + (f", stretch recovered {np.mean(recovered[name]):.2f}" if recovered[name] else ""))
    names = list(totals)
    for other in names[1:]:
        print(f"ratio of means, patches / {other}: {np.mean(totals['patches']) / np.mean(totals[other]):.3f}; "
              f"wall {walls['patches']:.1f} s / {walls[other]:.1f} s = {walls['patches'] / walls[other]:.2f}")


if __name__ == "__main__":
    main()
