// Patches of a surface: the vertices nearest a centre along the mesh (Dijkstra over its edges,
// by edge length), so that a patch never jumps across a gap to another part of the surface
// (two legs side by side are close in space and far along the surface).
//
// surface_patches(mesh, centres, k) -> (#centres) rows of k vertex indices
//   row c: the k vertices nearest centres[c] along the mesh, nearest first (the centre itself
//   first); a row is padded with -1 when the centre's component has fewer than k vertices.
// Cost: about k log k per centre; thread-safe, no global state.
#pragma once
#include <vector>

#include "meshseq/mesh.h"

namespace meshseq {

std::vector<std::vector<int>> surface_patches(const TriangleMesh& mesh, const std::vector<int>& centres,
                                              std::size_t k);

}  // namespace meshseq
