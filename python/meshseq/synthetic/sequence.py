"""What a generated sequence gives: its frames and the truth, and the same cut into frames
meshed on their own (an unconstrained sequence); and what the generators pose their parts with
(rotation, affine, about, posed) and read their truth by (first_steps)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class SyntheticSequence:
    """frames: list of (V, F); parts: (n,) int part of each vertex; kinds: per part
    'static', 'stretched' or 'rigid' (its motion at the end); starts: per part, the step at
    which its final motion group formed."""

    frames: list[tuple[np.ndarray, np.ndarray]]
    parts: np.ndarray
    kinds: list[str]
    starts: list[int]


@dataclass
class UnconstrainedSequence:
    """frames: list of (V, F), each meshed on its own; parts: per frame, the part of each of its
    vertices; original: per frame, the vertex of the full-resolution dynamic sequence each
    vertex is (its true position in every other frame); kinds, starts as SyntheticSequence;
    dynamic: the full-resolution sequence it was cut from."""

    frames: list[tuple[np.ndarray, np.ndarray]]
    parts: list[np.ndarray]
    original: list[np.ndarray]
    kinds: list[str]
    starts: list[int]
    dynamic: SyntheticSequence


def rotation(axis: str, angle: float) -> np.ndarray:
    """3x3 rotation by angle about the z axis ("z") or the y axis (any other)."""
    c, s = np.cos(angle), np.sin(angle)
    if axis == "z":
        return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])
    return np.array([[c, 0, s], [0, 1.0, 0], [-s, 0, c]])


def affine(L: np.ndarray, b: np.ndarray) -> np.ndarray:
    """4x4: x -> L x + b."""
    M = np.eye(4)
    M[:3, :3], M[:3, 3] = L, b
    return M


def about(L: np.ndarray, p: np.ndarray) -> np.ndarray:
    """4x4: the linear map L about the point p."""
    return affine(L, p - L @ p)


def posed(V0: np.ndarray, F: np.ndarray, part: np.ndarray, worlds: list[list[np.ndarray]], noise: float,
          seed: int) -> list[tuple[np.ndarray, np.ndarray]]:
    """The frames of a dynamic mesh: frame t moves every vertex of part k by worlds[t][k] (4x4),
    plus Gaussian noise independent per vertex and frame, sigma = noise x V0's bounding-box
    diagonal (drawn from seed)."""
    diag = float(np.linalg.norm(V0.max(0) - V0.min(0)))
    rng = np.random.default_rng(seed)
    hom = np.c_[V0, np.ones(len(V0))]
    out = []
    for W in worlds:
        V = np.empty_like(V0)
        for k, M in enumerate(W):
            sel = part == k
            V[sel] = (hom[sel] @ M.T)[:, :3]
        if noise > 0:
            V = V + rng.normal(scale=noise * diag, size=V.shape)
        out.append((V, F))
    return out


def first_steps(worlds: list[list[np.ndarray]], parent: list) -> list[int]:
    """The truth's start of every part: the first step (the i of the frame pair (i, i+1)) at
    which its motion differs from its parent's (parent[k], None: from no motion; the joint
    between them starts to work), 0 if never."""
    def step(t: int, k: int) -> np.ndarray:
        return worlds[t + 1][k] @ np.linalg.inv(worlds[t][k])

    starts = []
    for k, p in enumerate(parent):
        ref = (lambda t: np.eye(4)) if p is None else (lambda t, j=p: step(t, j))
        moved = [t for t in range(len(worlds) - 1) if not np.allclose(step(t, k), ref(t), atol=1e-12)]
        starts.append(moved[0] if moved else 0)
    return starts


def decimated(dyn: SyntheticSequence, vertices: int, spread: float, seed: int) -> UnconstrainedSequence:
    """dyn with every frame decimated on its own (CGAL edge collapse, which keeps original
    vertices, so the truth stays known). Frame k keeps about vertices x (1 +- spread/2)
    vertices, alternating above and below, so consecutive frames differ by about `spread` and
    their connectivities differ."""
    from .. import _core

    rng = np.random.default_rng(seed + 1)
    out, parts, original = [], [], []
    for k, (V, F) in enumerate(dyn.frames):
        side = 1 if k % 2 == 0 else -1
        target = int(vertices * (1 + side * spread / 2) * rng.uniform(0.97, 1.03))
        Vd, Fd, orig = _core.decimate(V, F, target, int(rng.integers(2**31)))
        out.append((Vd, Fd))
        parts.append(dyn.parts[orig])
        original.append(orig)
    return UnconstrainedSequence(frames=out, parts=parts, original=original, kinds=dyn.kinds, starts=dyn.starts,
                                 dynamic=dyn)
