"""A fixed set of registered sequences, matched once and segmented again: what a change to the
segmentation does on them, in minutes, and whether it computes the same thing.

The set: generated unconstrained tubes (`unconstrained_tube`: 10 frames of 3000 vertices, seeds
0-5 clean and 0-3 at noise 0.1 % of the diagonal; 16 frames, 5 parts turning 6 degrees a frame,
seeds 0-1; 40 frames at noise 0.1 %, seeds 0-1), quadrupeds decimated on their own (12 frames,
seeds 0-1), and, when ../shared/data is there, the horse gallop with every frame decimated on its
own to 2600-4700 vertices (decimations 7-10: the paper's Fig. 8), the camel and the gears. Each
is matched with the defaults into DIR/<name> the first time (about 8 minutes for all) and
reused after. Each is then segmented with the defaults, and printed: its clusters, the wall time
of segmenting, a checksum of every frame's labels (the same checksum, the same labels: a change
meant to compute the same thing must keep all of them), and the adjusted Rand index per frame,
averaged, against the truth (generated) or against the dynamic horse's segmentation carried to
the decimated vertices; for generated sequences also the start frames of the cluster holding
most of each part against the truth.

    python benchmarks/bench_saved_matchings.py --cache DIR [--only NAME ...]
"""

from __future__ import annotations

import argparse
import glob
import hashlib
import os
import pickle
import time

import meshseq
import numpy as np
from common import data_dir, decimated_frames, majority_clusters
from meshseq import synthetic
from meshseq.io.frames import FrameSource
from meshseq.matching.options import MatchOptions
from meshseq.matching.sequence import match_sequence
from meshseq.synthetic.sequence import decimated


def _generated(seq):
    return seq.frames, {"parts": seq.parts, "starts": seq.starts}


def _files(name: str, pattern: str):
    d = data_dir(name)
    if d is None:
        return None
    src = FrameSource(sorted(glob.glob(os.path.join(d, pattern))))
    return [src.mesh(k) for k in range(len(src))], {}


def _horse(seed: int):
    d = data_dir("horse-gallop")
    if d is None:
        return None
    src = FrameSource(sorted(glob.glob(os.path.join(d, "*.obj"))))
    full = [src.mesh(k) for k in range(len(src))]
    frames, origs = decimated_frames(full, seed)
    return frames, {"origs": origs}


def sequences() -> dict:
    """name -> a function making (frames, truth) (None when its data is missing)."""
    tube = synthetic.unconstrained_tube
    out = {}
    for s in range(6):
        out[f"tube10_s{s}"] = lambda s=s: _generated(tube(frames=10, vertices=3000, seed=s))
    for s in range(4):
        out[f"tube10_noise_s{s}"] = lambda s=s: _generated(tube(frames=10, vertices=3000, seed=s, noise=0.001))
    for s in range(2):
        out[f"tube16_5parts_s{s}"] = lambda s=s: _generated(
            tube(frames=16, vertices=3000, seed=s, parts=5, angle_step=np.radians(6.0)))
    for s in range(2):
        out[f"tube40_noise_s{s}"] = lambda s=s: _generated(tube(frames=40, vertices=3000, seed=s, noise=0.001))
    for s in range(2):
        out[f"quadruped_s{s}"] = lambda s=s: _generated(
            decimated(synthetic.quadruped(frames=12, vertices=8000, seed=s), 3000, 0.25, s))
    for s in range(7, 11):
        out[f"horse_decimated_{s}"] = lambda s=s: _horse(s)
    out["camel"] = lambda: _files("camel-gallop-decimated", "*.off")
    out["gears"] = lambda: _files("tvm-gears", "*.obj")
    return out


def matched(name: str, make, cache: str):
    """(frames, truth, matching folder), made in cache/name unless it is there; None when the
    sequence's data is missing."""
    folder = os.path.join(cache, name)
    path = os.path.join(folder, "sequence.pkl")
    if os.path.exists(path):
        with open(path, "rb") as f:
            frames, truth = pickle.load(f)
        return frames, truth, os.path.join(folder, "m")
    made = make()
    if made is None:
        return None
    frames, truth = made
    os.makedirs(folder, exist_ok=True)
    t = time.perf_counter()
    match_sequence(FrameSource(frames), MatchOptions(), os.path.join(folder, "m"))
    print(f"  {name}: matched in {time.perf_counter() - t:.1f} s", flush=True)
    with open(path, "wb") as f:
        pickle.dump((frames, truth), f)
    return frames, truth, os.path.join(folder, "m")


def dynamic_horse_labels() -> np.ndarray | None:
    """The dynamic horse's frame-0 labels with the defaults, segmented by this build (about 2 s):
    the reference moves with the code, so it is not kept with the matchings."""
    d = data_dir("horse-gallop")
    if d is None:
        return None
    return meshseq.segment(sorted(glob.glob(os.path.join(d, "*.obj")))).labels[0]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cache", required=True, help="where the matchings are kept and reused")
    ap.add_argument("--only", nargs="*", help="these sequences only (names as printed)")
    args = ap.parse_args()
    os.makedirs(args.cache, exist_ok=True)
    horse = None
    total = 0.0
    for name, make in sequences().items():
        if args.only and name not in args.only:
            continue
        got = matched(name, make, args.cache)
        if got is None:
            print(f"{name}: no data (../shared/data), skipped")
            continue
        frames, truth, folder = got
        t = time.perf_counter()
        r = meshseq.segment(frames, matching=folder)
        wall = time.perf_counter() - t
        total += wall
        checksum = hashlib.md5(b"".join(np.ascontiguousarray(l).tobytes() for l in r.labels)).hexdigest()[:10]
        line = f"{name}: {len(r.final_clusters)} clusters, {wall:.1f} s, labels {checksum}"
        if "origs" in truth:
            if horse is None:
                horse = dynamic_horse_labels()
            ari = np.mean([meshseq.adjusted_rand_index(r.labels[k], horse[o]) for k, o in enumerate(truth["origs"])])
            line += f", ARI against the dynamic horse {ari:.4f}"
        elif "parts" in truth:
            ari = np.mean([meshseq.adjusted_rand_index(r.labels[k], p) for k, p in enumerate(truth["parts"])])
            got_starts = [c["first_frame"] for c in majority_clusters(r, truth["parts"][0], len(truth["starts"]))]
            within = sum(abs(a - b) <= 1 for a, b in zip(got_starts, truth["starts"]))
            line += f", ARI {ari:.4f}, start frames {got_starts} (truth {truth['starts']}, {within} within one)"
        print(line, flush=True)
    print(f"segmenting in all: {total:.1f} s")


if __name__ == "__main__":
    main()
