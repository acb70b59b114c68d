"""The meshseq command line.

    meshseq segment INPUT... -o OUT [--t-static F] [--t-transf F] [--absolute]
                    [--error average|max|difference] [--neighbours N] [--min-cluster F]
                    [--no-preview] [--quiet]
    meshseq demo -o OUT [--noise F] [--frames N] [--vertices N] [--quiet]

Bad input or output gets one line on stderr naming the file and the problem, exit 1;
bad usage exit 2. OUT is written all or nothing.
"""

from __future__ import annotations

import argparse
import os
import sys

import numpy as np

from . import _core
from .evaluation import adjusted_rand_index
from .output.writer import save_segmentation
from .segmentation.api import ERROR_TYPES, segment


def _fraction(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}")
    if not np.isfinite(v) or v < 0:
        raise argparse.ArgumentTypeError(f"must be a non-negative number: {text!r}")
    return v


def _segment_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--t-static", type=_fraction, default=None,
                   help="static threshold, fraction of frame 0's bounding-box diagonal (default: from the data)")
    p.add_argument("--t-transf", type=_fraction, default=None,
                   help="rigid/stretch tolerance, fraction of the diagonal (default: from the data)")
    p.add_argument("--absolute", action="store_true", help="--t-static and --t-transf are in input units")
    p.add_argument("--error", choices=ERROR_TYPES, default="difference",
                   help="error E_T ordering clusters and checking them at later frames (default: difference)")
    p.add_argument("--neighbours", type=int, default=3, help="n of the extended cluster (default 3)")
    p.add_argument("--min-cluster", type=_fraction, default=0.03,
                   help="clusters under this fraction of the vertices are merged (default 0.03)")
    p.add_argument("--no-preview", action="store_true", help="do not render preview.png")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress bar, no summary")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="meshseq", description="Motion-based segmentation of mesh sequences.")
    sub = parser.add_subparsers(dest="command", required=True)
    s = sub.add_parser("segment", help="segment a mesh sequence")
    s.add_argument("inputs", nargs="+", metavar="INPUT", help="mesh files in frame order, a directory or a glob")
    s.add_argument("-o", "--output", required=True, metavar="OUT", help="output folder")
    _segment_options(s)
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


def run_segment(args) -> int:
    if args.neighbours < 0:
        raise SystemExit("meshseq: --neighbours must be >= 0")
    if args.min_cluster >= 1:
        raise SystemExit("meshseq: --min-cluster must be below 1")
    stage = _core.OutputDir(os.fspath(args.output))  # refuses an unwritable OUT before any work
    try:
        result = segment(args.inputs, t_static=args.t_static, t_transf=args.t_transf, absolute=args.absolute,
                         error=args.error, neighbours=args.neighbours, min_cluster=args.min_cluster,
                         progress=not args.quiet)
        save_segmentation(result, args.output, preview=not args.no_preview, quiet=args.quiet, stage=stage)
    except BaseException:
        stage.discard()
        raise
    if not args.quiet:
        print(_summary(result, args.output))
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
        return run_segment(args) if args.command == "segment" else run_demo(args)
    except (_core.MeshError, ValueError, OSError) as e:
        print(f"meshseq: {e}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("meshseq: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
