// decimate: simplify a triangle mesh by edge collapse, keeping original vertices.
//
// Inputs  mesh (V, F), target (vertex count to stop at), seed (orders ties among equal
//         costs at random, so two calls with different seeds decimate differently)
// Output  the decimated mesh and, for each of its vertices, the index of the original
//         vertex it is (collapses keep one endpoint: a half-edge collapse), so that the
//         truth of a decimated frame stays known. CGAL Surface_mesh_simplification with
//         edge-length cost. Used to make unconstrained test and benchmark sequences.
#pragma once
#include <cstdint>
#include <vector>

#include "meshseq/mesh.h"

namespace meshseq {

struct Decimated {
  TriangleMesh mesh;
  std::vector<int> original;  // original vertex index of every kept vertex
};

Decimated decimate(const TriangleMesh& mesh, std::size_t target, std::uint64_t seed);

}  // namespace meshseq
