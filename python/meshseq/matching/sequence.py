"""Matching every pair of a sequence, in parallel worker processes (paper Section 3).

match_sequence(src, options, out, progress) registers each frame onto the next. Pairs are
independent: a pool of worker processes takes them, each worker holding only its pair's two
frames (read from their files when the source has paths); results come back in frame order
and go straight to the MatchDir on disk, so memory does not grow with the number of frames.
Whether the surfaces are noisy is read first on ROUGHNESS_PAIRS pairs spread over the sequence
(the median of their roughness, denoise.py): noisy, every pair is matched with its patches
fitted through smoothed copies of its frames; else the other pairs are matched as those were.
Then every pair i >= 1 is registered once more, starting from the motion of the pair before it
(as it was matched by the pass before), and keeps that registration unless it fits the next
surface worse (keeps_predicted).
"""

from __future__ import annotations

import multiprocessing as mp
import os
import shutil
import warnings
from concurrent.futures import ProcessPoolExecutor
from dataclasses import replace

import numpy as np

from ..cores import cores, may_start_processes
from ..io.frames import FrameSource, read_mesh
from ..progress import Progress
from .denoise import smoothing_iterations
from .options import RegistrationWarning  # noqa: F401  (warned here, defined apart)
from .pair import MatchOptions, match_pair, predicted_motion
from .store import MatchDir

# Pairs, spread evenly over the sequence, whose median roughness decides the smoothing of all
# (every pair when there are fewer). Noise is the capture's and differs little from pair to
# pair; what varies is the sampling of frames decimated on their own (the decimated horse's 47
# pairs 0.007-0.029, 8 of them over ROUGH_FLOOR, median 0.0144; 12 of them spread evenly 0.0133,
# and their median crosses the floor only if 6 of the 12 do: about 1 % at that share). The
# sample saves a noisy sequence's unsmoothed pass over the other pairs: a third of its
# registrations on a long one (docs/matching.md).
ROUGHNESS_PAIRS = 12


def spread_pairs(pairs: int, count: int) -> list[int]:
    """`count` of the pairs 0 .. pairs-1 spread evenly, first and last included (all of them
    when there are no more than count)."""
    if pairs <= count:
        return list(range(pairs))
    return sorted({int(round(x)) for x in np.linspace(0, pairs - 1, count)})


def _load(spec):
    """A frame given to a worker: its path (read here) or its (V, F) arrays."""
    return read_mesh(spec) if isinstance(spec, str) else spec


def _work(task):
    i, here, there, options, cpd, keep = task
    V, F = _load(here)
    Vn, Fn = _load(there)
    m = match_pair(V, F, Vn, Fn, options, cpd=cpd)
    if not keep:  # CPD's points go back only where a later pass takes them
        m.cpd = None
    return i, m, len(Vn)


def _work_predicted(task):
    """Pair i registered from the motion predicted by pair i-1's displacements (read from the
    file `previous`); frame i-1's vertices are held only while predicting."""
    i, before, here, there, previous, options = task
    V, F = _load(here)
    start = predicted_motion(V, _load(before)[0], np.load(previous))
    Vn, Fn = _load(there)
    m = match_pair(V, F, Vn, Fn, options, start=start)
    m.cpd = None  # no later pass takes it
    return i, m, len(Vn)


def _worker_init() -> None:
    """A worker process of the pool: one thread for the patches' closest-point queries, since
    the workers already fill the cores (match_pair registers on one BLAS thread wherever it
    runs)."""
    from . import patches

    patches.THREADS = 1


def _workers(options: MatchOptions, pairs: int) -> int:
    n = options.workers or cores()
    return max(1, min(n, pairs))


def _score(m) -> tuple:
    """Order of badness of a pair: failed first, then by how far inside out, then distortion."""
    return (m["failed"], m.get("flipped", 0.0), m["distortion"])


# A pair registered from a predicted motion keeps that registration unless its points end
# farther from the next surface than the registration from rest put them, by more than Z_WORSE
# standard errors of the difference of the two mean residuals (one-sided: about 2 % of equally
# good registrations would be refused by chance). Ties go to the prediction: a surface that
# slides along itself (a stretching cylinder) leaves the residual blind, and there the start
# from rest erred most on the generated tubes, where CPD's smooth field is pulled by a part
# turning elsewhere (on a plain stretching cylinder neither start is better; docs/matching.md).
Z_WORSE = 2.0


def keeps_predicted(new: dict, old: dict, n: int) -> bool:
    """Whether the registration from the predicted motion (quality new) replaces the one from
    rest (quality old) of a pair of n vertices: the better of the two by _score when either
    failed, else unless new's mean residual is significantly larger."""
    if new["failed"] or old["failed"]:
        return _score(new) < _score(old)
    se = np.sqrt((new["residual_sd"] ** 2 + old["residual_sd"] ** 2) / max(n, 1))
    return new["residual"] - old["residual"] <= Z_WORSE * se


def _predicted_task(src: FrameSource, store: MatchDir, i: int, options: MatchOptions) -> tuple:
    """The task of _work_predicted for pair i: its three frames and pair i-1's file in store."""
    return (i, src.spec(i - 1), src.spec(i), src.spec(i + 1), MatchDir.pair_file(store.path, i - 1, "displacement"),
            options)


def retry_failed(src: FrameSource, options: MatchOptions, store: MatchDir, tried: frozenset = frozenset()) -> None:
    """A pair (i >= 1) that could not be registered is registered again, starting from the
    motion of the pair before it (predicted_motion: what frame i would do if it moved on as
    frame i-1 did); the retry replaces it when it is better (docs/matching.md). Runs after the
    parallel passes, in frame order, three frames at a time. tried: pairs already registered from
    the motion of pair i-1 as store holds it (predict_pass); they are retried only once a retry
    has replaced pair i-1, as from the same motion the registration would be the same."""
    replaced = set()
    for q in list(store.doc["pairs"]):
        i = q["pair"]
        if not q["failed"] or i == 0 or (i in tried and i - 1 not in replaced):
            continue
        _, m, _ = _work_predicted(_predicted_task(src, store, i, options))
        m.quality["retried"] = True
        if _score({"failed": m.failed, **m.quality}) < _score(q):
            store.put(i, m)
            replaced.add(i)


def _pool(work, tasks: list, options: MatchOptions, label: str, progress: bool, take) -> None:
    """work(task) for every task, in parallel worker processes; take(*result) in task order."""
    bar = Progress(label, len(tasks), progress)
    n = _workers(options, len(tasks))
    if n == 1 or not may_start_processes():
        for result in map(work, tasks):
            take(*result)
            bar.step()
    else:
        # fork where there is one: spawned (and fork-server) workers would re-run the
        # caller's main script. Each worker then runs one thread (_worker_init, match_pair).
        method = "fork" if "fork" in mp.get_all_start_methods() else "spawn"
        with ProcessPoolExecutor(n, mp_context=mp.get_context(method), initializer=_worker_init) as pool:
            for result in pool.map(work, tasks):
                take(*result)
                bar.step()
    bar.close()


def _run(src: FrameSource, options: MatchOptions, store: MatchDir, label: str, progress: bool,
         pairs: list[int] | None = None, cpd: dict | None = None, keep_cpd: bool = False) -> dict:
    """The pairs of src (None: every one) matched with options, in parallel, into store. cpd:
    CPD's results of pairs matched before from rest with the same CPD options (pair -> PairMatch.cpd),
    taken instead of registering them again. Returns those of the pairs matched here when
    keep_cpd (else {}): at most the pairs asked, so memory grows with them, not with the frames."""
    kept = {}

    def take(i, m, n_next):
        store.doc["vertex_counts"][i] = len(m.map)
        store.doc["vertex_counts"][i + 1] = n_next
        if keep_cpd:
            kept[i] = m.cpd
        store.put(i, m)

    todo = range(len(src) - 1) if pairs is None else pairs
    cpd = cpd or {}
    _pool(_work, [(i, src.spec(i), src.spec(i + 1), options, cpd.get(i), keep_cpd) for i in todo], options, label,
          progress, take)
    return kept


def predict_pass(src: FrameSource, options: MatchOptions, store: MatchDir, progress: bool = False) -> frozenset:
    """Every pair i >= 1 of store registered again from predicted_motion of pair i-1 as store
    holds it, in parallel; the pairs keeps_predicted accepts replace store's once all are done
    (the workers read store's pairs meanwhile), staged in a sub-folder that is removed after.
    Returns the pairs registered from the motion of pair i-1 as store now holds it (those whose
    pair i-1 was not replaced), for retry_failed."""
    tasks = [_predicted_task(src, store, i, options) for i in range(1, len(src) - 1)]
    if not tasks:
        return frozenset()
    staged = MatchDir.create(os.path.join(store.path, ".predicted"), [], list(store.doc["vertex_counts"]), options)
    kept = []

    def take(i, m, n_next):
        if keeps_predicted({"failed": m.failed, **m.quality}, store.entry(i), len(m.map)):
            staged.put(i, m)
            kept.append(i)

    try:
        _pool(_work_predicted, tasks, options, "matching (predicted)", progress, take)
        for i in kept:
            store.adopt(staged, i)
    finally:
        shutil.rmtree(staged.path, ignore_errors=True)
    return frozenset(t[0] for t in tasks if t[0] - 1 not in kept)


def match_sequence(src: FrameSource, options: MatchOptions, out: str, progress: bool = False) -> MatchDir:
    """Match all pairs of src into the folder out; returns the MatchDir (closed).

    With options.smoothing -1, ROUGHNESS_PAIRS pairs spread over the sequence are first matched
    without smoothing; when the median of their roughness asks for smoothing
    (denoise.smoothing_iterations), every pair is matched through that many iterations, one
    figure for the whole sequence as its noise is the capture's (a pair's own roughness also
    carries its sampling: on clean decimated frames up to twice the median, docs/matching.md);
    else the other pairs are matched unsmoothed as well. matching.json records it under
    "smoothing" (and each sampled pair's roughness)."""
    store = MatchDir.create(out, src.paths or [], [0] * len(src), options)
    derive = options.smoothing < 0
    pairs = len(src) - 1
    sample = spread_pairs(pairs, ROUGHNESS_PAIRS) if derive else None
    # The sample's CPD results (at most ROUGHNESS_PAIRS of them) serve again if it asks for smoothing:
    # the smoothing changes the patches only.
    sampled = _run(src, replace(options, smoothing=0) if derive else options, store, "matching", progress, sample,
                   keep_cpd=derive)
    final = options
    first = {}  # the roughness of the pairs read unsmoothed, kept in matching.json
    if derive:
        rough = [p["roughness"] for p in store.doc["pairs"] if p["roughness"] is not None]
        median = float(np.median(rough)) if rough else 0.0
        final = replace(options, smoothing=smoothing_iterations(median))
        store.doc["smoothing"] = {"iterations": final.smoothing, "roughness_median": median,
                                  "pairs_read": len(sample),
                                  "derived": "denoise.smoothing_iterations of the median roughness of "
                                             + (f"the {pairs} pairs" if len(sample) == pairs
                                                else f"{len(sample)} of the {pairs} pairs, spread evenly")}
        if final.smoothing > 0:
            first = {p["pair"]: p["roughness"] for p in store.doc["pairs"]}
            _run(src, final, store, "matching (smoothed)", progress, cpd=sampled)
        elif len(sample) < pairs:
            taken = set(sample)
            _run(src, final, store, "matching", progress, [i for i in range(pairs) if i not in taken])
        sampled.clear()  # CPD's points are not needed further
    else:
        store.doc["smoothing"] = {"iterations": options.smoothing, "derived": "given"}
    tried = predict_pass(src, final, store, progress) if options.predict else frozenset()
    retry_failed(src, final, store, tried)
    for p in store.doc["pairs"]:  # smoothed, a pair's patches do not read it; the sample's stands
        if p.get("roughness") is None and p["pair"] in first:
            p["roughness"] = first[p["pair"]]
    store.close()
    for w in store.warnings:
        warnings.warn(w, RegistrationWarning, stacklevel=2)
    return store
