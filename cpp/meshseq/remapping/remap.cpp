#include "meshseq/remapping/remap.h"

#include <algorithm>
#include <map>
#include <stdexcept>

#include "meshseq/matching/projection.h"
#include "meshseq/segmentation/adjacency.h"
#include "meshseq/segmentation/boundary_relaxation.h"

namespace meshseq {

std::vector<int> remap_labels(const TriangleMesh& frame, const std::vector<int>& tracked,
                              const std::vector<int>& labels0, RemapStats* stats, std::size_t min_piece) {
  if (tracked.size() != labels0.size()) throw std::invalid_argument("remap: tracked and labels differ in length");
  const std::size_t n = frame.V.size();
  RemapStats st;
  std::vector<std::map<int, int>> votes(n);
  for (std::size_t a = 0; a < tracked.size(); ++a) {
    const int b = tracked[a];
    if (b < 0) continue;
    if (static_cast<std::size_t>(b) >= n) throw std::invalid_argument("remap: tracked vertex out of range");
    ++votes[b][labels0[a]];
  }
  std::vector<int> label(n, -1);
  for (std::size_t b = 0; b < n; ++b)
    if (!votes[b].empty()) {
      label[b] = majority(votes[b]);
      ++st.matched;
    }
  // Region growing on frame i's own mesh, one wave at a time so that the order of the
  // vertices does not bias the vote.
  const Adjacency adj(frame);
  st.voted = grow_labels(adj, label);
  // Components with no labelled vertex: the nearest labelled vertex.
  std::vector<Eigen::Vector3d> labelled_pts, orphans;
  std::vector<int> labelled_ids, orphan_ids;
  for (std::size_t b = 0; b < n; ++b) {
    if (label[b] >= 0) {
      labelled_pts.push_back(frame.V[b]);
      labelled_ids.push_back(label[b]);
    } else {
      orphans.push_back(frame.V[b]);
      orphan_ids.push_back(static_cast<int>(b));
    }
  }
  if (!orphans.empty() && !labelled_pts.empty()) {
    const std::vector<int> near = nearest_vertices(labelled_pts, orphans);
    for (std::size_t k = 0; k < orphans.size(); ++k) label[orphan_ids[k]] = labelled_ids[near[k]];
    st.nearest = orphans.size();
  }
  // Pieces of a label cut off from its largest piece, under min_piece vertices, that border
  // another label rejoin the one they share most edges with.
  if (min_piece > 0) {
    std::vector<int> ids = label;
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    const std::vector<int> before = label;
    reconnect(adj, label, ids, [&](int, const std::vector<int>& piece) { return piece.size() < min_piece; });
    for (std::size_t b = 0; b < n; ++b) st.rejoined += label[b] != before[b];
  }
  if (stats) *stats = st;
  return label;
}

}  // namespace meshseq
