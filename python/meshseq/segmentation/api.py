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
from ..io.frames import FramesLike, FrameSource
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


MATCHING_MODES = ("auto", "identity", "cpd")


def is_dynamic(src: FrameSource) -> bool:
    """Whether every frame has frame 0's vertex count and triangles (one pass over the frames)."""
    V0, F0 = src.mesh(0)
    for k in range(1, len(src)):
        V, F = src.mesh(k)
        if len(V) != len(V0) or F.shape != F0.shape or not np.array_equal(F, F0):
            return False
    return True


def _frames(src: FrameSource, kept) -> list[int]:
    """The frames a stride keeps (kept), or every frame of src (kept None)."""
    return list(range(len(src))) if kept is None else list(kept)


def _dynamic_steps(src: FrameSource, label: str, progress: bool, kept=None):
    """(X, D) of each step of a dynamic mesh between consecutive frames of `kept` (None: every
    frame), reading one frame at a time."""
    frames = _frames(src, kept)
    V0 = src.vertices(0)
    bar = Progress(label, len(frames) - 1, progress)
    prev = V0
    for k in frames[1:]:
        V = src.vertices(k)
        if len(V) != len(V0):
            raise _core.MeshError(f"{src.name(k)}: has {len(V)} vertices, frame 0 has {len(V0)} "
                                  "(use matching='cpd' for a sequence whose vertex count changes)")
        yield prev, V - prev
        prev = V
        bar.step()
    bar.close()


def _tracked_steps(src: FrameSource, store, label: str, progress: bool, kept=None):
    from ..tracking import track_windows

    frames = _frames(src, kept)
    bar = Progress(label, len(frames) - 1, progress)
    for X, D in track_windows(src, store, frames):
        yield X, D
        bar.step()
    bar.close()


def _steps(src: FrameSource, store, label: str, progress: bool, kept=None):
    """(X, D) of every step between consecutive frames of `kept` (the frames a stride keeps;
    None: every frame): the identity for a dynamic mesh (store None), the tracking otherwise."""
    if store is None:
        return _dynamic_steps(src, label, progress, kept)
    return _tracked_steps(src, store, label, progress, kept)


def _positions(src: FrameSource, store, n0: int, kept=None):
    """Positions of the frame-0 vertices at the frames of `kept` from the second on (None:
    frames 1 .. N-1), tracked for a registered sequence."""
    wanted = set(_frames(src, kept)[1:])
    if store is None:
        for k in sorted(wanted):
            yield src.vertices(k)
        return
    for X, _, _ in _surfaces(src, store, n0, kept):
        yield X


def _surfaces(src: FrameSource, store, n0: int, kept=None, only=None):
    """(X, V, F) at the frames of `kept` from the second on (None: frames 1 .. N-1) of a
    registered sequence: the tracked positions of the frame-0 vertices, as _positions gives them,
    and the frame's own mesh (the kind test on the surfaces). only: the positions in that list
    of frames (1, 2, ...) to read, ascending (None: all of them); the others are only tracked
    through."""
    from ..tracking import tracks

    frames = _frames(src, kept)
    wanted = set(frames[1:]) if only is None else {frames[i] for i in only}
    for k, track in enumerate(tracks(store, n0)):
        if k in wanted:
            V, F = src.mesh(k)
            yield V[track], V, F


def finish_over_sequence(seg, src: FrameSource, store, V0: np.ndarray, progress: bool = False,
                         point_noise: float = 0.0, kept=None) -> int:
    """The whole-sequence stage of a finished Segmenter (meshseq._core.finish_over_sequence):
    boundary relaxation (seg.params.relax_rounds rounds), whole-sequence merges
    (seg.params.merge_limit), whole-sequence splits (seg.params.splits), motions refitted. store
    is the MatchDir of a registered sequence, None for a dynamic mesh; point_noise the sigma of
    the positions' noise (ThresholdEstimator's "sigma", 0 when unknown); kept: the frames a
    stride keeps (None: every frame). Returns the number of splits made."""
    if not seg.params.whole_sequence():
        return 0
    bar = Progress("whole sequence", 0, progress)

    def tick(stage, passes):
        bar.label, bar.total = stage, passes
        bar.step()

    made = _core.finish_over_sequence(seg, V0, lambda: _positions(src, store, len(V0), kept),
                                      lambda: _steps(src, store, "", False, kept), tick, registered=store is not None,
                                      point_noise=point_noise,
                                      surfaces=None if store is None else lambda only: _surfaces(src, store, len(V0), kept, only))
    bar.close()
    return made


def segment(frames: FramesLike, *, t_static: Optional[float] = None, t_transf: Optional[float] = None,
            absolute: bool = False, error: Optional[str] = None, neighbours: int = 3,
            min_cluster: float = 0.03, relax_rounds: Optional[int] = None, merge_limit: Optional[float] = None,
            splits: Optional[int] = None, stride: Optional[int] = None,
            matching: str = "auto", match_options=None, progress: bool = False) -> Segmentation:
    """Segment a mesh sequence into static, stretched and rigid clusters.

    frames       mesh paths in frame order, a directory, a glob, or a list of (V, F) arrays
                 (V (n,3) float, F (m,3) int).
    t_static     static threshold, a fraction of frame 0's bounding-box diagonal (input
                 units with absolute=True); None derives it from the data.
    t_transf     rigid / stretch tolerance, same units; None derives it from the data.
    error        E_T: "average", "max" or "difference" (paper 4.3); None: "difference" for a
                 dynamic mesh, "average" for a registered sequence (the paper's advice, 5.2).
    neighbours   n of the extended cluster (paper: 3).
    min_cluster  clusters below this fraction of the vertices are merged (paper: 0.03).
    relax_rounds rounds of boundary relaxation over the whole sequence after the last step
                 (one pass over the frames each; 0 keeps the per-step boundaries); None: 2. A
                 dynamic mesh relaxes on the motions since frame 0, a registered sequence on
                 every step's motion, as its tracked positions drift (docs/method.md).
    merge_limit  after the relaxation, adjacent clusters whose motions composed over the sequence
                 never differ by more than merge_limit x what the steps' errors could
                 make are merged (SequenceMerge, docs/method.md), and a cluster whose motion
                 had parted from its parent's by more than that bound before the step that
                 cut it is dated from there (SequenceDates); 0: neither; None: 1.
    splits       most whole-sequence splits after the relaxation: the new part (cut from one
                 cluster, or from between two) that explains the motions since frame 0 (every
                 step's motion for a registered sequence) best is
                 made when it gains more than the cheapest merge of two clusters would lose
                 (-1: while one pays; 0: none);
                 None: -1. A registered sequence searches on every step's motion (its tracked
                 positions drift across boundaries over the frames).
    stride       segment every stride-th frame (and the last); first frames and steps are given
                 as input frames. A dynamic mesh's labels hold for every frame; a registered
                 sequence is matched pair by pair as without a stride, each step between kept
                 frames sums its pairs' displacements along the tracks, and every frame is
                 labelled through the tracking. None: derived (longer steps when the steps miss
                 motions that the noise hides, segmentation/stride.py): for a dynamic mesh on
                 the residuals from frame 0, for a registered sequence on the frames' own
                 surfaces.
    matching     "auto" (identity when every frame has frame 0's vertices and triangles, CPD
                 otherwise), "identity", "cpd", or the folder of a saved matching (meshseq match).
    match_options  meshseq.matching.options.MatchOptions for CPD (None: CPD's defaults).
    progress     show progress bars on a terminal.
    Returns a Segmentation whose labels hold one label per vertex of each frame's own mesh.
    Raises MeshError (one line naming the file) on bad input, ValueError on bad parameters.
    """
    import os
    import tempfile

    from ..matching.options import MatchOptions
    from ..matching.store import MatchDir
    from ..tracking import tracks

    if error is not None and error not in ERROR_TYPES:
        raise ValueError(f"error must be one of {', '.join(ERROR_TYPES)}, not {error!r}")
    if neighbours < 0:
        raise ValueError("neighbours must be >= 0")
    if not 0 <= min_cluster < 1:
        raise ValueError("min_cluster must be in [0, 1)")
    if relax_rounds is not None and relax_rounds < 0:
        raise ValueError("relax_rounds must be >= 0")
    if splits is not None and splits < -1:
        raise ValueError("splits must be >= -1")
    if merge_limit is not None and not (np.isfinite(merge_limit) and merge_limit >= 0):
        raise ValueError("merge_limit must be a number >= 0")
    for name, v in (("t_static", t_static), ("t_transf", t_transf)):
        if v is not None and not (np.isfinite(v) and v >= 0):
            raise ValueError(f"{name} must be a non-negative number")
    if t_transf is not None and t_transf <= 0:
        raise ValueError("t_transf must be > 0")
    saved = matching not in MATCHING_MODES
    if saved and not os.path.isdir(matching):
        raise _core.MeshError(f"{matching}: matching must be auto, identity, cpd or a saved matching folder")

    store = MatchDir.open(matching) if saved else None
    if store is not None and not frames:
        frames = store.doc["inputs"]
    src = FrameSource(frames)
    if len(src) < 2:
        raise _core.MeshError(f"{src.name(0)}: a sequence needs at least 2 frames, got 1")
    V0, F0 = src.mesh(0)
    diag = float(np.linalg.norm(V0.max(0) - V0.min(0)))
    unit = 1.0 if absolute else diag

    mode = "saved" if saved else matching
    if mode == "auto":
        mode = "identity" if is_dynamic(src) else "cpd"
    if stride is not None and (isinstance(stride, bool) or int(stride) != stride or stride < 1):
        raise ValueError("stride must be a whole number >= 1")
    from .stride import stride_frames

    tmp = None
    if mode == "cpd":
        from ..matching.sequence import match_sequence  # the registration: only when it runs

        tmp = tempfile.TemporaryDirectory(prefix="meshseq-match-")
        store = match_sequence(src, match_options or MatchOptions(), tmp.name, progress=progress)
    if store is not None and store.doc["frames"] != len(src):
        raise _core.MeshError(f"{store.path}: matches {store.doc['frames']} frames, the input has {len(src)}")
    error_derived = error is None
    if error is None:
        error = "difference" if mode == "identity" else "average"
    relax_derived = relax_rounds is None
    if relax_rounds is None:
        relax_rounds = 2
    merge_derived = merge_limit is None
    if merge_limit is None:
        merge_limit = _core.MERGE_LIMIT
    splits_derived = splits is None
    if splits is None:
        splits = -1

    def run(k: int) -> Segmentation:
        """The segmentation of every k-th frame (k = 1: every frame)."""
        step_frames = stride_frames(len(src), k) if k > 1 else []
        # A dynamic mesh reads the kept frames only; a registered sequence is tracked through
        # every pair, and each step between kept frames sums the pairs' displacements.
        kept = step_frames or None

        def steps(label):
            return _steps(src, store, label, progress, kept)

        thresholds: dict[str, Any] = {}
        # Measured also when both thresholds are given, for a dynamic mesh: the split search
        # uses the positions' noise (PartSplit's noise test).
        if t_static is None or t_transf is None or mode == "identity":
            est = _core.ThresholdEstimator(V0, F0, registered=store is not None)
            for X, D in steps("thresholds"):
                est.add_step(X, D)
            thresholds = est.estimate()
        ts, ts_derived = _resolve(t_static, thresholds.get("t_static", 0.0), unit)
        tt, tt_derived = _resolve(t_transf, thresholds.get("t_transf", 0.0), unit)

        params = _core.Params()
        params.t_static, params.t_transf = ts, tt
        params.error, params.neighbours, params.min_cluster = error, int(neighbours), float(min_cluster)
        params.relax_rounds, params.splits = int(relax_rounds), int(splits)
        params.merge_limit = float(merge_limit)
        seg = _core.Segmenter(V0, F0, params)
        for X, D in steps("segmenting"):
            seg.add_step(X, D)
        finish_over_sequence(seg, src, store, V0, progress, point_noise=thresholds.get("sigma", 0.0), kept=kept)
        labels0 = seg.labels().astype(np.int32)

        extra: dict[str, Any] = {"matching": {"mode": mode}}
        if store is None:
            labels = [labels0] * len(src)
            counts = [len(V0)] * len(src)
        else:
            # Frame 0's only: the other frames are remapped once the stride is chosen (remapped).
            labels = [labels0]
            counts = [int(c) for c in store.doc["vertex_counts"]]
            extra["matching"].update({
                "options": store.doc["options"], "smoothing": store.doc.get("smoothing"),
                "pairs": store.doc["pairs"], "warnings": store.warnings,
                "remapping": None, "saved": store.path if saved else None})
        doc = json.loads(_core.segmentation_json(seg, counts, src.paths or [], diag, ts_derived, tt_derived,
                                                 thresholds, json.dumps(extra), stride=k, step_frames=step_frames))
        kind = "dynamic mesh" if mode == "identity" else "registered sequence"
        # What the relaxation and the split search compare (finish_over_sequence's motions_pass).
        judged = (": on the motions since frame 0" if mode == "identity" else
                  ": on every step's motion (tracked positions drift)")
        doc["parameters"]["derived"]["error"] = f"{error}: the paper's advice for a {kind}" if error_derived else None
        doc["parameters"]["derived"]["relax_rounds"] = f"{relax_rounds} for a {kind}{judged}" if relax_derived else None
        doc["parameters"]["derived"]["merge_limit"] = (
            f"{merge_limit:g}: merge where the motions differ by no more than the steps' errors could make"
            if merge_derived else None)
        doc["parameters"]["derived"]["splits"] = (
            ("-1 (while one pays)" if splits < 0 else f"{splits}") + f" for a {kind}{judged}"
            if splits_derived else None)
        return Segmentation(labels=labels, document=doc, frames=src)

    def remapped(result: Segmentation) -> Segmentation:
        """result with the labels of every frame: a registered sequence's frame-0 labels carried
        to each frame's own mesh (paper 4.6), where each cluster's motion onto that frame's
        surface carries its vertices (ClusterPoses; the tracking gives the fits' starts)."""
        if len(result.labels) == len(src):
            return result
        labels0 = result.labels[0]
        poses = _core.ClusterPoses(labels0, {c["id"]: c["kind"] for c in result.clusters}, V0)
        labels, remap = [], {"matched": 0, "voted": 0, "nearest": 0, "rejoined": 0}
        bar = Progress("remapping", len(src), progress)
        for k_, track in enumerate(tracks(store, len(V0))):
            Vk, Fk = (V0, F0) if k_ == 0 else src.mesh(k_)
            if k_ > 0:
                track, _ = poses.track(Vk[track], Vk, Fk)
            # Frame 0 keeps the segmentation's own labels; later frames' specks rejoin (remap.h).
            min_piece = int(np.ceil(result.parameters["min_cluster"] * len(Vk))) if k_ > 0 else 0
            lab, stats = _core.remap_labels(Vk, Fk, track.astype(np.int32), labels0, min_piece)
            labels.append(lab.astype(np.int32))
            for key in remap:
                remap[key] += stats[key]
            bar.step()
        bar.close()
        result.labels = labels
        result.document["matching"]["remapping"] = remap
        return result

    try:
        if stride is not None:
            return remapped(run(int(stride)))
        first = run(1)
        from .stride import choose_registered_stride, choose_stride

        if mode == "identity":
            _, chosen, how = choose_stride(src, first.parameters["t_static"], run, first, diag, progress)
        else:
            _, chosen, how = choose_registered_stride(
                len(src), first.parameters["t_transf"], run, first, V0,
                lambda only: _surfaces(src, store, len(V0), None, only), progress)
        chosen.document["parameters"]["derived"]["stride"] = how
        return remapped(chosen)
    finally:
        if tmp is not None:
            tmp.cleanup()
