// Small hand-checkable meshes for the C++ tests.
#pragma once
#include <cmath>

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

// Rings of `around` vertices at `along` + 1 stations over 0 <= x <= 3, radius 0.3 with bumps
// along and around the axis (so that a slide along the surface changes the distance to it), the
// two ends left open.
inline TriangleMesh bumpy_tube(int along = 60, int around = 24) {
  TriangleMesh m;
  for (int i = 0; i <= along; ++i) {
    const double x = 3.0 * i / along;
    for (int j = 0; j < around; ++j) {
      const double t = 2.0 * M_PI * j / around;
      const double r = 0.3 * (1.0 + 0.2 * std::cos(3.0 * t + 1.7 * x) + 0.2 * std::sin(5.3 * x));
      m.V.emplace_back(x, r * std::cos(t), r * std::sin(t));
    }
  }
  for (int i = 0; i < along; ++i)
    for (int j = 0; j < around; ++j) {
      const int a = i * around + j, b = i * around + (j + 1) % around, c = a + around, d = b + around;
      m.F.push_back({a, b, d});
      m.F.push_back({a, d, c});
    }
  return m;
}

}  // namespace meshseq::test
