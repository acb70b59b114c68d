"""Probe of the kind test on the frames' surfaces (SurfaceKinds), read without its sampling: does
it tell a registered sequence's stretched part from its rigid ones, where the tracked positions
cannot?

The registered kind tests (SequenceKinds, docs/method.md) fit a rigid motion and a uniaxial
stretch from frame 0 to the *tracked* positions of frame f, which carry the tracking's error and
follow only part of a stretch (the matching flattens it). Here, for every final cluster of the
default segmentation, both models are fitted from the cluster's frame-0 vertices onto frame f's
own surface: Levenberg-Marquardt on point-to-plane distances (closest points from CGAL's AABB
tree, SurfaceQueries), started from the fit to the tracked positions, so the tracking only
gives the start. Printed per cluster: its kind as segmented, its size, the ratio of the two
models' squared distances to the surface summed over the frames (stretch over rigid: the
kind tests ask at most a quarter), the stretch s at the frame where it is furthest from 1,
the rigid fit's largest RMS distance over t_transf, and the time of all the fits.

    python benchmarks/probe_surface_kinds.py [--seeds 0,1] [--noise 0,0.001] [--real]

--real adds the horse gallop decimated at random (decimation 7, as bench_matching), the camel
and the gears from ../shared/data when present. Needs no ../shared data otherwise. The fits
use numerical Jacobians, every vertex and every frame: a probe of what the statistic separates,
not of what it costs (SurfaceKinds fits at most 100 vertices and 12 frames, in C++).
"""

from __future__ import annotations

import argparse
import glob
import os
import tempfile
import time

import meshseq
import numpy as np
from bench_unconstrained import tube
from common import data_dir, decimated_frames
from meshseq import _core
from meshseq.io.frames import FrameSource
from meshseq.matching.pair import MatchOptions
from meshseq.matching.sequence import match_sequence
from meshseq.matching.store import MatchDir
from meshseq.tracking import tracks


def rotation(w: np.ndarray) -> np.ndarray:
    """The rotation by |w| about w (Rodrigues)."""
    angle = float(np.linalg.norm(w))
    if angle < 1e-12:
        return np.eye(3)
    k = w / angle
    K = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return np.eye(3) + np.sin(angle) * K + (1.0 - np.cos(angle)) * K @ K


def moved(p: np.ndarray, X: np.ndarray, c: np.ndarray, stretch: bool) -> np.ndarray:
    """X under parameters p: rotation vector p[:3], translation p[3:6]; with stretch, log s p[6]
    and the axis's polar angles p[7:9]: x -> R (I + (s - 1) a a^T)(x - c) + c + t."""
    Xc = X - c
    with np.errstate(over="ignore", invalid="ignore"):  # a trial step may blow up: at() refuses it
        if stretch:
            a = np.array([np.sin(p[7]) * np.cos(p[8]), np.sin(p[7]) * np.sin(p[8]), np.cos(p[7])])
            Xc = Xc + (np.exp(p[6]) - 1.0) * np.outer(Xc @ a, a)
        return Xc @ rotation(p[:3]).T + c + p[3:6]


def start(m: dict, c: np.ndarray, stretch: bool) -> np.ndarray:
    """The parameters of moved() for a fit_rigid / fit_stretch result m (y = L x + b)."""
    R = np.asarray(m["rotation"])
    angle = np.arccos(np.clip((np.trace(R) - 1.0) / 2.0, -1.0, 1.0))
    p = np.zeros(9)
    if angle > 1e-9:
        p[:3] = angle / (2.0 * np.sin(angle)) * np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    p[3:6] = np.asarray(m["linear"]) @ c + np.asarray(m["translation"]) - c
    if stretch:
        a = np.asarray(m["axis"], float)
        a /= np.linalg.norm(a)
        p[6] = np.log(max(m["stretch"], 1e-3))
        p[7], p[8] = np.arccos(np.clip(a[2], -1.0, 1.0)), np.arctan2(a[1], a[0])
    return p


def surface_fit(X: np.ndarray, tracked: np.ndarray, surface, stretch: bool, iterations: int = 15):
    """The model (rigid, or the uniaxial stretch) moving X onto `surface` (SurfaceQueries),
    from the fit X -> tracked: returns (parameters, mean squared distance to the surface)."""
    c = X.mean(0)
    p = start((_core.fit_stretch if stretch else _core.fit_rigid)(X, tracked), c, stretch)
    n = 9 if stretch else 6

    def at(q):
        Y = moved(q, X, c, stretch)
        if not np.all(np.isfinite(Y)):
            return np.inf, None, None, None
        Q, N, _ = surface.closest(Y)
        return float((((Y - Q) * N).sum(1) ** 2).mean()), Q, N, Y

    cost, Q, N, Y = at(p)
    damping = 1e-3
    for _ in range(iterations):
        r = ((Y - Q) * N).sum(1)
        J = np.empty((len(X), n))
        for j in range(n):
            dp = np.zeros(9)
            dp[j] = 1e-7
            J[:, j] = (((moved(p + dp, X, c, stretch) - Q) * N).sum(1) - r) / 1e-7
        A, g = J.T @ J, J.T @ r
        for _ in range(6):
            step = np.linalg.solve(A + damping * (np.diag(np.diag(A)) + 1e-12 * np.eye(n)), -g)
            q = p.copy()
            q[:n] += step
            c2, Q2, N2, Y2 = at(q)
            if c2 < cost:
                p, cost, Q, N, Y = q, c2, Q2, N2, Y2
                damping = max(damping / 3.0, 1e-7)
                break
            damping *= 4.0
        else:
            break
    return p, float(((Y - Q) ** 2).sum(1).mean())


def probe(name: str, frames: list, truth: np.ndarray | None = None) -> None:
    """Match and segment `frames` with the defaults, then print every final cluster's figures."""
    with tempfile.TemporaryDirectory(prefix="probe-match-") as folder:
        store = match_sequence(FrameSource(frames), MatchOptions(), folder)
        r = meshseq.segment(frames, matching=folder)
        store = MatchDir.open(folder)
        labels = r.labels[0]
        t_transf = r.document["parameters"]["t_transf"]
        kinds = {c["id"]: c["kind"] for c in r.clusters if c["final"]}
        V0 = frames[0][0]
        figures = {c: {"rigid": 0.0, "stretch": 0.0, "worst": 0.0, "s": 1.0} for c in kinds}
        t = time.perf_counter()
        for f, track in enumerate(tracks(store, len(V0))):
            if f == 0:
                continue
            V, F = frames[f]
            surface = _core.SurfaceQueries(V, F)
            X = V[track]
            for c, fig in figures.items():
                s = labels == c
                _, rigid = surface_fit(V0[s], X[s], surface, False)
                p, stretch = surface_fit(V0[s], X[s], surface, True)
                fig["rigid"] += rigid
                fig["stretch"] += stretch
                fig["worst"] = max(fig["worst"], np.sqrt(rigid))
                if abs(np.exp(p[6]) - 1.0) > abs(fig["s"] - 1.0):
                    fig["s"] = float(np.exp(p[6]))
        wall = time.perf_counter() - t
    ari = "" if truth is None else f", ARI per frame {np.mean([meshseq.adjusted_rand_index(r.labels[k], truth[k]) for k in range(len(frames))]):.3f}"
    print(f"{name}: {len(kinds)} clusters{ari}, surface fits {wall:.1f} s")
    for c, fig in figures.items():
        print(f"    cluster {c:4d} {kinds[c]:9s} {int((labels == c).sum()):5d} vertices: stretch / rigid "
              f"{fig['stretch'] / fig['rigid']:.2f}, s {fig['s']:.2f}, rigid RMS at most "
              f"{fig['worst'] / t_transf:.2f} x t_transf")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seeds", default="0,1", help="generated tube seeds, comma-separated")
    ap.add_argument("--noise", default="0,0.001", help="noise levels (fractions of the diagonal), comma-separated")
    ap.add_argument("--real", action="store_true", help="also the decimated horse, the camel and the gears")
    args = ap.parse_args()
    for noise in [float(x) for x in args.noise.split(",")]:
        for seed in [int(x) for x in args.seeds.split(",")]:
            seq = tube(10, seed, 3000, noise)
            probe(f"tube seed {seed}, noise {noise:g} (truth: static/stretched/rigid/rigid)", seq.frames, seq.parts)
    if not args.real:
        return
    horse = data_dir("horse-gallop")
    if horse:
        full = [_core.read_mesh(f) for f in sorted(glob.glob(os.path.join(horse, "*.obj")))]
        probe("horse gallop, decimation 7", decimated_frames(full, 7)[0])
    for name, pattern in (("camel", "camel-gallop-decimated/*.off"), ("gears", "tvm-gears/*.obj")):
        d = data_dir(pattern.split("/")[0])
        if d:
            probe(name, [_core.read_mesh(f) for f in sorted(glob.glob(os.path.join(d, pattern.split("/")[1])))])


if __name__ == "__main__":
    main()
