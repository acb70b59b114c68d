// Reading OBJ, OFF and PLY (ascii and binary) triangle meshes, and writing PLY.
//
// read_mesh(path) -> TriangleMesh
//   V  #V by 3 positions; F  #F by 3 zero-based indices. Polygons are triangulated as
//   fans. Throws MeshError with one line "PATH: problem" for a missing or unreadable
//   file, an unknown format, a malformed line, an empty mesh (no vertex or no face),
//   a NaN or infinite coordinate, or a face index out of range.
// write_ply(path, mesh, cluster, colours)
//   binary little-endian PLY: x y z (float), red green blue (uchar), cluster (int) per
//   vertex; faces as vertex_indices lists. cluster and colours may be empty (then
//   omitted); colours is #V by 3 bytes. Writes PATH.tmp and renames it, so nothing is
//   left half-written. Throws MeshError on failure.
#pragma once
#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "meshseq/mesh.h"

namespace meshseq {

struct MeshError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

TriangleMesh read_mesh(const std::string& path);

void write_ply(const std::string& path, const TriangleMesh& mesh, const std::vector<int>& cluster,
               const std::vector<std::array<std::uint8_t, 3>>& colours);

// The colour of a cluster id: well separated hues, the same in every program.
std::array<std::uint8_t, 3> cluster_colour(int id);

}  // namespace meshseq
