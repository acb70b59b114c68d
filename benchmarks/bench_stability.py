"""How much the segmentation of a dynamic mesh moves when its input changes in ways that should
not matter: rotated, translated, scaled, its vertices listed in another order, or every
coordinate perturbed at the level of rounding (relative 1e-14, as re-exporting the frames might).

For the horse gallop (when ../shared/data is there) and generated sequences (clean tubes and
quadrupeds), each variant is segmented with the defaults and compared with the original: the
cluster count, the adjusted Rand index of the frame-0 labels (in the original's vertex order),
and t_static (input units over the original's: the data-derived threshold itself moving).
A greedy segmentation decides at thresholds and at ties; on noise-free data many such
decisions sit close to a threshold, and a change of the last bits can turn one, then the
clusters grown after it. This measures how far that goes; no figure is asserted.

    python benchmarks/bench_stability.py [--draws 4]
"""

from __future__ import annotations

import argparse
import glob
import os
import time

import meshseq
import numpy as np
from common import data_dir
from meshseq import synthetic
from meshseq.io.frames import FrameSource


def variants(frames: list, draws: int, rng: np.random.Generator):
    """(name, frames, order, scale): the variants of frames; order maps each variant vertex to the
    original one (None: the same order); scale: of the coordinates against the original's."""
    q = np.linalg.qr(rng.normal(size=(3, 3)))[0]
    R = q * np.sign(np.linalg.det(q))
    yield "rotated", [(V @ R.T, F) for V, F in frames], None, 1.0
    yield "translated by 10 diagonals", [(V + 10.0 * np.ptp(frames[0][0], axis=0), F) for V, F in frames], None, 1.0
    yield "scaled by 1000", [(V * 1000.0, F) for V, F in frames], None, 1000.0
    perm = rng.permutation(len(frames[0][0]))
    inverse = np.argsort(perm)
    yield "vertices reordered", [(V[perm], inverse[F]) for V, F in frames], perm, 1.0
    for d in range(draws):
        yield f"perturbed 1e-14 ({d + 1})", [(V * (1.0 + 1e-14 * rng.standard_normal(V.shape)), F)
                                            for V, F in frames], None, 1.0


def report(name: str, frames: list, draws: int, seed: int) -> list[float]:
    base = meshseq.segment(frames)
    ts = base.parameters["t_static"]
    print(f"{name}: {len(base.final_clusters)} clusters, t_static {ts:.4g}")
    aris = []
    for label, fr, order, scale in variants(frames, draws, np.random.default_rng(seed)):
        t = time.perf_counter()
        r = meshseq.segment(fr)
        labels = r.labels[0] if order is None else r.labels[0][np.argsort(order)]
        ari = meshseq.adjusted_rand_index(labels, base.labels[0])
        aris.append(ari)
        print(f"    {label:<28} {len(r.final_clusters):3d} clusters, ARI {ari:.4f}, "
              f"t_static x {r.parameters['t_static'] / scale / ts:.4f}, {time.perf_counter() - t:.1f} s")
    return aris


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--draws", type=int, default=4, help="perturbed copies of each sequence")
    args = ap.parse_args()
    every = []
    d = data_dir("horse-gallop")
    if d is not None:
        src = FrameSource(sorted(glob.glob(os.path.join(d, "*.obj"))))
        every += report("horse gallop", [src.mesh(k) for k in range(len(src))], args.draws, 0)
    for s in range(2):
        seq = synthetic.articulated_tube(seed=s, parts=5, frames=12, vertices=4000)
        every += report(f"clean tube, seed {s}", seq.frames, args.draws, s)
    for s in range(2):
        every += report(f"clean quadruped, seed {s}", synthetic.quadruped(seed=s).frames, args.draws, s)
    print(f"all variants: ARI against the original {np.min(every):.4f} at lowest, {np.mean(every):.4f} on average; "
          f"{sum(a == 1.0 for a in every)} of {len(every)} the same partition")


if __name__ == "__main__":
    main()
