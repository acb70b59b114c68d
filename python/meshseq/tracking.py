"""Tracking of frame-0 vertices through a matched sequence (paper eq. 1).

track_steps(src, store) yields, for each step i, (X, D, track): X[a] the position at frame i
of the vertex frame-0 vertex a is tracked to, D[a] that vertex's displacement, and track[a]
its index in frame i; track_{i+1} = map_i[track_i]. One frame and one pair at a time.
track_windows(src, store, kept) yields the same for the steps between kept frames (a stride):
X at the first frame of each, D summed along the tracks over its pairs.
"""

from __future__ import annotations

import numpy as np

from .io.frames import FrameSource
from .matching.store import MatchDir


def track_steps(src: FrameSource, store: MatchDir):
    n0 = store.doc["vertex_counts"][0]
    for i, track in enumerate(tracks(store, n0)):
        if i == len(store):
            yield None, None, track  # the tracking into the last frame
            return
        V = src.vertices(i)
        if len(V) != store.doc["vertex_counts"][i]:
            raise ValueError(f"{src.name(i)}: has {len(V)} vertices, the matching expects "
                             f"{store.doc['vertex_counts'][i]}")
        yield V[track], store.displacement(i)[track], track


def tracks(store: MatchDir, n0: int):
    """track_i for every frame i (frame-0 vertex -> vertex of frame i), in order, from the
    maps alone."""
    track = np.arange(n0)
    yield track
    for i in range(len(store)):
        track = store.map(i)[track]
        yield track


def track_windows(src: FrameSource, store: MatchDir, kept: list[int]):
    """(X, D) of every step between consecutive kept frames a -> b (kept: 0, ..., the last
    frame): X = the tracked positions at frame a, D = the sum over pairs a .. b - 1 of the
    tracked vertices' displacements, so that X + D is where the pairs carry them at frame b."""
    starts = set(kept[:-1])
    X = D = None
    for i, (Xi, Di, _) in enumerate(track_steps(src, store)):
        if Xi is None:
            break
        if i in starts:
            if X is not None:
                yield X, D
            X, D = Xi, np.array(Di, dtype=np.float64)
        else:
            D += Di
    if X is not None:
        yield X, D
