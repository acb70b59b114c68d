"""Software rendering of coloured meshes for preview images (numpy only).

render_mesh(V, F, colours, view, size) draws one mesh with flat Lambert shading by
splatting barycentric samples of every triangle into a z-buffer; preview_image puts a
few frames side by side in one PNG.
"""

from __future__ import annotations

import numpy as np

from .png import encode_png


def view_basis(V: np.ndarray) -> np.ndarray:
    """A 3x3 basis (rows: image right, image up, towards the viewer) for a side view.

    The principal axes of frame 0: the longest is image-right, the view looks along the
    thinnest; "up" is the remaining one, flipped to agree with +y when the data have it.
    """
    c = V - V.mean(axis=0)
    _, _, vt = np.linalg.svd(c[:: max(1, len(c) // 20000)], full_matrices=False)
    right, up, toward = vt[0], vt[1], vt[2]
    if up[1] < 0:
        up = -up
    if np.dot(np.cross(right, up), toward) < 0:
        toward = -toward
    return np.stack([right, up, toward])


def render_mesh(V: np.ndarray, F: np.ndarray, colours: np.ndarray, basis: np.ndarray, size: int,
                bounds: tuple[np.ndarray, float] | None = None) -> np.ndarray:
    """Render to an (size, size, 3) uint8 image.

    V (n,3), F (m,3) int, colours (n,3) uint8 per vertex (each triangle takes the colour
    of its first vertex), basis from view_basis, bounds (centre (2,), half extent) shared
    by panels so that frames keep one scale.
    """
    P = V @ basis.T
    if bounds is None:
        lo, hi = P[:, :2].min(0), P[:, :2].max(0)
        bounds = ((lo + hi) / 2, float((hi - lo).max()) / 2 * 1.08 + 1e-12)
    centre, half = bounds
    scale = (size / 2) / half
    px = (P[:, 0] - centre[0]) * scale + size / 2
    py = size / 2 - (P[:, 1] - centre[1]) * scale
    pz = P[:, 2]
    a, b, c = F[:, 0], F[:, 1], F[:, 2]
    e1, e2 = V[b] - V[a], V[c] - V[a]
    nrm = np.cross(e1, e2) @ basis.T
    nrm /= np.linalg.norm(nrm, axis=1, keepdims=True) + 1e-30
    light = np.array([0.35, 0.45, 0.82])
    shade = 0.3 + 0.7 * np.abs(nrm @ light)
    col = colours[a].astype(np.float64) * shade[:, None]
    # Samples per edge from the projected size of each triangle.
    ext = np.maximum.reduce([np.hypot(px[a] - px[b], py[a] - py[b]), np.hypot(px[b] - px[c], py[b] - py[c]),
                             np.hypot(px[c] - px[a], py[c] - py[a])])
    k = np.clip(np.ceil(ext * 1.5), 1, 64).astype(int)
    img = np.full((size, size, 3), 255, dtype=np.uint8)
    zbuf = np.full(size * size, np.inf)
    cbuf = np.zeros((size * size, 3))
    for kk in np.unique(k):
        tri = np.nonzero(k == kk)[0]
        i, j = np.meshgrid(np.arange(kk + 1), np.arange(kk + 1), indexing="ij")
        keep = i + j <= kk
        u, v = (i[keep] / kk)[None, :], (j[keep] / kk)[None, :]
        w = 1 - u - v
        sx = w * px[a[tri], None] + u * px[b[tri], None] + v * px[c[tri], None]
        sy = w * py[a[tri], None] + u * py[b[tri], None] + v * py[c[tri], None]
        sz = w * pz[a[tri], None] + u * pz[b[tri], None] + v * pz[c[tri], None]
        ix, iy = np.floor(sx).astype(int).ravel(), np.floor(sy).astype(int).ravel()
        ok = (ix >= 0) & (ix < size) & (iy >= 0) & (iy < size)
        pix = (iy * size + ix)[ok]
        depth = -sz.ravel()[ok]  # nearer to the viewer = smaller
        tcol = np.repeat(tri, u.shape[1])[ok]
        order = np.lexsort((depth, pix))
        pix, depth, tcol = pix[order], depth[order], tcol[order]
        first = np.ones(len(pix), dtype=bool)
        first[1:] = pix[1:] != pix[:-1]
        pix, depth, tcol = pix[first], depth[first], tcol[first]
        better = depth < zbuf[pix]
        zbuf[pix[better]] = depth[better]
        cbuf[pix[better]] = col[tcol[better]]
    hit = np.isfinite(zbuf)
    img.reshape(-1, 3)[hit] = np.clip(cbuf[hit], 0, 255).astype(np.uint8)
    return img


def preview_image(frames: list[tuple[np.ndarray, np.ndarray, np.ndarray]], size: int = 360) -> bytes:
    """PNG bytes of the frames side by side; each frame is (V, F, colours (n,3) uint8)."""
    basis = view_basis(frames[0][0])
    allp = np.concatenate([f[0] @ basis.T for f in frames])
    lo, hi = allp[:, :2].min(0), allp[:, :2].max(0)
    bounds = ((lo + hi) / 2, float((hi - lo).max()) / 2 * 1.05 + 1e-12)
    panels = [render_mesh(V, F, C, basis, size, bounds) for V, F, C in frames]
    gap = np.full((size, 6, 3), 255, dtype=np.uint8)
    row = [panels[0]]
    for p in panels[1:]:
        row += [gap, p]
    return encode_png(np.concatenate(row, axis=1))
