"""Generated sequences with known parts, kinds and start frames, for the demo, the tests and
the benchmarks.

    tube.py        articulated_tube: a capped tube cut into a chain of parts (static,
                   stretched, rigid), the demo's sequence; tube_mesh; unconstrained_tube
    quadruped.py   quadruped: a branching figure whose legs, neck and head swing back and forth
    isosurface.py  marching tetrahedra, which meshes the quadruped
    sequence.py    SyntheticSequence, UnconstrainedSequence, decimated (every frame of a
                   dynamic sequence decimated on its own); the transforms, posing and truth
                   both generators share
"""

from .quadruped import PART_NAMES, quadruped
from .sequence import SyntheticSequence, UnconstrainedSequence, decimated
from .tube import articulated_tube, tube_mesh, unconstrained_tube

__all__ = ["PART_NAMES", "SyntheticSequence", "UnconstrainedSequence", "articulated_tube", "decimated", "quadruped",
           "tube_mesh", "unconstrained_tube"]
