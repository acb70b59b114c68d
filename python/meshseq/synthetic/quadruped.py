"""A four-legged figure that gallops: a branching surface, swinging parts, known truth.

quadruped() builds one closed surface, the smooth union of twelve capsules (a body, a neck, a
head, a tail, and an upper and a lower segment for each leg) with bumps on it, so that no part
is a plain cylinder (a registration cannot tell a slide along a featureless one from no motion),
meshed by marching tetrahedra and decimated. Each vertex belongs to its nearest capsule. The
parts move as a kinematic tree rooted at the body, which never moves:

    neck, head, each upper and lower leg   swing about a horizontal axis through the joint
                                           with their parent, angle A sin(2 pi (t - s) / P)
                                           from their own start s (0 before)
    tail                                   stretches uniformly along itself from its start

The seed draws every start (steps 1 .. frames / 2), swing amplitude (0.25-0.5 rad, either
sign) and period (6-12 frames), so a lower leg can start before or after its upper leg, and
every swing turns back within the sequence: a part's motion relative to its parent stops for a
moment at each end of its swing. The truth is as for the tube (tube.py): the part of every
vertex, each part's kind, and the step at which its motion first differs from its parent's.
"""

from __future__ import annotations

import numpy as np

from .isosurface import isosurface
from .sequence import SyntheticSequence, about, first_steps, posed, rotation

# name, joint (the end nearer the body), far end, radius, parent (index), kind
_BONES = [
    ("body", (-1.0, 0.0, 0.0), (1.0, 0.0, 0.0), 0.35, None, "static"),
    ("neck", (0.9, 0.0, 0.15), (1.35, 0.0, 0.75), 0.15, 0, "rigid"),
    ("head", (1.35, 0.0, 0.75), (1.8, 0.0, 0.55), 0.17, 1, "rigid"),
    ("tail", (-1.0, 0.0, 0.1), (-1.9, 0.0, -0.35), 0.13, 0, "stretched"),
]
for _x, _side in ((0.7, "f"), (-0.7, "h")):
    for _y, _lr in ((0.2, "l"), (-0.2, "r")):
        _up = len(_BONES)
        _BONES += [(f"{_side}{_lr}_upper", (_x, _y, -0.2), (_x, _y, -0.85), 0.12, 0, "rigid"),
                   (f"{_side}{_lr}_lower", (_x, _y, -0.85), (_x, _y, -1.5), 0.09, _up, "rigid")]
PART_NAMES = [b[0] for b in _BONES]


def _segment_distance(P: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    ab = b - a
    t = np.clip(((P - a) @ ab) / (ab @ ab), 0.0, 1.0)
    return np.linalg.norm(P - (a + t[:, None] * ab), axis=1)


def quadruped(frames: int = 16, vertices: int = 6000, noise: float = 0.0, seed: int = 0,
              relief: float = 0.03, carry: float = 0.0) -> SyntheticSequence:
    """A dynamic mesh of `frames` frames and about `vertices` vertices; see the module doc.

    noise: Gaussian, independent per vertex and frame, sigma = noise x frame 0's bounding-box
    diagonal; relief: the bumps' amplitude (the body's radius is 0.35); seed: the motions, the
    noise and the decimation; carry: how far the whole figure moves forward (along x) a frame,
    in body lengths (0: the body stays still, and is static; else it is rigid from step 0).
    Parts are numbered as PART_NAMES.
    """
    g = np.random.default_rng(1000 + seed)
    motion = []  # per part: (start, amplitude or stretch a step, period)
    for *_, kind in _BONES:
        if kind == "rigid":
            motion.append((int(g.integers(1, frames // 2 + 1)), float(g.choice([-1, 1]) * g.uniform(0.25, 0.5)),
                           int(g.integers(6, 13))))
        elif kind == "stretched":
            motion.append((int(g.integers(1, max(2, frames // 2))), float(g.uniform(0.03, 0.07)), 0))
        else:
            motion.append((0, 0.0, 0))
    A = [np.array(b[1]) for b in _BONES]
    B = [np.array(b[2]) for b in _BONES]
    radius = [b[3] for b in _BONES]

    def capsules(P):
        return np.stack([_segment_distance(P, A[i], B[i]) - radius[i] for i in range(len(_BONES))], 1)

    def body(P):  # smooth union (a soft minimum over 0.04), bumps added
        d = capsules(P)
        m = d.min(1)
        bump = np.sin(9 * P[:, 0] + 1.0) * np.sin(11 * P[:, 1] + 2.0) * np.sin(8 * P[:, 2] + 0.5)
        return m - 0.04 * np.log(np.exp(-(d - m[:, None]) / 0.04).sum(1)) + relief * bump

    lo = np.min([np.minimum(a, b) - r for a, b, r in zip(A, B, radius)], 0) - 0.1
    hi = np.max([np.maximum(a, b) + r for a, b, r in zip(A, B, radius)], 0) + 0.1
    from .. import _core

    V, F = isosurface(body, lo, hi, 90)
    V0, F, _ = _core.decimate(V, F, vertices, seed + 7)
    part = capsules(V0).argmin(1).astype(np.int32)

    def local(i: int, t: int) -> np.ndarray:
        start, amount, period = motion[i]
        kind = _BONES[i][5]
        if kind == "static":
            return np.eye(4)
        if kind == "stretched":
            u = (B[i] - A[i]) / np.linalg.norm(B[i] - A[i])
            return about(np.eye(3) + amount * max(0, t - start) * np.outer(u, u), A[i])
        angle = amount * np.sin(2 * np.pi * (t - start) / period) if t >= start else 0.0
        return about(rotation("y", angle), A[i])  # fore and aft, for a figure along x

    def world(t: int) -> list[np.ndarray]:
        W = []
        root = np.eye(4)
        root[0, 3] = carry * 2.0 * t  # the body is 2 long
        for i, bone in enumerate(_BONES):
            W.append((root if bone[4] is None else W[bone[4]]) @ local(i, t))
        return W

    Ws = [world(t) for t in range(frames)]
    out = posed(V0, F, part, Ws, noise, seed)
    starts = first_steps(Ws, [b[4] for b in _BONES])
    kinds = [b[5] for b in _BONES]
    if carry:
        kinds[0] = "rigid"
    return SyntheticSequence(frames=out, parts=part, kinds=kinds, starts=starts)
