"""A tube cut into a chain of parts, with known parts and known start frames.

articulated_tube() builds one closed, connected surface (a capped tube along x) cut into
parts along its length, and animates them as a kinematic chain:

    part 0  never moves (static)
    part 1  stretches uniformly along the tube from frame `stretch_start`
    part 2  is pushed along by the stretch (it translates), and rotates about its joint
            from frame `rotate_start`
    part 3  rotates about its own joint, relative to part 2, from `bend_start`
    ...     (every further part bends about its joint from its own start)

The truth comes back with the frames: the part of every vertex, each part's kind of final
motion and its start frame: the step (the i of the frame pair (i, i+1)) at which its motion
first differs from that of the part before it in the chain, the step at which a
segmentation must cut it off (0 for the part that never moves). Noise, if any, is
Gaussian, independent per vertex and frame, with sigma = noise x the bounding-box diagonal
of frame 0.
"""

from __future__ import annotations

import numpy as np

from .sequence import SyntheticSequence, UnconstrainedSequence, about, affine, decimated, first_steps, posed, rotation


def tube_mesh(length: float, radius: float, n_along: int, n_around: int,
              relief: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """A closed tube along x from 0 to length: rings of n_around vertices, two cap centres.

    relief > 0 gives the surface features, so that it is not self-similar along or around
    its axis (a circular tube is, and no point-set registration can then tell a slide from
    no motion): a three-lobed cross-section twisting along x, and bumps along it, both of
    amplitude relief x radius.
    """
    x = np.linspace(0.0, length, n_along + 1)
    t = np.linspace(0.0, 2 * np.pi, n_around, endpoint=False)
    X, T = np.meshgrid(x, t, indexing="ij")
    R = radius * (1.0 + relief * np.cos(3 * T + 1.7 * X) + relief * np.sin(5.3 * X + 0.5 * np.cos(2 * X)))
    V = np.stack([X.ravel(), (R * np.cos(T)).ravel(), (R * np.sin(T)).ravel()], axis=1)
    idx = np.arange(len(V)).reshape(n_along + 1, n_around)
    a, b = idx[:-1], np.roll(idx[:-1], -1, axis=1)
    c, d = idx[1:], np.roll(idx[1:], -1, axis=1)
    F = np.concatenate([np.stack([a, b, d], -1).reshape(-1, 3), np.stack([a, d, c], -1).reshape(-1, 3)])
    start, end = len(V), len(V) + 1
    V = np.vstack([V, [[0.0, 0.0, 0.0], [length, 0.0, 0.0]]])
    ring0, ring1 = idx[0], idx[-1]
    cap0 = np.stack([np.full(n_around, start), np.roll(ring0, -1), ring0], -1)
    cap1 = np.stack([np.full(n_around, end), ring1, np.roll(ring1, -1)], -1)
    return V, np.concatenate([F, cap0, cap1]).astype(np.int32)


def articulated_tube(frames: int = 12, parts: int = 4, vertices: int = 4000, noise: float = 0.0,
                     stretch_start: int = 2, rotate_start: int = 4, bend_start: int = 6,
                     stretch_rate: float = 0.08, angle_step: float = np.radians(9.0),
                     relief: float = 0.2, seed: int = 0) -> SyntheticSequence:
    """A dynamic mesh of `frames` frames and about `vertices` vertices; see the module doc.

    parts >= 3. Part k >= 3 bends from bend_start + 2 (k - 3). stretch_rate is the growth of
    part 1's length per frame (as a fraction of its rest length); angle_step the rotation per
    frame of each rotating joint; relief the amplitude of the surface features (see tube_mesh).
    """
    if parts < 3:
        raise ValueError("parts must be >= 3")
    seg_len, radius = 1.0, 0.3
    length = parts * seg_len
    n_around = max(8, int(round(np.sqrt(vertices * 2 * np.pi * radius / length))))
    n_along = max(parts * 4, int(round(vertices / n_around)) - 1)
    V0, F = tube_mesh(length, radius, n_along, n_around, relief)
    part = np.minimum((V0[:, 0] / seg_len).astype(int), parts - 1)
    # Vertices on a boundary ring belong to the part before it.
    on_edge = np.isclose(V0[:, 0] / seg_len, np.round(V0[:, 0] / seg_len)) & (V0[:, 0] > 0)
    part[on_edge] = np.round(V0[on_edge, 0] / seg_len).astype(int) - 1
    starts_own = [0, stretch_start, rotate_start] + [bend_start + 2 * (k - 3) for k in range(3, parts)]
    axes = ["z", "y"]

    def world(t: int) -> list[np.ndarray]:
        """4x4 world transform of every part at frame t (part 1's is the stretch)."""
        s = 1.0 + stretch_rate * max(0, t - stretch_start)
        W = [np.eye(4), affine(np.diag([s, 1.0, 1.0]), np.array([seg_len * (1 - s), 0.0, 0.0]))]
        push = affine(np.eye(3), np.array([(s - 1) * seg_len, 0.0, 0.0]))
        prev = push
        for k in range(2, parts):
            angle = angle_step * max(0, t - starts_own[k])
            joint = np.array([k * seg_len, 0.0, 0.0])
            prev = prev @ about(rotation(axes[k % 2], angle), joint)
            W.append(prev)
        return W

    Ws = [world(t) for t in range(frames)]
    out = posed(V0, F, part, Ws, noise, seed)
    # Truth: a part starts where its step motion first differs from the part before it in
    # the chain (the joint between them starts to work); part 0 where it first moves.
    starts = first_steps(Ws, [None] + list(range(parts - 1)))
    kinds = ["static", "stretched"] + ["rigid"] * (parts - 2)
    return SyntheticSequence(frames=out, parts=part.astype(np.int32), kinds=kinds, starts=starts)


def unconstrained_tube(frames: int = 10, vertices: int = 3000, spread: float = 0.25, seed: int = 0,
                       **kwargs) -> UnconstrainedSequence:
    """articulated_tube at twice the resolution, every frame decimated on its own.

    Frame k keeps about vertices x (1 +- spread/2) vertices, alternating above and below, so
    consecutive frames differ by about `spread` (default 25 %) and their connectivities differ.
    Decimation keeps original vertices (CGAL edge collapse), so the truth stays known.
    Other keyword arguments go to articulated_tube (noise applies to the full sequence).
    """
    dyn = articulated_tube(frames=frames, vertices=2 * vertices, seed=seed, **kwargs)
    return decimated(dyn, vertices, spread, seed)
