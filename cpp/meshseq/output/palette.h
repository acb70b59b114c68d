// cluster_palette: one colour per cluster id, adjacent clusters in different colours.
//
// Inputs  adj (frame-0 adjacency), labels (cluster id of every vertex, -1 for none)
// Output  id -> RGB. Greedy colouring of the cluster adjacency graph, largest cluster
//         first, over Kelly's 20 colours of maximum contrast (K. L. Kelly, "Twenty-two
//         colors of maximum contrast", Color Engineering 3(6), 1965; white and black
//         left out): a colour no neighbour has and at least kClearColours from theirs (the
//         least used such); else the one farthest from theirs; a cluster whose neighbours
//         use all twenty takes the least taken.
// colour_distance(a, b)  the "redmean" difference of two colours (a weighted RGB distance
//         close to perceived difference; T. Riemersma, "Colour metric", compuphase.com).
#pragma once
#include <array>
#include <cstdint>
#include <map>
#include <vector>

#include "meshseq/segmentation/adjacency.h"

namespace meshseq {

using Rgb = std::array<std::uint8_t, 3>;

// Kelly's colours lie 51-500 apart; purple and violet, or yellow and orange yellow, which read
// as one at a glance, 64 and 58: a neighbour's colour is kept about three times that far
// (81 % of the pairs of Kelly's colours are).
constexpr double kClearColours = 180.0;

double colour_distance(const Rgb& a, const Rgb& b);
std::map<int, Rgb> cluster_palette(const Adjacency& adj, const std::vector<int>& labels);

}  // namespace meshseq
