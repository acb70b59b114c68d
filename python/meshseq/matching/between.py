"""Labels of the frames a stride skipped in a registered sequence.

With a stride k (segmentation/stride.py) a registered sequence is matched and segmented between
its kept frames 0, k, 2k, ... only. Every frame between two kept ones still needs one label a
vertex: labels_between registers the kept frame before it onto it (match_pair, with the
sequence matching's options and smoothing; pairs in parallel worker processes, as in
sequence.py) and carries that kept frame's labels over as the kept frames got theirs (the
majority where several vertices reach one, neighbourhood voting for the unmatched,
meshseq._core.remap_labels). So the whole sequence costs as many registrations as without a
stride: (n - 1) / k between kept frames, the rest from a kept frame to the frames after it.
"""

from __future__ import annotations

import warnings
from dataclasses import replace

import numpy as np

from .. import _core
from .pair import MatchOptions
from .sequence import RegistrationWarning, in_workers, match_task
from .store import MatchDir


def labels_between(src, kept: list[int], kept_labels: list[np.ndarray], store: MatchDir,
                   progress: bool = False) -> list[np.ndarray]:
    """One int32 label array per frame of src (a FrameSource): kept_labels for the frames `kept`
    (in that order, starting with 0 and ending with the last frame), the others carried over
    from the kept frame before them. store: the matching of the kept frames (its options)."""
    options = MatchOptions(**store.doc["options"])
    smoothing = (store.doc.get("smoothing") or {}).get("iterations")
    if smoothing is not None and smoothing >= 0:
        options = replace(options, smoothing=int(smoothing))
    out: list[np.ndarray | None] = [None] * len(src)
    before: dict[int, int] = {}
    for j, g in enumerate(kept):
        out[g] = kept_labels[j]
        if j + 1 < len(kept):
            before.update({f: g for f in range(g + 1, kept[j + 1])})
    failed = []

    def take(f, m, _n):
        Vf, Ff = src.mesh(f)
        lab, _ = _core.remap_labels(Vf, Ff, m.map.astype(np.int32), out[before[f]])
        out[f] = lab.astype(np.int32)
        if m.failed:
            failed.append(f)

    in_workers(match_task, [(f, src.spec(g), src.spec(f), options) for f, g in sorted(before.items())], options,
          "labels between", progress, take)
    for f in failed:
        warnings.warn(f"frames {before[f]} -> {f} could not be registered: the labels of frame {f} are not "
                      "trustworthy", RegistrationWarning, stacklevel=2)
    return out
