#include "meshseq/matching/surface_patches.h"

#include <functional>
#include <limits>
#include <queue>
#include <stdexcept>
#include <utility>

#include "meshseq/segmentation/adjacency.h"

namespace meshseq {

std::vector<std::vector<int>> surface_patches(const TriangleMesh& mesh, const std::vector<int>& centres,
                                              std::size_t k) {
  const Adjacency adj(mesh.V.size(), mesh.F);
  std::vector<std::vector<int>> out;
  out.reserve(centres.size());
  using Item = std::pair<double, int>;  // (distance along the mesh, vertex)
  // Tentative distances, -1 once settled; reset after each centre through `touched`.
  std::vector<double> best(mesh.V.size(), std::numeric_limits<double>::infinity());
  std::vector<int> touched;
  for (int c : centres) {
    if (c < 0 || static_cast<std::size_t>(c) >= mesh.V.size()) throw std::invalid_argument("surface_patches: no such centre");
    std::vector<int> row;
    row.reserve(k);
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
    open.emplace(0.0, c);
    best[c] = 0.0;
    touched.push_back(c);
    while (!open.empty() && row.size() < k) {
      const auto [d, v] = open.top();
      open.pop();
      if (d > best[v]) continue;  // stale, or settled (-1)
      row.push_back(v);
      best[v] = -1.0;
      for (int u : adj.neighbours(v)) {
        if (best[u] < 0.0) continue;
        const double du = d + (mesh.V[u] - mesh.V[v]).norm();
        if (du < best[u]) {
          if (best[u] == std::numeric_limits<double>::infinity()) touched.push_back(u);
          best[u] = du;
          open.emplace(du, u);
        }
      }
    }
    for (int u : touched) best[u] = std::numeric_limits<double>::infinity();
    touched.clear();
    row.resize(k, -1);
    out.push_back(std::move(row));
  }
  return out;
}

}  // namespace meshseq
