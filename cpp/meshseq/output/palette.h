// cluster_palette: one colour per cluster id, adjacent clusters in different colours.
//
// Inputs  adj (frame-0 adjacency), labels (cluster id of every vertex, -1 for none)
// Output  id -> RGB. Greedy colouring of the cluster adjacency graph, largest cluster
//         first, over Kelly's 20 colours of maximum contrast (K. L. Kelly, "Twenty-two
//         colors of maximum contrast", Color Engineering 3(6), 1965; white and black
//         left out); a cluster whose neighbours use them all takes the least used.
#pragma once
#include <array>
#include <cstdint>
#include <map>
#include <vector>

#include "meshseq/segmentation/adjacency.h"

namespace meshseq {

using Rgb = std::array<std::uint8_t, 3>;

std::map<int, Rgb> cluster_palette(const Adjacency& adj, const std::vector<int>& labels);

}  // namespace meshseq
