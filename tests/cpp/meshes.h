// Small hand-checkable meshes for the C++ tests.
#pragma once
#include "meshseq/mesh.h"

namespace meshseq::test {

// A grid of nx by ny unit squares in the plane z = 0, two triangles each; vertex (i, j) is
// i * (ny + 1) + j.
inline TriangleMesh grid(int nx, int ny) {
  TriangleMesh m;
  for (int i = 0; i <= nx; ++i)
    for (int j = 0; j <= ny; ++j) m.V.emplace_back(i, j, 0.0);
  auto id = [&](int i, int j) { return i * (ny + 1) + j; };
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) {
      m.F.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.F.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

}  // namespace meshseq::test
