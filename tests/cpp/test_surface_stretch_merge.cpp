// SurfaceStretchMerge on the bumpy tube of test_surface_kinds: x < 1 still, 1 <= x <= 2
// stretching along x about x = 1, x > 2 carried along and turning about its joint. The steps left
// the stretching part in two: a rigid slice next to the still part (1 <= x <= 1.3, where the
// stretch barely moves it) and the stretched rest. The tracked positions follow half the stretch.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>

#include "meshseq/segmentation/adjacency.h"
#include "meshseq/segmentation/surface_stretch_merge.h"
#include "meshes.h"

using namespace meshseq;
using meshseq::test::bumpy_tube;

namespace {

// Part 1 stretched by s about x = 1; part 2 carried by the stretch and turned by `angle` about z
// at its joint.
Eigen::Vector3d posed(const Eigen::Vector3d& p, double s, double angle) {
  if (p.x() < 1.0) return p;
  if (p.x() <= 2.0) return {1.0 + s * (p.x() - 1.0), p.y(), p.z()};
  const Eigen::Vector3d joint(2.0, 0.0, 0.0);
  return Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()) * (p - joint) + joint + Eigen::Vector3d(s - 1.0, 0, 0);
}

// 0 still, 3 the slice, 1 the stretched rest, 2 the turning part.
int cluster_of(const Eigen::Vector3d& p) { return p.x() < 1.0 ? 0 : p.x() <= 1.3 ? 3 : p.x() <= 2.0 ? 1 : 2; }

}  // namespace

TEST_CASE("A rigid slice of a stretched part joins it on the surfaces; the part that turns does not", "[surface]") {
  const TriangleMesh m0 = bumpy_tube();
  std::vector<int> labels;
  for (const auto& v : m0.V) labels.push_back(cluster_of(v));
  const int frames = 6;
  SurfaceStretchMerge m(Adjacency(m0.V.size(), m0.F), labels,
                        {{0, ClusterKind::static_}, {1, ClusterKind::stretched}, {2, ClusterKind::rigid},
                         {3, ClusterKind::rigid}},
                        m0.V, frames);
  REQUIRE(static_cast<int>(m.frames().size()) == frames);
  for (int f : m.frames()) {
    const double s = 1.0 + 0.05 * f, angle = 0.05 * f;
    TriangleMesh mf = m0;
    std::vector<Eigen::Vector3d> tracked(m0.V.size());
    for (std::size_t v = 0; v < m0.V.size(); ++v) {
      mf.V[v] = posed(m0.V[v], s, angle);
      tracked[v] = posed(m0.V[v], 1.0 + 0.025 * f, angle);
    }
    m.add_frame(tracked, mf);
  }
  const auto merges = m.merge();
  REQUIRE(merges.size() == 1);
  CHECK(merges[0].cluster == 3);
  CHECK(merges[0].into == 1);
  CHECK(merges[0].ratio <= 1.1);
  for (std::size_t v = 0; v < m0.V.size(); ++v) {
    const int c = cluster_of(m0.V[v]);
    CHECK(m.labels()[v] == (c == 3 ? 1 : c));
  }
}

TEST_CASE("Without a stretched cluster beside a rigid one there is nothing to read", "[surface]") {
  const TriangleMesh m0 = bumpy_tube();
  std::vector<int> labels;
  for (const auto& v : m0.V) labels.push_back(cluster_of(v));
  const SurfaceStretchMerge m(Adjacency(m0.V.size(), m0.F), labels,
                              {{0, ClusterKind::static_}, {1, ClusterKind::rigid}, {2, ClusterKind::rigid},
                               {3, ClusterKind::rigid}},
                              m0.V, 6);
  CHECK(m.frames().empty());
}
