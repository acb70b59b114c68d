"""Every k-th frame: the stride of a sequence whose motions are small against its noise.

A motion is seen at a step only if it moves points by more than T_static (T_transf between
parts), and under noise T_static is set by the noise, not by the motion. A long sequence of
small steps (a capture at a high frame rate) then moves under the thresholds at every step,
though its parts move far over the sequence: the paper's "slow motions are missed between two
frames". Taking every k-th frame makes each step k times longer while the noise of a step
stays that of two frames (docs/method.md, "Slow motions: every k-th frame").

choose_stride runs the segmentations; the C++ core decides, as it does for meshseq-segment
(cpp/meshseq/segmentation/stride.h): unless the steps already see nearly all of the motion
(meshseq._core.stride_gate), every k = 1, 2, 4, ... leaving at least 4 steps is segmented, and
the smallest k whose clusters explain the sequence from frame 0 within 2 x the best wins
(meshseq._core.sequence_errors, meshseq._core.pick_stride).

choose_registered_stride does the same for a registered sequence, without the gate (the tries
cost little beside the matching), its error read on the frames' own surfaces, as the tracked
positions drift (meshseq._core.SurfaceMisfit, meshseq._core.pick_registered_stride;
cpp/meshseq/segmentation/surface_misfit.h).

Both take the tries through tries(), which runs them in parallel worker processes.
"""

from __future__ import annotations

import multiprocessing as mp
from concurrent.futures import ProcessPoolExecutor
from typing import Callable, Iterable

from .. import _core, progress as _progress
from ..cores import cores, may_start_processes


def stride_frames(n: int, k: int) -> list[int]:
    """The frames of a sequence of n that stride k keeps: 0, k, 2k, ... and the last."""
    return list(_core.stride_frames(n, k))


# run() of the stride tries in flight, which the forked workers of tries() call (a closure does
# not pickle; a forked worker has it already).
_RUN: Callable[[int], object] | None = None


def _worker_init() -> None:
    """A worker of the tries: no progress bar of its own (the caller's counts the tries)."""
    _progress.QUIET = True


def _try(k: int):
    r = _RUN(k)
    return r.labels, r.document


def tries(run: Callable[[int], object], ks: list[int], first, progress: bool = False) -> dict:
    """{k: run(k)} for every k of ks, first for k = 1 (already done). The tries are independent,
    so they run in parallel worker processes (forked, as the matching's: each holds one try's
    segmentation) when there are two or more, more than one core and this process may start
    processes (not a daemon); the results are the same as one after the other. run(k) must
    return a Segmentation whose frames are first's."""
    global _RUN
    runs = {1: first}
    todo = [k for k in ks if k != 1]
    workers = min(len(todo), cores())
    if workers <= 1 or "fork" not in mp.get_all_start_methods() or not may_start_processes():
        runs.update({k: run(k) for k in todo})
        return runs
    bar = _progress.Progress("strides", len(todo), progress)
    _RUN = run
    try:
        with ProcessPoolExecutor(workers, mp_context=mp.get_context("fork"), initializer=_worker_init) as pool:
            for k, (labels, document) in zip(todo, pool.map(_try, todo)):
                runs[k] = type(first)(labels=labels, document=document, frames=first.frames)
                bar.step()
    finally:
        _RUN = None
    bar.close()
    return runs


def choose_stride(src, t_static: float, run: Callable[[int], object], first, diag: float,
                  progress: bool = False) -> tuple[int, object, str]:
    """(k, its Segmentation, how k was chosen) for the dynamic mesh src (a FrameSource).
    t_static: in input units; run(k) segments the frames stride_frames(len(src), k) and returns a
    Segmentation; first: run(1), already done; diag: frame 0's diagonal (the text's unit);
    progress: a bar for the tries (tries())."""
    n = len(src)

    def frame_at(k: int):
        return src.vertices(k)

    gate = _core.stride_gate(frame_at, n, t_static)
    if not gate["try_strides"]:
        _, how = _core.pick_stride(gate, n, [], [], diag)
        return 1, first, how
    ks = list(_core.strides(n))
    runs = tries(run, ks, first, progress)
    labels = [runs[k].labels[0] for k in ks]
    kinds = [{c: runs[k].cluster(c)["kind"] for c in runs[k].final_clusters} for k in ks]
    k, how = _core.pick_stride(gate, n, ks, _core.sequence_errors(frame_at, n, labels, kinds), diag)
    return k, runs[k], how


def choose_registered_stride(n: int, t_transf: float, run: Callable[[int], object], first, X0,
                             surfaces: Callable[[list], Iterable], progress: bool = False) -> tuple[int, object, str]:
    """(k, its Segmentation, how k was chosen) for a registered sequence of n frames.
    t_transf: first's, in input units (one yardstick for every stride); run(k) segments the frames
    stride_frames(n, k); first: run(1), already done; X0: frame 0's vertices; surfaces(frames)
    iterates (X, V, F) for each of frames (ascending, of 1 .. n-1): the tracked positions of the
    frame-0 vertices and the frame's own mesh (the tracking is the same for every stride);
    progress: a bar for the tries (tries())."""
    ks = list(_core.strides(n))
    if len(ks) == 1:
        _, how = _core.pick_registered_stride(n, ks, [0.0])
        return 1, first, how
    runs = tries(run, ks, first, progress)
    labels = [runs[k].labels[0] for k in ks]
    kinds = [{c: runs[k].cluster(c)["kind"] for c in runs[k].final_clusters} for k in ks]
    misfit = _core.SurfaceMisfit(labels, kinds, X0, t_transf, n - 1)
    for X, V, F in surfaces(list(misfit.frames)):
        misfit.add_frame(X, V, F)
    k, how = _core.pick_registered_stride(n, ks, misfit.errors())
    return k, runs[k], how
