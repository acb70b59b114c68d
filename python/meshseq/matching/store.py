"""MatchDir: a saved matching, read by `meshseq segment --matching DIR` and `meshseq-segment`.

A folder of NumPy .npy files (the documented NPY format, readable without Python) and two
text files; see docs/matching.md:

    matching.json                 frames, vertex counts, options, per-pair quality and warnings
    frames.txt                    the frame paths, one a line (empty for arrays)
    pair_0000.map.npy             int32 (n_0,): vertex of frame 1 of every vertex of frame 0
    pair_0000.displacement.npy    float64 (n_0, 3): displacement of every vertex of frame 0
    pair_0001.map.npy ...
"""

from __future__ import annotations

import json
import os
from dataclasses import asdict

import numpy as np

from .. import _core
from .options import DISTORTION_LIMIT, FLIP_LIMIT, MatchOptions, PairMatch


def _failure(p: dict) -> str:
    """What went wrong with a failed pair, from its quality figures."""
    if p["distortion"] > DISTORTION_LIMIT:
        return "distorts the surface"
    if p.get("flipped", 0.0) > FLIP_LIMIT:
        return "turns part of the surface inside out, as a mirror would"
    return "misses parts of it"


class MatchDir:
    """Writing: MatchDir.create(path, frame_paths, counts, options), put(i, PairMatch),
    close(); reading: MatchDir.open(path), map(i), displacement(i), len()."""

    def __init__(self, path: str, doc: dict):
        self.path, self.doc = path, doc

    # -- writing ------------------------------------------------------------------------
    @classmethod
    def create(cls, path: str, frame_paths: list[str], counts: list[int], options: MatchOptions) -> "MatchDir":
        os.makedirs(path, exist_ok=True)
        doc = {"format": "meshseq-matching", "version": 1, "frames": len(counts), "vertex_counts": counts,
               "inputs": [os.path.abspath(p) for p in frame_paths], "options": asdict(options), "pairs": []}
        return cls(path, doc)

    @staticmethod
    def pair_file(path: str, i: int, what: str) -> str:
        """The file of pair i's `what` ("map" or "displacement") in the matching folder path."""
        return os.path.join(path, f"pair_{i:04d}.{what}.npy")

    def put(self, i: int, m: PairMatch) -> None:
        """Store pair i (replacing it if it is there already)."""
        np.save(self.pair_file(self.path, i, "map"), m.map.astype(np.int32))
        np.save(self.pair_file(self.path, i, "displacement"), m.displacement.astype(np.float64))
        self._enter({"pair": i, "failed": m.failed, **m.quality})

    def entry(self, i: int) -> dict:
        """Pair i's record in matching.json (quality figures, failed)."""
        return next(p for p in self.doc["pairs"] if p["pair"] == i)

    def adopt(self, other: "MatchDir", i: int) -> None:
        """Move pair i of the matching other (another folder) into this one, replacing it."""
        for what in ("map", "displacement"):
            os.replace(self.pair_file(other.path, i, what), self.pair_file(self.path, i, what))
        self._enter(other.entry(i))

    def _enter(self, entry: dict) -> None:
        i = entry["pair"]
        pairs = self.doc["pairs"]
        at = next((k for k, p in enumerate(pairs) if p["pair"] == i), None)
        if at is None:
            pairs.append(entry)
            pairs.sort(key=lambda p: p["pair"])  # in pair order, whatever order they were matched in
        else:
            pairs[at] = entry

    def close(self) -> None:
        self.doc["warnings"] = [f"frames {p['pair']} -> {p['pair'] + 1} could not be registered: the fit "
                                f"{_failure(p)}: median edge length change {np.expm1(p['distortion']):.0%}, "
                                f"coverage {p['coverage']:.1f} edges, {p.get('flipped', 0.0):.0%} of the surface "
                                f"inside out; its displacements are not trustworthy"
                                for p in self.doc["pairs"] if p["failed"]]
        with open(os.path.join(self.path, "frames.txt"), "w") as f:
            f.write("".join(p + "\n" for p in self.doc["inputs"]))
        with open(os.path.join(self.path, "matching.json"), "w") as f:
            json.dump(self.doc, f, indent=1)

    # -- reading ------------------------------------------------------------------------
    @classmethod
    def open(cls, path: str) -> "MatchDir":
        meta = os.path.join(path, "matching.json")
        try:
            with open(meta) as f:
                doc = json.load(f)
        except FileNotFoundError:
            raise _core.MeshError(f"{path}: not a saved matching (no matching.json)") from None
        except json.JSONDecodeError as e:
            raise _core.MeshError(f"{meta}: broken JSON ({e})") from None
        if doc.get("format") != "meshseq-matching":
            raise _core.MeshError(f"{meta}: not a meshseq matching")
        return cls(path, doc)

    def __len__(self) -> int:
        return self.doc["frames"] - 1

    def _load(self, i: int, what: str, shape_tail: tuple) -> np.ndarray:
        p = self.pair_file(self.path, i, what)
        try:
            a = np.load(p, mmap_mode="r")
        except (OSError, ValueError) as e:
            raise _core.MeshError(f"{p}: cannot read ({e})") from None
        n = self.doc["vertex_counts"][i]
        if a.shape != (n, *shape_tail):
            raise _core.MeshError(f"{p}: shape {a.shape}, expected {(n, *shape_tail)}")
        return a

    def map(self, i: int) -> np.ndarray:
        m = np.asarray(self._load(i, "map", ()), dtype=np.int64)
        if len(m) and (m.min() < 0 or m.max() >= self.doc["vertex_counts"][i + 1]):
            raise _core.MeshError(f"{self.path}: pair {i} maps outside frame {i + 1}")
        return m

    def displacement(self, i: int) -> np.ndarray:
        return np.asarray(self._load(i, "displacement", (3,)), dtype=np.float64)

    @property
    def warnings(self) -> list[str]:
        return self.doc.get("warnings", [])
