"""segment(): the Python entry point of the segmentation.

The C++ core (meshseq._core.Segmenter) does the work; this module reads the frames, derives
the thresholds the user did not give (meshseq._core.ThresholdEstimator, docs/method.md),
feeds the frame steps in order and wraps the result.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from typing import Any, Optional

import numpy as np

from .. import _core
from ..io.frames import FrameSource, FramesLike
from ..progress import Progress

ERROR_TYPES = ("average", "max", "difference")


@dataclass
class Segmentation:
    """The result of segment().

    labels        one int32 array per frame: the cluster id of each of its vertices.
    clusters      every cluster ever made (dicts: id, kind, first_frame, last_frame,
                  parent, size, final, motions), as in segmentation.json.
    final_clusters  ids of the clusters of the final segmentation.
    events        creations and kind changes, by frame.
    parameters    every parameter as used, with how the derived ones were derived.
    document      the whole segmentation.json document.
    frames        the frame source (to write per-frame meshes).
    """

    labels: list[np.ndarray]
    document: dict[str, Any]
    frames: FrameSource = field(repr=False)

    @property
    def clusters(self) -> list[dict[str, Any]]:
        return self.document["clusters"]

    @property
    def final_clusters(self) -> list[int]:
        return self.document["final_clusters"]

    @property
    def events(self) -> list[dict[str, Any]]:
        return self.document["events"]

    @property
    def parameters(self) -> dict[str, Any]:
        return self.document["parameters"]

    def cluster(self, cid: int) -> dict[str, Any]:
        for c in self.clusters:
            if c["id"] == cid:
                return c
        raise KeyError(cid)

    def save(self, out: str, preview: bool = True, quiet: bool = True) -> None:
        """Write OUT/segmentation.json, labels.npz, frames/*.ply and preview.png, all or nothing."""
        from ..output.writer import save_segmentation

        save_segmentation(self, out, preview=preview, quiet=quiet)


def _resolve(value: Optional[float], derived: float, unit: float) -> tuple[float, bool]:
    if value is None:
        return derived, True
    return float(value) * unit, False


def segment(frames: FramesLike, *, t_static: Optional[float] = None, t_transf: Optional[float] = None,
            absolute: bool = False, error: str = "difference", neighbours: int = 3,
            min_cluster: float = 0.03, progress: bool = False) -> Segmentation:
    """Segment a dynamic mesh sequence into static, stretched and rigid clusters.

    frames       mesh paths in frame order, a directory, a glob, or a list of (V, F) arrays
                 (V (n,3) float, F (m,3) int); every frame must have frame 0's vertex count.
    t_static     static threshold, a fraction of frame 0's bounding-box diagonal (input
                 units with absolute=True); None derives it from the data.
    t_transf     rigid / stretch tolerance, same units; None derives it from the data.
    error        E_T: "average", "max" or "difference" (paper 4.3).
    neighbours   n of the extended cluster (paper: 3).
    min_cluster  clusters below this fraction of the vertices are merged (paper: 0.03).
    progress     show a progress bar on a terminal.
    Returns a Segmentation. Raises MeshError (one line naming the file) on bad input and
    ValueError on bad parameters.
    """
    if error not in ERROR_TYPES:
        raise ValueError(f"error must be one of {', '.join(ERROR_TYPES)}, not {error!r}")
    if neighbours < 0:
        raise ValueError("neighbours must be >= 0")
    if not 0 <= min_cluster < 1:
        raise ValueError("min_cluster must be in [0, 1)")
    for name, v in (("t_static", t_static), ("t_transf", t_transf)):
        if v is not None and not (np.isfinite(v) and v >= 0):
            raise ValueError(f"{name} must be a non-negative number")
    if t_transf is not None and t_transf <= 0:
        raise ValueError("t_transf must be > 0")

    src = FrameSource(frames)
    if len(src) < 2:
        raise _core.MeshError(f"{src.name(0)}: a sequence needs at least 2 frames, got 1")
    V0, F0 = src.mesh(0)
    diag = float(np.linalg.norm(V0.max(0) - V0.min(0)))
    unit = 1.0 if absolute else diag

    def steps(label: str):
        """(X, D) of each step, reading one frame at a time."""
        bar = Progress(label, len(src) - 1, progress)
        prev = V0
        for k in range(1, len(src)):
            V, _ = src.mesh(k)
            if len(V) != len(V0):
                raise _core.MeshError(
                    f"{src.name(k)}: has {len(V)} vertices, frame 0 has {len(V0)} "
                    "(sequences whose vertex count changes are not supported yet)")
            yield prev, V - prev
            prev = V
            bar.step()
        bar.close()

    thresholds: dict[str, Any] = {}
    if t_static is None or t_transf is None:
        est = _core.ThresholdEstimator(V0, F0)
        for X, D in steps("thresholds"):
            est.add_step(X, D)
        thresholds = est.estimate()
    ts, ts_derived = _resolve(t_static, thresholds.get("t_static", 0.0), unit)
    tt, tt_derived = _resolve(t_transf, thresholds.get("t_transf", 0.0), unit)

    params = _core.Params()
    params.t_static, params.t_transf = ts, tt
    params.error, params.neighbours, params.min_cluster = error, int(neighbours), float(min_cluster)
    seg = _core.Segmenter(V0, F0, params)
    counts = [len(V0)]
    for X, D in steps("segmenting"):
        seg.add_step(X, D)
        counts.append(len(X))
    labels0 = seg.labels().astype(np.int32)
    doc = json.loads(_core.segmentation_json(seg, counts, src.paths or [], diag, ts_derived, tt_derived,
                                             thresholds))
    return Segmentation(labels=[labels0] * len(src), document=doc, frames=src)
