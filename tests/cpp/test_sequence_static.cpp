// SequenceStatic on a 12 x 2 strip labelled one static cluster: its far end (x > 8, 24 vertices)
// drifts along y by a tenth of t_static a frame, less than any step's static test sees; from
// frame 0 it reaches t_static at frame 10. The piece is found with exactly those vertices,
// dated from the step that made frame 10; a drift that never adds up to t_static, or a region
// under min_size, gives none. The same strip carried along and turned as a whole, labelled one
// rigid cluster searched as a root: the same piece, found against the cluster's own motion.
#include <catch2/catch.hpp>

#include "meshes.h"
#include <set>

#include "meshseq/segmentation/sequence_static.h"

using namespace meshseq;

namespace {
constexpr double kStatic = 0.01;

std::vector<MovingPiece> pieces_of_drift(double per_frame, int frames, std::size_t min_size, double from_x = 8.0) {
  const TriangleMesh m = test::grid(12, 2);
  const std::vector<int> labels(m.V.size(), 0);
  SequenceStatic s(Adjacency(m.V.size(), m.F), labels, {{0, ClusterKind::static_}}, m.V, kStatic, min_size);
  for (int f = 1; f <= frames; ++f) {
    std::vector<Eigen::Vector3d> X = m.V;
    for (auto& x : X)
      if (x.x() > from_x) x.y() += per_frame * f;
    s.add_frame(X);
  }
  return s.pieces();
}
}  // namespace

TEST_CASE("A slow drift inside a static cluster is a moving piece once it adds up to t_static", "[static]") {
  const auto p = pieces_of_drift(0.1 * kStatic, 14, 10);
  REQUIRE(p.size() == 1);
  CHECK(p[0].parent == 0);
  CHECK(p[0].members.size() == 12);  // x = 9 .. 12, three vertices each
  CHECK(p[0].first_frame == 9);      // frame 10 is the first at 1.0 x t_static: the step 9 made it
}

TEST_CASE("A drift that stays under t_static, or a region under min_size, is no piece", "[static]") {
  CHECK(pieces_of_drift(0.1 * kStatic, 9, 10).empty());        // 0.9 t_static at most
  CHECK(pieces_of_drift(0.1 * kStatic, 14, 13).empty());       // 12 vertices, min_size 13
  CHECK(pieces_of_drift(0.1 * kStatic, 14, 10, 11.0).empty());  // x = 12 only: 3 vertices
}

TEST_CASE("A slow drift inside a rigid root carried along as a whole is a moving piece", "[static]") {
  const TriangleMesh m = test::grid(12, 2);
  const std::vector<int> labels(m.V.size(), 0);
  auto run = [&](const std::set<int>& searched) {
    SequenceStatic s(Adjacency(m.V.size(), m.F), labels, {{0, ClusterKind::rigid}}, m.V, kStatic, 10, searched);
    for (int f = 1; f <= 14; ++f) {
      // The whole strip turns by 0.02 rad a frame about z and moves by 0.3 along x: far more
      // than t_static; its far end drifts along y inside it by a fifth of t_static a frame.
      const Eigen::Matrix3d R = Eigen::AngleAxisd(0.02 * f, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      std::vector<Eigen::Vector3d> X = m.V;
      for (auto& x : X) {
        if (x.x() > 8.0) x.y() += 0.2 * kStatic * f;
        x = R * x + Eigen::Vector3d(0.3 * f, 0.0, 0.0);
      }
      s.add_frame(X);
    }
    return s.pieces();
  };
  const auto p = run({0});
  REQUIRE(p.size() == 1);
  CHECK(p[0].parent == 0);
  for (int v : p[0].members) CHECK(m.V[v].x() > 8.0);  // only the drifting end ...
  CHECK(p[0].members.size() >= 10);                   // ... nearly all of its 12 vertices
  INFO("first frame " << p[0].first_frame);
  // Frame 5 is the first at which the drift reaches t_static against the rest's motion.
  CHECK(p[0].first_frame >= 3);
  CHECK(p[0].first_frame <= 5);
  CHECK(run({}).empty());  // a rigid cluster not searched
}
