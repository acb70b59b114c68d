// Adjacency: vertex neighbourhoods of a triangle mesh in compressed rows.
//
// Built from the triangle list F (#F by 3 vertex indices into 0..n-1), so that it holds
// for any triangle soup, manifold or not (Surface_mesh refuses non-manifold faces).
// neighbours(v) lists the vertices sharing an edge with v, each once.
// Adjacency(mesh) also takes vertices at exactly the same position as one (a mesh saved
// unwelded, as STL and some exporters do, or split along its texture seams): each has the
// neighbours of all of them, so that a surface stays connected across its seams. (It does
// not list a vertex's own duplicates.)
// adjacent_label_pairs(adj, labels): every pair (a, b), a < b, of labels that some edge joins.
// clusters_within(adj, labels, rings): for every vertex, the labels within `rings` edges of it
// (its own included), ascending.
#pragma once
#include <array>
#include <cstdint>
#include <set>
#include <utility>
#include <vector>

#include "meshseq/mesh.h"

namespace meshseq {

class Adjacency {
 public:
  Adjacency() = default;
  Adjacency(std::size_t n, const std::vector<std::array<int, 3>>& F);
  explicit Adjacency(const TriangleMesh& m);
  std::size_t size() const { return offsets_.empty() ? 0 : offsets_.size() - 1; }
  struct Range {
    const int* b;
    const int* e;
    const int* begin() const { return b; }
    const int* end() const { return e; }
    std::size_t size() const { return static_cast<std::size_t>(e - b); }
  };
  Range neighbours(int v) const { return {nbr_.data() + offsets_[v], nbr_.data() + offsets_[v + 1]}; }

 private:
  std::vector<std::int64_t> offsets_;
  std::vector<int> nbr_;
};

std::set<std::pair<int, int>> adjacent_label_pairs(const Adjacency& adj, const std::vector<int>& labels);
std::vector<std::vector<int>> clusters_within(const Adjacency& adj, const std::vector<int>& labels, int rings);

}  // namespace meshseq
