"""Frames of a sequence, read one at a time.

FrameSource wraps either mesh files (read on demand) or (V, F) arrays given by the caller,
behind one interface: len(src), src.mesh(k) -> (V (n,3) float64, F (m,3) int32),
src.vertices(k) -> V alone, src.name(k).
A file is parsed once: its arrays are then copied, as raw binary, to a private temporary folder
(under ~/.cache when the temporary folder is in memory, tmpfs; removed with the source), and
later reads load the copy (np.fromfile with the shape kept here: a .npy header, parsed at every
load, was a third of the time of reading a copy). The whole-sequence stage reads every
frame at each of its passes, and parsing OBJ text each time was most of the run; memory still
holds only the frames in use (method notes: two frames at a time). The copies take at most
`budget` bytes (default: a quarter of the free space where they go, as the C++
FrameCache); frames past it are parsed again.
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


def copy_root() -> str:
    """Where frame copies go: the temporary folder, unless it lives in memory (tmpfs), where
    copies would cost the memory they are meant to save; then ~/.cache (the C++ FrameCache's)."""
    return _core.frame_copy_root()


def default_copy_budget() -> int:
    """A quarter of the free space where the copies go (the C++ default_copy_budget)."""
    return _core.default_copy_budget()


def _load(path: str, dtype, rows: int) -> np.ndarray:
    """A (rows, 3) array of dtype saved raw at path; ValueError when the file is short."""
    return np.fromfile(path, dtype=dtype).reshape(rows, 3)


class FrameSource:
    """The frames of a sequence: files read on demand (copied in binary within `budget` bytes
    on disk; None: default_copy_budget()), or arrays held by the caller."""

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
        self._copies: dict[int, tuple[str, str, int, int]] = {}  # V path, F path, rows of V, rows of F
        self._folder = None  # tempfile.TemporaryDirectory, made at the first copy
        self._budget = default_copy_budget() if budget is None else budget
        self.copied_bytes = 0

    def __len__(self) -> int:
        return len(self.paths) if self.paths is not None else len(self._arrays)

    def name(self, k: int) -> str:
        return self.paths[k] if self.paths is not None else f"frame {k}"

    def spec(self, k: int):
        """What a worker process needs to read frame k: its path, or its arrays."""
        return self.paths[k] if self.paths is not None else self._arrays[k]

    def mesh(self, k: int) -> MeshArrays:
        """Frame k's (V, F)."""
        if self.paths is None:
            return self._arrays[k]
        copy = self._from_copy(k, faces=True)
        if copy is not None:
            return copy
        V, F = read_mesh(self.paths[k])
        self._copy(k, V, F)
        return V, F

    def vertices(self, k: int) -> np.ndarray:
        """Frame k's V alone (what the steps of a dynamic mesh and the tracking read)."""
        copy = self._from_copy(k, faces=False) if self.paths is not None else None
        return copy[0] if copy is not None else self.mesh(k)[0]

    def _from_copy(self, k: int, faces: bool):
        """(V, F) of frame k from its copy, F None unless `faces`; None when there is no copy. A
        copy gone missing or short is dropped, so that the file is parsed again."""
        if k not in self._copies:
            return None
        pv, pf, n, m = self._copies[k]
        try:
            return _load(pv, np.float64, n), _load(pf, np.int32, m) if faces else None
        except (OSError, ValueError):
            del self._copies[k]
            return None

    def _copy(self, k: int, V: np.ndarray, F: np.ndarray) -> None:
        import tempfile

        bytes_ = V.nbytes + F.nbytes
        if self.copied_bytes + bytes_ > self._budget:
            return
        try:
            if self._folder is None:
                self._folder = tempfile.TemporaryDirectory(prefix="meshseq-frames-", dir=copy_root())
            pv = os.path.join(self._folder.name, f"frame_{k}.V.f64")
            pf = os.path.join(self._folder.name, f"frame_{k}.F.i32")
            np.ascontiguousarray(V, dtype=np.float64).tofile(pv)
            np.ascontiguousarray(F, dtype=np.int32).tofile(pf)
        except OSError:  # a full disk: parse this frame again next time
            return
        self._copies[k] = (pv, pf, len(V), len(F))
        self.copied_bytes += bytes_
