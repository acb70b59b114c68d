// Reading and writing NumPy .npy files (format version 1.0/2.0, little-endian, C order):
// the per-pair arrays of a saved matching (docs/matching.md).
//
// read_npy_int(path) -> 1-D int32/int64 array as int; read_npy_points(path) -> (n, 3)
// float64/float32 array. Throw MeshError "PATH: problem" for a missing file, another dtype
// or shape, or a truncated file. write_npy_* write the same (int32, float64), all or nothing.
#pragma once
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace meshseq {

std::vector<int> read_npy_int(const std::string& path);
std::vector<Eigen::Vector3d> read_npy_points(const std::string& path);
void write_npy_int(const std::string& path, const std::vector<int>& v);
void write_npy_points(const std::string& path, const std::vector<Eigen::Vector3d>& v);

}  // namespace meshseq
