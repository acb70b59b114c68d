"""Every k-th frame: the stride of a dynamic mesh whose motions are small against its noise.

A motion is seen at a step only if it moves points by more than T_static (T_transf between
parts), and under noise T_static is set by the noise, not by the motion. A long sequence of
small steps (a capture at a high frame rate) then moves under the thresholds at every step,
though its parts move far over the sequence: the paper's "slow motions are missed between two
frames". Taking every k-th frame makes each step k times longer while the noise of a step
stays that of two frames (docs/method.md, "Slow motions: every k-th frame").

choose_stride(src, t_static, run) decides k for a dynamic mesh:

1. moving_fraction(src, t_static, k): the fraction of vertices that move by more than T_static
   over k frames, over windows spread along the sequence. If the steps (k = 1) see nearly all
   (SEEN_SHARE) of what moves over the longest window, a longer step cannot show more, and
   k = 1 at no further cost (a skinned animation moves every vertex at every step: the horse);
2. otherwise every k = 2, 4, 8 ... that leaves at least MIN_STEPS steps is segmented
   (`run(k)`), each segmentation's clusters are fitted by their kinds' models from frame 0 to
   frames spread over the whole sequence (sequence_error), and the smallest k whose error is
   within ERROR_RATIO of the best wins.

Inputs are a FrameSource (or FrameView); thresholds in input units.
"""

from __future__ import annotations

from typing import Callable

import numpy as np

from .. import _core

# Steps a stride must leave: the refinement and the whole-sequence stage compare motions over
# steps, and with fewer than four there is little to compare (a 12-frame sequence tries k = 2).
MIN_STEPS = 4
# Longer steps are tried unless the steps already see nearly all of the motion: at least 90 %
# of the vertices that move by more than T_static over the longest window move by more than it
# at one step. The gate only saves the cost of the tries (the error below makes the choice): a
# skinned animation moves nearly every vertex at every step (the horse: 0.999 of 1.0), while
# where the steps miss parts they see far less (the slow 120- and 300-frame tubes 0.14-0.24 of
# 0.68-0.82; a 60-frame one whose steps cut it badly, ARI 0.84, 0.34 of 0.67).
SEEN_SHARE = 0.9
# A stride wins when its segmentation explains the sequence within this factor of the best one
# tried. Segmentations that see every part differ by tens of per cent in this error (the horse
# at k = 1, 2, 4: 1.06, 0.78, 1.12 x 1e-4 of the diagonal squared); one that misses parts is
# off by one to three orders of magnitude (the slow tubes at k = 1: 90-3500 x the best).
ERROR_RATIO = 2.0
# Windows over which the moving fraction is measured, and frames over which a candidate's
# error is summed: spread evenly, so that the cost does not grow with the sequence.
WINDOWS = 8
ERROR_FRAMES = 64


class FrameView:
    """The frames `indices` of a FrameSource, as a FrameSource of their own."""

    def __init__(self, src, indices: list[int]):
        self.src, self.indices = src, list(indices)
        self.paths = None if src.paths is None else [src.paths[k] for k in self.indices]

    def __len__(self) -> int:
        return len(self.indices)

    def name(self, k: int) -> str:
        return self.src.name(self.indices[k])

    def spec(self, k: int):
        return self.src.spec(self.indices[k])

    def mesh(self, k: int):
        return self.src.mesh(self.indices[k])


def stride_frames(n: int, k: int) -> list[int]:
    """The frames of a sequence of n that stride k keeps: 0, k, 2k, ... and the last."""
    idx = list(range(0, n, k))
    if idx[-1] != n - 1:
        idx.append(n - 1)
    return idx


def strides(n: int) -> list[int]:
    """1, 2, 4, ...: every stride that leaves at least MIN_STEPS steps of a sequence of n frames."""
    out = [1]
    while (n - 1) // (2 * out[-1]) >= MIN_STEPS:
        out.append(2 * out[-1])
    return out


def moving_fraction(src, t_static: float, k: int, windows: int = WINDOWS) -> float:
    """Fraction of the vertices that move by more than t_static from frame i to frame i + k,
    averaged over `windows` windows spread along the sequence."""
    n = len(src)
    starts = np.unique(np.linspace(0, n - 1 - k, min(windows, n - k)).round().astype(int))
    return float(np.mean([np.mean(np.linalg.norm(src.mesh(i + k)[0] - src.mesh(i)[0], axis=1) > t_static)
                          for i in starts]))


def sequence_error(src, labels: np.ndarray, kinds: dict[int, str], frames: int = ERROR_FRAMES) -> float:
    """Mean squared residual a vertex (input units squared) of the clusters `labels` fitted by
    their kinds' models (identity, rigid, uniaxial stretch) from frame 0 to `frames` frames
    spread evenly over the sequence."""
    V0 = src.mesh(0)[0]
    n = len(src)
    members = {c: labels == c for c in kinds}
    total, count = 0.0, 0
    for f in np.unique(np.linspace(1, n - 1, min(frames, n - 1)).round().astype(int)):
        Vf = src.mesh(f)[0]
        for c, kind in kinds.items():
            s = members[c]
            if kind == "static":
                P = V0[s]
            else:
                m = (_core.fit_stretch if kind == "stretched" else _core.fit_rigid)(V0[s], Vf[s])
                P = V0[s] @ np.asarray(m["linear"]).T + np.asarray(m["translation"])
            total += float(((P - Vf[s]) ** 2).sum())
            count += int(s.sum())
    return total / max(count, 1)


def choose_stride(src, t_static: float, run: Callable[[int], object], first) -> tuple[int, object, str]:
    """(k, its segmentation, how k was chosen). run(k) segments the frames stride_frames(n, k)
    and returns a Segmentation; `first` is run(1), already done."""
    n = len(src)
    ks = strides(n)
    if len(ks) == 1:
        return 1, first, f"1: {n} frames leave no longer step of {MIN_STEPS} steps or more"
    seen, over = moving_fraction(src, t_static, 1), moving_fraction(src, t_static, ks[-1])
    if seen >= SEEN_SHARE * over:
        return 1, first, (f"1: the steps see {seen:.3g} of the vertices move by more than t_static, "
                          f"{over:.3g} over {ks[-1]} frames (at least {SEEN_SHARE:g} of it)")
    runs = {1: first}
    runs.update({k: run(k) for k in ks[1:]})
    errors = {}
    for k, r in runs.items():
        kinds = {c: r.cluster(c)["kind"] for c in r.final_clusters}
        errors[k] = sequence_error(src, r.labels[0], kinds)
    best = min(errors.values())
    k = min(k for k, e in errors.items() if e <= ERROR_RATIO * best)
    d2 = float(np.sum((src.mesh(0)[0].max(0) - src.mesh(0)[0].min(0)) ** 2)) or 1.0
    tried = ", ".join(f"k = {j}: {e / d2:.3g}" for j, e in errors.items())
    return k, runs[k], (f"{k}: the steps see {seen:.3g} of the vertices move by more than t_static, {over:.3g} "
                        f"over {ks[-1]} frames (under {SEEN_SHARE:g} of it); the smallest stride whose clusters "
                        f"explain the sequence within {ERROR_RATIO:g} x the best (mean squared residual from "
                        f"frame 0, x diagonal^2: {tried})")
