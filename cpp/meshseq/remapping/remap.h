// remap_labels: the final labels of frame-0 vertices carried to the vertices of frame i
// (paper 4.6).
//
// Inputs  frame (V, F) of frame i; tracked[a]: the vertex of frame i that frame-0 vertex a is
//         tracked to (or -1); labels0[a]: the final cluster of a.
// Output  one label per vertex of frame i, none left without:
//   1. a vertex reached by frame-0 vertices takes their majority (ties: the smallest id);
//   2. unreached vertices take the label most frequent among their labelled neighbours on
//      frame i's own mesh, in waves (region growing) until no vertex can take one;
//   3. a connected component with no labelled vertex takes, vertex by vertex, the label of
//      the nearest labelled vertex;
//   4. with min_piece > 0, a piece of a label (connected on frame i's mesh) cut off from its
//      largest piece and under min_piece vertices, that borders another label, takes the one
//      it shares most edges with: frame 0's clusters are connected, and such specks are where
//      the carried vertices of two clusters overlap (min_piece: min_cluster of frame i's
//      vertices, the size below which frame 0 keeps no cluster).
// Stats: how many vertices each rule labelled (rejoined: changed by 4).
#pragma once
#include <vector>

#include "meshseq/mesh.h"

namespace meshseq {

struct RemapStats {
  std::size_t matched = 0, voted = 0, nearest = 0, rejoined = 0;
};

std::vector<int> remap_labels(const TriangleMesh& frame, const std::vector<int>& tracked,
                              const std::vector<int>& labels0, RemapStats* stats = nullptr, std::size_t min_piece = 0);

}  // namespace meshseq
