// SequenceKinds on a strip whose far end (x > 6) stretches along x about x = 6 by 3 % a frame
// while the near end turns about the line x = 0: labelled rigid (as the steps leave a slow
// stretch), the far end is found stretched over the sequence; the turning end, and a far end
// that only translates, stay rigid.
#include <catch2/catch.hpp>

#include <map>

#include "meshes.h"
#include "meshseq/segmentation/sequence_kinds.h"

using namespace meshseq;

namespace {
std::vector<KindChange> kinds_of_strip(double stretch_rate) {
  const TriangleMesh m = test::grid(12, 2);
  std::vector<int> labels(m.V.size());
  for (std::size_t v = 0; v < m.V.size(); ++v) labels[v] = m.V[v].x() <= 6 ? 0 : 1;
  SequenceKinds k(labels, {{0, ClusterKind::rigid}, {1, ClusterKind::rigid}}, m.V, 0.05);
  for (int f = 1; f <= 6; ++f) {
    const Eigen::Matrix3d R = Eigen::AngleAxisd(0.05 * f, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    std::vector<Eigen::Vector3d> X = m.V;
    for (auto& x : X) {
      if (x.x() > 6) x.x() = 6 + (1 + stretch_rate * f) * (x.x() - 6) + 0.1 * f;
      else x = R * x;
    }
    k.add_frame(X);
  }
  return k.changes();
}
}  // namespace

TEST_CASE("A slowly stretching part is stretched over the sequence, a turning one stays rigid", "[kinds]") {
  const auto changes = kinds_of_strip(0.03);
  REQUIRE(changes.size() == 1);
  CHECK(changes[0].cluster == 1);
  CHECK(changes[0].to == ClusterKind::stretched);
  CHECK(changes[0].ratio == Approx(0.0).margin(1e-9));  // the stretch is exact
}

TEST_CASE("A part that only translates is not stretched", "[kinds]") {
  CHECK(kinds_of_strip(0.0).empty());
}
