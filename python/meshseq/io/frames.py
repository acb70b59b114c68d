"""Frames of a sequence, read one at a time.

FrameSource wraps either mesh files (read on demand) or (V, F) arrays given by the caller,
behind one interface: len(src), src.mesh(k) -> (V (n,3) float64, F (m,3) int32), src.name(k).
Frames read from files are kept, read-only, while they fit a byte budget (default: a quarter
of the memory available at the start, as the C++ FrameCache): the whole-sequence stage reads
every frame at each of its passes, and a sequence that fits is then read from disk once; a
longer one keeps its first frames and reads the rest again, so memory stays within budget.
"""

from __future__ import annotations

import os
from typing import Sequence, Union

import numpy as np

from .. import _core

MeshArrays = tuple[np.ndarray, np.ndarray]
FramesLike = Union[str, os.PathLike, Sequence[Union[str, os.PathLike]], Sequence[MeshArrays]]


def read_mesh(path: str | os.PathLike) -> MeshArrays:
    """Read an OBJ, OFF or PLY mesh: (V (n,3) float64, F (m,3) int32). Raises MeshError."""
    return _core.read_mesh(os.fspath(path))


def check_arrays(V: np.ndarray, F: np.ndarray, name: str) -> MeshArrays:
    """Validate a (V, F) pair given in memory, with the same problems read_mesh reports."""
    V = np.asarray(V, dtype=np.float64)
    F = np.asarray(F)
    if V.ndim != 2 or V.shape[1] != 3:
        raise _core.MeshError(f"{name}: vertices must be an (n, 3) array, got shape {V.shape}")
    if F.ndim != 2 or F.shape[1] != 3:
        raise _core.MeshError(f"{name}: triangles must be an (m, 3) array, got shape {F.shape}")
    if len(V) == 0:
        raise _core.MeshError(f"{name}: empty mesh: no vertex")
    if len(F) == 0:
        raise _core.MeshError(f"{name}: empty mesh: no face")
    if not np.isfinite(V).all():
        k = int(np.nonzero(~np.isfinite(V).all(axis=1))[0][0])
        raise _core.MeshError(f"{name}: vertex {k} has a NaN or infinite coordinate")
    if F.min() < 0 or F.max() >= len(V):
        raise _core.MeshError(f"{name}: face index out of range ({len(V)} vertices)")
    return V, F.astype(np.int32)


def default_frame_budget() -> int:
    """A quarter of the memory available now (at least 64 MiB): the C++ default_frame_budget."""
    try:
        avail = os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError, AttributeError):
        avail = 0
    return max(64 << 20, avail // 4)


class FrameSource:
    """The frames of a sequence: files read on demand (kept within `budget` bytes; None: the
    default_frame_budget()), or arrays held by the caller."""

    def __init__(self, frames: FramesLike, budget: int | None = None):
        if isinstance(frames, (str, os.PathLike)):
            frames = [frames]
        frames = list(frames)
        if not frames:
            raise _core.MeshError("no input: the sequence is empty")
        if all(isinstance(f, (str, os.PathLike)) for f in frames):
            self.paths: list[str] | None = _core.expand_inputs([os.fspath(f) for f in frames])
            self._arrays: list[MeshArrays] | None = None
        else:
            self.paths = None
            self._arrays = [check_arrays(f[0], f[1], f"frame {k}") for k, f in enumerate(frames)]
        self._kept: dict[int, MeshArrays] = {}
        self._budget = default_frame_budget() if budget is None else budget
        self.kept_bytes = 0

    def __len__(self) -> int:
        return len(self.paths) if self.paths is not None else len(self._arrays)

    def name(self, k: int) -> str:
        return self.paths[k] if self.paths is not None else f"frame {k}"

    def spec(self, k: int):
        """What a worker process needs to read frame k: its path, or its arrays."""
        return self.paths[k] if self.paths is not None else self._arrays[k]

    def mesh(self, k: int) -> MeshArrays:
        """Frame k's (V, F); a kept frame's arrays are read-only (shared between calls)."""
        if self.paths is None:
            return self._arrays[k]
        if k in self._kept:
            return self._kept[k]
        V, F = read_mesh(self.paths[k])
        if self.kept_bytes + V.nbytes + F.nbytes <= self._budget:
            V.setflags(write=False)
            F.setflags(write=False)
            self._kept[k] = (V, F)
            self.kept_bytes += V.nbytes + F.nbytes
        return V, F
