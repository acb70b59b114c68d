"""What matching a frame pair is asked and what it gives, apart from the matching itself, so
that the command line, the saved matching and the segmentation of a dynamic mesh need not load
the registration (scipy's k-d tree and linear algebra take about half a second to import).

    MatchOptions    CPD's parameters and the refinements' (the one place their defaults are set)
    PROJECTIONS     the projections onto the next surface
    PairMatch       one pair's map, displacement and quality
    COVERAGE_LIMIT, DISTORTION_LIMIT, FLIP_LIMIT   the quality figures over which a pair failed
    RegistrationWarning   warned for a pair that could not be registered
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

PROJECTIONS = ("closest", "tangent")


@dataclass
class MatchOptions:
    """beta, lam (CPD's lambda), w, tol, max_iter: CPD's parameters and defaults (normalised
    units; Myronenko & Song 2010). patch: size of the rigid patches that refine CPD's result
    on the next surface, as a fraction of the vertices (default 0.03, the segmentation's
    smallest part; 0: CPD alone, as the paper; patches.py). projection: 'closest' (exact
    closest point on the next frame's triangles, the default) or 'tangent' (the paper's
    tangent plane of the nearest vertex). smoothing: Taubin iterations of both frames that the
    patches fit through (denoise.py): -1 derives them from the surfaces' roughness (one pair
    alone from its own, a sequence from the median over its pairs; none on clean surfaces),
    0 none. predict: in a sequence, register each pair (i >= 1) again starting from the motion
    of the pair before it, and keep that unless it fits the surface worse (sequence.py).
    workers: parallel worker processes over pairs (0: one per core)."""

    beta: float = 2.0
    lam: float = 2.0
    w: float = 0.1
    tol: float = 1e-5
    max_iter: int = 150
    patch: float = 0.03
    projection: str = "closest"
    smoothing: int = -1
    predict: bool = True
    workers: int = 0

    def __post_init__(self):
        if self.projection not in PROJECTIONS:
            raise ValueError(f"projection must be one of {', '.join(PROJECTIONS)}")
        if not self.beta > 0 or not self.lam > 0:
            raise ValueError("beta and lambda must be > 0")
        if not 0 <= self.w < 1:
            raise ValueError("w must be in [0, 1)")
        if self.max_iter < 1 or not self.tol > 0:
            raise ValueError("max_iter must be >= 1 and tol > 0")
        if not 0 <= self.patch < 1:
            raise ValueError("patch must be in [0, 1)")
        if self.smoothing < -1:
            raise ValueError("smoothing must be >= 0, or -1 (derived from the data)")

    def cpd(self) -> dict:
        d = asdict(self)
        return {k: d[k] for k in ("beta", "lam", "w", "tol", "max_iter")}


# A registration that covers the next frame leaves each of its vertices within about one
# edge of a registered point; three edge lengths on average means whole regions were missed.
COVERAGE_LIMIT = 3.0
# Articulated, rigid and locally stretched motions keep most edges' lengths: a registration
# that changes the median edge by more than 15 % squashed or blew up the surface to fit a
# shape it is not (measured: good pairs of the horse, camel, gears and generated sequences
# 0.009-0.063, unrelated shapes 0.195 and more; docs/matching.md).
DISTORTION_LIMIT = float(np.log(1.15))
# A registration keeps the surface's orientation: a triangle of frame i, at its registered
# vertices, faces the way frame i+1's surface faces there. A mirrored region (a symmetric head
# registered left onto right) keeps every edge length, so the distortion cannot see it, but
# turns its triangles inside out. Measured, as the fraction of frame i's area whose triangles
# face against frame i+1's surface: good pairs of the horse, camel, gears and generated tubes
# 0.0003-0.072; the camel pair whose head came out mirrored 0.241 (docs/matching.md).
FLIP_LIMIT = 0.15
@dataclass
class PairMatch:
    """map: (n_i,) int32, the vertex of frame i+1 of each vertex of frame i; displacement:
    (n_i, 3) float64, P - V; quality: coverage (mean distance from frame i+1's vertices to the
    nearest registered point, in median edge lengths), residual (mean distance from the
    registered points to the surface, same unit; residual_sd its standard deviation), distortion
    (median |log| edge length ratio), flipped (fraction of frame i's area registered inside
    out), roughness (denoise.roughness of the patches' points before any smoothing; None when
    they were not fitted so), smoothing (the Taubin iterations the patches fitted through),
    start ("rest", or "predicted" when the registration started from a predicted motion),
    iterations, converged; failed: whether the pair could not be registered (coverage,
    distortion or flipped over its limit); cpd: CPD's result (cpd.CPDResult) the rest was
    made from, for a pass that matches the pair again with other patches (not saved)."""

    map: np.ndarray
    displacement: np.ndarray
    quality: dict
    failed: bool
    cpd: Any = field(default=None, repr=False, compare=False)


class RegistrationWarning(UserWarning):
    """A frame pair could not be registered (see MatchDir.warnings)."""
