"""The meshseq command line.

    meshseq segment INPUT... -o OUT [--t-static F] [--t-transf F] [--absolute]
                    [--error average|max|difference] [--neighbours N] [--min-cluster F]
                    [--relax-rounds N] [--merge-limit F] [--splits N] [--stride K]
                    [--no-preview] [--quiet]
                    [--matching auto|identity|cpd|MATCHDIR] [CPD options]
    meshseq match INPUT... -o MATCHDIR [--beta F] [--lambda F] [--w F] [--tol F] [--max-iter N]
                  [--patch F] [--smoothing N] [--no-predict] [--projection closest|tangent] [--workers N] [--quiet]
    meshseq demo -o OUT [--noise F] [--frames N] [--vertices N] [--quiet]

Bad input or output gets one line on stderr naming the file and the problem, exit 1;
bad usage exit 2. OUT is written all or nothing.
"""

from __future__ import annotations

import argparse
import os
import sys
import warnings

import numpy as np

from . import _core
from .evaluation import adjusted_rand_index
from .output.writer import save_segmentation
from .segmentation.api import ERROR_TYPES, segment


def _fraction(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not np.isfinite(v) or v < 0:
        raise argparse.ArgumentTypeError(f"must be a non-negative number: {text!r}")
    return v


def _segment_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--t-static", type=_fraction, default=None,
                   help="static threshold, fraction of frame 0's bounding-box diagonal (default: from the data)")
    p.add_argument("--t-transf", type=_fraction, default=None,
                   help="rigid/stretch tolerance, fraction of the diagonal (default: from the data)")
    p.add_argument("--absolute", action="store_true", help="--t-static and --t-transf are in input units")
    p.add_argument("--error", choices=ERROR_TYPES, default=None,
                   help="error E_T ordering clusters and checking them at later frames "
                        "(default: difference for a dynamic mesh, average for a registered sequence)")
    p.add_argument("--neighbours", type=int, default=3, help="n of the extended cluster (default 3)")
    p.add_argument("--min-cluster", type=_fraction, default=0.03,
                   help="clusters under this fraction of the vertices are merged (default 0.03)")
    p.add_argument("--relax-rounds", type=int, default=None,
                   help="rounds of boundary relaxation over the whole sequence (default 2; a registered sequence "
                        "relaxes on every step's motion; 0 keeps the per-step boundaries)")
    p.add_argument("--merge-limit", type=float, default=None,
                   help="adjacent clusters whose motions over the sequence never differ by more than this many "
                        "times what the steps' errors could make are merged, and a cluster whose motion parted "
                        "from its parent's by more than that before the step that cut it is dated from there "
                        "(default 1; 0: neither)")
    p.add_argument("--splits", type=int, default=None,
                   help="most whole-sequence splits after the relaxation: a part, cut from one cluster or from "
                        "between two, whose motion drifts from theirs by more than t_transf over the sequence, when "
                        "it gains more than the cheapest merge would lose (-1: while one pays, the default; a "
                        "registered sequence compares every step's motion)")
    p.add_argument("--stride", type=int, default=None, metavar="K",
                   help="segment on steps of K frames (every K-th frame and the last); every frame is still "
                        "labelled (a registered sequence sums each step's pairs along the tracks). Default: derived, "
                        "longer steps when the noise hides the motion of single steps (a registered sequence: read on "
                        "the frames' own surfaces)")
    p.add_argument("--no-preview", action="store_true", help="do not render preview.png")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress bar, no summary")


def _match_options(p: argparse.ArgumentParser) -> None:
    """CPD's options, with MatchOptions' defaults (the one place they are set)."""
    from .matching.options import PROJECTIONS, MatchOptions

    d = MatchOptions()
    g = p.add_argument_group("registration (CPD, normalised coordinates; Myronenko & Song 2010)")
    g.add_argument("--beta", type=float, default=d.beta, help="width of the smoothing kernel (default %(default)g)")
    g.add_argument("--lambda", dest="lam", type=float, default=d.lam, help="smoothness weight (default %(default)g)")
    g.add_argument("--w", type=float, default=d.w, help="outlier weight, in [0, 1) (default %(default)g)")
    g.add_argument("--tol", type=float, default=d.tol,
                   help="relative tolerance on the objective (default %(default)g)")
    g.add_argument("--max-iter", type=int, default=d.max_iter, help="iteration cap (default %(default)d)")
    g.add_argument("--patch", type=float, default=d.patch,
                   help="rigid patches refining CPD on the next surface, as a fraction of the vertices "
                        "(default %(default)g; 0: CPD alone, as the paper)")
    g.add_argument("--smoothing", type=int, default=d.smoothing,
                   help="Taubin iterations of both frames the patches fit through, for noisy surfaces "
                        "(default %(default)d: derived from the surfaces' roughness, none when clean; 0: none)")
    g.add_argument("--predict", action=argparse.BooleanOptionalAction, default=d.predict,
                   help="register every pair again from the motion of the pair before it, kept unless it fits "
                        "the next surface worse (default: on)")
    g.add_argument("--projection", choices=PROJECTIONS, default=d.projection,
                   help="onto the next surface: exact closest point (default) or the paper's tangent plane")
    g.add_argument("--workers", type=int, default=d.workers,
                   help="worker processes over frame pairs (default: one a core)")


def _options(args):
    from .matching.options import MatchOptions

    return MatchOptions(beta=args.beta, lam=args.lam, w=args.w, tol=args.tol, max_iter=args.max_iter,
                        patch=args.patch, smoothing=args.smoothing, predict=args.predict,
                        projection=args.projection, workers=args.workers)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="meshseq", description="Motion-based segmentation of mesh sequences.")
    sub = parser.add_subparsers(dest="command", required=True)
    s = sub.add_parser("segment", help="segment a mesh sequence")
    s.add_argument("inputs", nargs="*", metavar="INPUT",
                   help="mesh files in frame order, a directory or a glob (default with --matching DIR: its frames)")
    s.add_argument("-o", "--output", required=True, metavar="OUT", help="output folder")
    s.add_argument("--matching", default="auto", metavar="auto|identity|cpd|MATCHDIR",
                   help="identity for a dynamic mesh, CPD registration, or a saved matching "
                        "(default auto: identity when every frame has frame 0's vertices and triangles)")
    _segment_options(s)
    _match_options(s)
    m = sub.add_parser("match", help="register every frame pair and save the matching")
    m.add_argument("inputs", nargs="+", metavar="INPUT", help="mesh files in frame order, a directory or a glob")
    m.add_argument("-o", "--output", required=True, metavar="MATCHDIR", help="output folder")
    m.add_argument("-q", "--quiet", action="store_true", help="no progress bar, no summary")
    _match_options(m)
    d = sub.add_parser("demo", help="generate the built-in sequence, segment it and compare with the truth")
    d.add_argument("-o", "--output", required=True, metavar="OUT", help="output folder")
    d.add_argument("--noise", type=_fraction, default=0.0, help="noise, fraction of the diagonal (default 0)")
    d.add_argument("--frames", type=int, default=12, help="frames (default 12)")
    d.add_argument("--vertices", type=int, default=6000, help="about this many vertices (default 6000)")
    d.add_argument("-q", "--quiet", action="store_true", help="no progress bar")
    return parser


def _summary(result, out: str) -> str:
    final = [c for c in result.clusters if c["final"]]
    kinds = {k: sum(c["kind"] == k for c in final) for k in ("static", "stretched", "rigid")}
    p = result.parameters
    return (f"{len(result.labels)} frames, {len(final)} clusters ({kinds['static']} static, "
            f"{kinds['stretched']} stretched, {kinds['rigid']} rigid); t_static {p['t_static_fraction']:.3g}, "
            f"t_transf {p['t_transf_fraction']:.3g} of the diagonal -> {out}")


def _registration_warnings(caught) -> None:
    """Each registration warning as one line on stderr."""
    from .matching.options import RegistrationWarning

    for w in caught:
        if issubclass(w.category, RegistrationWarning):
            print(f"meshseq: warning: {w.message}", file=sys.stderr)
        else:
            warnings.showwarning(w.message, w.category, w.filename, w.lineno)


def run_segment(args) -> int:
    if args.neighbours < 0:
        raise SystemExit("meshseq: --neighbours must be >= 0")
    if args.min_cluster >= 1:
        raise SystemExit("meshseq: --min-cluster must be below 1")
    if args.relax_rounds is not None and args.relax_rounds < 0:
        raise SystemExit("meshseq: --relax-rounds must be >= 0")
    if args.splits is not None and args.splits < -1:
        raise SystemExit("meshseq: --splits must be >= -1")
    if args.merge_limit is not None and not args.merge_limit >= 0:
        raise SystemExit("meshseq: --merge-limit must be >= 0")
    if args.stride is not None and args.stride < 1:
        raise SystemExit("meshseq: --stride must be >= 1")
    stage = _core.OutputDir(os.fspath(args.output))  # refuses an unwritable OUT before any work
    try:
        if not args.inputs and args.matching in ("auto", "identity", "cpd"):
            raise ValueError("no INPUT given (INPUT may be left out only with --matching MATCHDIR)")
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            result = segment(args.inputs, t_static=args.t_static, t_transf=args.t_transf, absolute=args.absolute,
                             error=args.error, neighbours=args.neighbours, min_cluster=args.min_cluster,
                             relax_rounds=args.relax_rounds, merge_limit=args.merge_limit,
                             splits=args.splits, stride=args.stride, matching=args.matching,
                             match_options=_options(args),
                             progress=not args.quiet)
        _registration_warnings(caught)
        save_segmentation(result, args.output, preview=not args.no_preview, quiet=args.quiet, stage=stage)
    except BaseException:
        stage.discard()
        raise
    if not args.quiet:
        print(_summary(result, args.output))
    return 0


def run_match(args) -> int:
    import warnings

    from .io.frames import FrameSource
    from .matching.sequence import RegistrationWarning, match_sequence

    options = _options(args)
    stage = _core.OutputDir(os.fspath(args.output))
    try:
        src = FrameSource(args.inputs)
        if len(src) < 2:
            raise _core.MeshError(f"{src.name(0)}: a sequence needs at least 2 frames, got 1")
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RegistrationWarning)
            store = match_sequence(src, options, stage.path("m"), progress=not args.quiet)
        # The staged folder's content becomes MATCHDIR's.
        for name in os.listdir(stage.path("m")):
            os.replace(os.path.join(stage.path("m"), name), stage.path(name))
        os.rmdir(stage.path("m"))
        stage.commit()
    except BaseException:
        stage.discard()
        raise
    for w in store.warnings:
        print(f"meshseq: warning: {w}", file=sys.stderr)
    if not args.quiet:
        print(f"{len(src)} frames, {len(store)} pairs matched -> {args.output}")
    return 0


def run_demo(args) -> int:
    from .synthetic import articulated_tube

    stage = _core.OutputDir(os.fspath(args.output))
    try:
        seq = articulated_tube(frames=args.frames, vertices=args.vertices, noise=args.noise)
        result = segment(seq.frames, progress=not args.quiet)
        save_segmentation(result, args.output, quiet=args.quiet, stage=stage)
    except BaseException:
        stage.discard()
        raise
    labels = result.labels[0]
    print(_summary(result, args.output))
    print(f"adjusted Rand index against the truth: {adjusted_rand_index(labels, seq.parts):.4f}")
    for k, (kind, start) in enumerate(zip(seq.kinds, seq.starts)):
        ids, counts = np.unique(labels[seq.parts == k], return_counts=True)
        c = result.cluster(int(ids[counts.argmax()]))
        print(f"part {k}: truth {kind:9s} from frame {start:2d} | found cluster {c['id']:3d} {c['kind']:9s} "
              f"from frame {c['first_frame']:2d} ({counts.max() / counts.sum():.1%} of the part)")
    return 0


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return {"segment": run_segment, "match": run_match, "demo": run_demo}[args.command](args)
    except (_core.MeshError, ValueError, OSError) as e:
        print(f"meshseq: {e}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("meshseq: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
