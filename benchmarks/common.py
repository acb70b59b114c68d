"""Helpers shared by the benchmarks: timing, peak memory, data location, reconstruction."""

from __future__ import annotations

import os
import resource
import time
from contextlib import contextmanager

import numpy as np
from meshseq import _core

SHARED = os.environ.get("MESHSEQ_SHARED_DATA",
                        os.path.join(os.path.dirname(__file__), "..", "..", "shared", "data"))


def data_dir(name: str) -> str | None:
    d = os.path.join(SHARED, name)
    return d if os.path.isdir(d) else None


def decimated_frames(full: list, seed: int) -> tuple[list, list]:
    """Every frame of `full` ((V, F) pairs) decimated on its own to 2600-4700 vertices (the
    paper's Fig. 8), at random from `seed`: (frames, origs), origs[k] the original vertex of
    every vertex of frame k (CGAL edge collapse keeps original vertices)."""
    rng = np.random.default_rng(seed)
    frames, origs = [], []
    for V, F in full:
        Vd, Fd, o = _core.decimate(V, F, int(rng.integers(2600, 4701)), int(rng.integers(2**31)))
        frames.append((Vd, Fd))
        origs.append(o)
    return frames, origs


def peak_rss_mb() -> float:
    """Peak resident memory of this process so far (MB)."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def majority_clusters(r, parts0: np.ndarray, count: int) -> list[dict]:
    """Per part 0 .. count-1, the cluster (its dict in r) holding most of the part's vertices at
    frame 0 (parts0: the part of every frame-0 vertex)."""
    out = []
    for part in range(count):
        ids, n = np.unique(r.labels[0][parts0 == part], return_counts=True)
        out.append(r.cluster(int(ids[n.argmax()])))
    return out


@contextmanager
def timed(store: dict, key: str):
    t = time.perf_counter()
    yield
    store[key] = time.perf_counter() - t


def horn(X: np.ndarray, Y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Best rigid Y ~ X R^T + t: the core's Horn fit (meshseq._core.fit_rigid)."""
    m = _core.fit_rigid(X, Y)
    return m["rotation"], m["translation"]


def reposing_errors(frames: list[np.ndarray], labels: np.ndarray, diag: float) -> dict:
    """Reconstruction RMSE (fraction of the diagonal) of frame 0 re-posed by the final clusters.

    direct:      one rigid transform per cluster and frame, fitted from frame 0 to frame f
                 (what Dem Bones with one bone per vertex computes);
    accumulated: the per-step rigid fits of each cluster composed from frame 0 on.
    Over every frame, frame 0 included (re-posed exactly), as Dem Bones' figure is counted.
    """
    V0 = frames[0]
    ids = np.unique(labels)
    sse_d = sse_a = 0.0
    count = len(V0)  # frame 0
    Z = V0.copy()
    for f in range(1, len(frames)):
        rec_d = np.empty_like(V0)
        for c in ids:
            sel = labels == c
            R, t = horn(V0[sel], frames[f][sel])
            rec_d[sel] = V0[sel] @ R.T + t
            R, t = horn(frames[f - 1][sel], frames[f][sel])
            Z[sel] = Z[sel] @ R.T + t
        sse_d += float(((rec_d - frames[f]) ** 2).sum())
        sse_a += float(((Z - frames[f]) ** 2).sum())
        count += len(V0)
    return {"direct": np.sqrt(sse_d / count) / diag, "accumulated": np.sqrt(sse_a / count) / diag}
