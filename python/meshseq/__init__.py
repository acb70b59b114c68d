"""meshseq: motion-based segmentation of mesh sequences.

A mesh sequence (an animation, or a 3D video whose meshes change every frame) is split
into regions that stay still, stretch uniformly or move rigidly, with the frame at which
each motion starts (Arcila et al., WSCG 2010; see docs/method.md).

    import meshseq
    result = meshseq.segment("frames/")          # paths, a directory, a glob, or (V, F) arrays
    result.labels[0]                             # cluster id of every vertex of frame 0
    result.clusters                              # kind, first_frame, parent, size, motions
    result.save("out/")                          # segmentation.json, labels.npz, frames/, preview.png
"""

from . import synthetic
from ._core import MeshError
from .evaluation import adjusted_rand_index
from .io.frames import read_mesh
from .segmentation.api import Segmentation, segment

__all__ = ["segment", "Segmentation", "read_mesh", "MeshError", "adjusted_rand_index", "synthetic"]
__version__ = "0.1.0"
