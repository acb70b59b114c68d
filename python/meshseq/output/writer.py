"""Writing a Segmentation to an output folder, all or nothing (docs/output.md).

OUT/segmentation.json   the document (clusters, parameters, events)
OUT/labels.npz          frame_0000, frame_0001, ...: int32 cluster id of every vertex
OUT/frames/frame_NNNN.ply  each frame coloured by cluster, int vertex property "cluster"
OUT/preview.png         a few frames side by side, coloured by cluster
Everything is staged beside OUT and moved in place at the end (meshseq._core.OutputDir),
so a failure leaves OUT as it was.
"""

from __future__ import annotations

import json
import os

import numpy as np

from .. import _core
from ..progress import Progress
from .render import preview_image


def preview_frames(n: int, count: int = 4) -> list[int]:
    """Frame indices shown in the preview: `count` frames spread over the sequence."""
    return sorted(set(np.linspace(0, n - 1, min(count, n)).round().astype(int).tolist()))


def colour_lookup(result):
    """labels -> (n,3) uint8 colours: the palette of the final clusters on frame 0."""
    V0, F0 = result.frames.mesh(0)
    palette = _core.cluster_palette(F0, np.asarray(result.labels[0], dtype=np.int32), V0)
    ids = np.array(sorted(palette), dtype=np.int64)
    table = np.array([palette[i] for i in ids], dtype=np.uint8).reshape(-1, 3)

    def lookup(labels: np.ndarray) -> np.ndarray:
        pos = np.clip(np.searchsorted(ids, labels), 0, max(len(ids) - 1, 0))
        rgb = table[pos] if len(ids) else np.zeros((len(labels), 3), np.uint8)
        known = (ids[pos] == labels) if len(ids) else np.zeros(len(labels), bool)
        rgb[~known] = 128
        return rgb

    return lookup


def save_segmentation(result, out: str, preview: bool = True, quiet: bool = True,
                      stage: "_core.OutputDir | None" = None) -> None:
    stage = stage or _core.OutputDir(os.fspath(out))
    try:
        src, n = result.frames, len(result.labels)
        with open(stage.path("segmentation.json"), "w") as f:
            json.dump(result.document, f, indent=1)
        np.savez_compressed(stage.path("labels.npz"),
                            **{f"frame_{k:04d}": np.asarray(result.labels[k], dtype=np.int32) for k in range(n)})
        os.mkdir(stage.path("frames"))
        shown = preview_frames(n) if preview else []
        lut = colour_lookup(result)
        panels = []
        bar = Progress("writing", n, not quiet)
        for k in range(n):
            V, F = src.mesh(k)
            lab = np.asarray(result.labels[k], dtype=np.int32)
            rgb = lut(lab)
            _core.write_ply(stage.path(f"frames/frame_{k:04d}.ply"), V, F, lab, rgb)
            if k in shown:
                panels.append((V, F, rgb))
            bar.step()
        bar.close()
        if preview:
            with open(stage.path("preview.png"), "wb") as f:
                f.write(preview_image(panels))
        stage.commit()
    except BaseException:
        stage.discard()
        raise
