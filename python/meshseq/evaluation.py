"""Agreement between segmentations (numpy only)."""

from __future__ import annotations

import numpy as np


def adjusted_rand_index(a: np.ndarray, b: np.ndarray) -> float:
    """Adjusted Rand index (Hubert & Arabie 1985) of two labellings of the same items.

    1 for identical partitions (up to renaming), about 0 for independent ones.
    """
    a, b = np.asarray(a).ravel(), np.asarray(b).ravel()
    if a.shape != b.shape:
        raise ValueError("labellings differ in length")
    _, ai = np.unique(a, return_inverse=True)
    _, bi = np.unique(b, return_inverse=True)
    table = np.zeros((ai.max() + 1, bi.max() + 1), dtype=np.int64)
    np.add.at(table, (ai, bi), 1)

    def pairs(x):
        x = np.asarray(x, dtype=np.float64)
        return float((x * (x - 1) / 2).sum())

    index = pairs(table)
    ra, rb = pairs(table.sum(1)), pairs(table.sum(0))
    total = pairs([len(a)])
    expected = ra * rb / total if total else 0.0
    maximum = (ra + rb) / 2
    if maximum == expected:
        return 1.0
    return (index - expected) / (maximum - expected)
