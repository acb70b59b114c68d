// PartSplit on a strip whose far end turns slowly about x = 7.5 while the rest translates: the
// cluster that holds both is split at the joint, dated by when the two drift apart; the same
// strip labelled by its true parts is left alone.
#include <catch2/catch.hpp>

#include <algorithm>
#include <map>
#include <random>
#include <set>

#include "meshes.h"
#include "meshseq/segmentation/part_split.h"

using namespace meshseq;

namespace {
// Frames 1..count: everything translates by 0.1 f along z; x >= joint + 0.5 also turns by `turn`
// f rad about the line x = joint (y axis direction); Gaussian noise of sigma per coordinate on top.
std::vector<std::vector<Eigen::Vector3d>> frames_of(const TriangleMesh& m, int count = 4, double turn = 0.02,
                                                    double sigma = 0.0, double joint = 7.5) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g(0.0, sigma > 0.0 ? sigma : 1.0);
  std::vector<std::vector<Eigen::Vector3d>> out;
  for (int f = 1; f <= count; ++f) {
    const Eigen::Matrix3d R = Eigen::AngleAxisd(turn * f, Eigen::Vector3d::UnitY()).toRotationMatrix();
    std::vector<Eigen::Vector3d> X = m.V;
    for (auto& x : X) {
      if (x.x() >= joint + 0.5) {
        const Eigen::Vector3d c(joint, x.y(), 0);
        x = R * (x - c) + c;
      }
      x.z() += 0.1 * f;
      if (sigma > 0.0) x += Eigen::Vector3d(g(rng), g(rng), g(rng));
    }
    out.push_back(X);
  }
  return out;
}

// The strip x 0..14 at frame f: the middle 5 <= x <= 9 slides along y by 0.05 f more than the
// rest, which translates by 0.1 f along z; labelled 0 (x <= 7), 1 (7 < x < 12) and 2 (x >= 12).
std::vector<Eigen::Vector3d> sliding_middle(const TriangleMesh& m, int f) {
  std::vector<Eigen::Vector3d> X = m.V;
  for (auto& x : X) {
    if (x.x() >= 5 && x.x() <= 9) x.y() += 0.05 * f;
    x.z() += 0.1 * f;
  }
  return X;
}

std::vector<int> sliding_middle_labels(const TriangleMesh& m) {
  std::vector<int> labels(m.V.size());
  for (std::size_t v = 0; v < m.V.size(); ++v) labels[v] = m.V[v].x() <= 7 ? 0 : m.V[v].x() < 12 ? 1 : 2;
  return labels;
}

// A search of the rigid clusters `labels` (ids 0 .. clusters - 1) over `frames` to its end;
// the options as PartSplit's.
PartSplit run_search(const TriangleMesh& m, const std::vector<int>& labels, int clusters,
                     const std::vector<std::vector<Eigen::Vector3d>>& frames, std::size_t min_size, double t_transf,
                     double noise_per_pair = 0.0, bool sized_by_relaxation = false, std::set<int> left_out = {}) {
  std::map<int, ClusterKind> kinds;
  for (int c = 0; c < clusters; ++c) kinds[c] = ClusterKind::rigid;
  PartSplit s(Adjacency(m.V.size(), m.F), labels, kinds, m.V, clusters, min_size, t_transf, 10, noise_per_pair);
  s.sized_by_relaxation(sized_by_relaxation);
  s.leave_out_of_yardstick(std::move(left_out));
  bool more = true;
  for (int pass = 0; more && pass < 20; ++pass) {
    for (const auto& X : frames) s.add_frame(X);
    more = s.end_pass();
  }
  CHECK_FALSE(more);
  return s;
}

PartSplit search(const TriangleMesh& m, const std::vector<int>& labels, int clusters) {
  return run_search(m, labels, clusters, frames_of(m), 3, 0.05);
}
}  // namespace

TEST_CASE("A cluster holding a slowly turning end is split at its joint", "[split]") {
  const TriangleMesh m = test::grid(10, 2);
  // 0: x <= 2 and 1: 2 < x <= 5 are one rigid part cut in two; 2: x > 5 holds the joint.
  std::vector<int> labels(m.V.size());
  for (std::size_t v = 0; v < m.V.size(); ++v) labels[v] = m.V[v].x() <= 2 ? 0 : m.V[v].x() <= 5 ? 1 : 2;
  const PartSplit s = search(m, labels, 3);
  REQUIRE(s.split());
  const Split& w = *s.split();
  CHECK(w.parent == 2);
  CHECK(w.piece == 3);
  CHECK(w.weakest[0] == 0);
  CHECK(w.weakest[1] == 1);
  CHECK(w.loss == Approx(0.0).margin(1e-9));
  CHECK(w.gain > 1e-3);
  // The smaller piece (x = 6, 7) drifts from where the turning end's motion carries it by
  // 0.02 f x its RMS distance to the axis (1.12): more than 0.05 from frame 3 on, made by step 2.
  CHECK(w.first_frame == 2);
  const int far = s.labels()[m.V.size() - 1];  // x = 10
  for (std::size_t v = 0; v < m.V.size(); ++v) {
    if (m.V[v].x() >= 8.0) CHECK(s.labels()[v] == far);
    else if (m.V[v].x() > 5.0) CHECK(s.labels()[v] != far);
    if (m.V[v].x() > 5.0) CHECK(s.labels()[v] >= 2);
    else CHECK(s.labels()[v] == labels[v]);
  }
}

TEST_CASE("Clusters that are the true parts are not split", "[split]") {
  const TriangleMesh m = test::grid(10, 2);
  std::vector<int> labels(m.V.size());
  for (std::size_t v = 0; v < m.V.size(); ++v) labels[v] = m.V[v].x() <= 3 ? 0 : m.V[v].x() < 8 ? 1 : 2;
  const PartSplit s = search(m, labels, 3);
  CHECK_FALSE(s.split());
  CHECK(s.labels() == labels);
}

TEST_CASE("A part between two clusters, half in each, is cut from both", "[split]") {
  // x 0..14: the middle 5 <= x <= 9 slides along y by 0.05 f more than the rest, which
  // translates along z; the steps gave its halves to cluster 0 (x <= 7) and cluster 1, and cut
  // x >= 12 off as cluster 2 (which moves with 1: the weakest boundary, free to merge).
  const TriangleMesh m = test::grid(14, 2);
  const std::vector<int> labels = sliding_middle_labels(m);
  std::vector<std::vector<Eigen::Vector3d>> frames;
  for (int f = 1; f <= 4; ++f) frames.push_back(sliding_middle(m, f));
  PartSplit s(Adjacency(m.V.size(), m.F), labels, {{0, ClusterKind::rigid}, {1, ClusterKind::rigid}, {2, ClusterKind::rigid}},
              m.V, 3, 3, 0.05);
  bool more = true;
  for (int pass = 0; more && pass < 20; ++pass) {
    for (const auto& X : frames) s.add_frame(X);
    more = s.end_pass();
  }
  REQUIRE(s.split());
  const Split& w = *s.split();
  CHECK(w.piece == 3);
  CHECK(((w.parent == 0 && w.between == 1) || (w.parent == 1 && w.between == 0)));
  CHECK(w.weakest[0] == 1);
  CHECK(w.weakest[1] == 2);
  CHECK(w.first_frame == 1);  // 0.05 f apart: over 0.05 from frame 2 on, made by step 1
  for (std::size_t v = 0; v < m.V.size(); ++v) {
    const double x = m.V[v].x();
    CHECK(s.labels()[v] == (x >= 5 && x <= 9 ? 3 : x < 5 ? 0 : labels[v]));
  }
}

TEST_CASE("On the steps of a registered sequence the piece between is found from each step's motion", "[split]") {
  // The strip of the test above, given as steps (X, X + D) instead of frames since frame 0; the
  // positions of step f are slid along x by 0.3 f on the middle row y = 1 besides, both ends of
  // the step alike (the tracked positions of a registered sequence drift along the surface,
  // not rigidly; each step's motion does not).
  const TriangleMesh m = test::grid(14, 2);
  const std::vector<int> labels = sliding_middle_labels(m);
  PartSplit s(Adjacency(m.V.size(), m.F), labels, {{0, ClusterKind::rigid}, {1, ClusterKind::rigid}, {2, ClusterKind::rigid}},
              m.V, 3, 3, 0.03);
  bool more = true;
  for (int pass = 0; more && pass < 20; ++pass) {
    for (int f = 0; f < 4; ++f) {
      std::vector<Eigen::Vector3d> A = sliding_middle(m, f), B = sliding_middle(m, f + 1);
      for (std::size_t v = 0; v < A.size(); ++v)
        if (m.V[v].y() == 1.0) {
          A[v].x() += 0.3 * f;
          B[v].x() += 0.3 * f;
        }
      s.add_pair(A, B);
    }
    more = s.end_pass();
  }
  REQUIRE(s.split());
  const Split& w = *s.split();
  CHECK(w.piece == 3);
  CHECK(w.first_frame == 0);  // every step slides the middle by 0.05 > 0.03
  for (std::size_t v = 0; v < m.V.size(); ++v) {
    const double x = m.V[v].x();
    CHECK(s.labels()[v] == (x >= 5 && x <= 9 ? 3 : x < 5 ? 0 : labels[v]));
  }
}

TEST_CASE("On the steps of a registered sequence one step apart is one pair's error, two are a part", "[split]") {
  // The strip's steps translate by 0.1 along z; the middle 5 <= x <= 9 slides along y by 0.05
  // more (over t_transf 0.03) at the steps listed only: at one step, what one pair's
  // registration error can do; at two, a part moving apart.
  const TriangleMesh m = test::grid(14, 2);
  const std::vector<int> labels = sliding_middle_labels(m);
  const auto run = [&](const std::vector<int>& apart) {
    PartSplit s(Adjacency(m.V.size(), m.F), labels,
                {{0, ClusterKind::rigid}, {1, ClusterKind::rigid}, {2, ClusterKind::rigid}}, m.V, 3, 3, 0.03);
    bool more = true;
    for (int pass = 0; more && pass < 20; ++pass) {
      for (int f = 0; f < 6; ++f) {
        std::vector<Eigen::Vector3d> A = m.V, B = m.V;
        for (std::size_t v = 0; v < A.size(); ++v) {
          A[v].z() += 0.1 * f;
          B[v].z() += 0.1 * (f + 1);
          const double x = m.V[v].x();
          if (x >= 5 && x <= 9 && std::count(apart.begin(), apart.end(), f)) B[v].y() += 0.05;
        }
        s.add_pair(A, B);
      }
      more = s.end_pass();
    }
    return s;
  };
  const PartSplit once = run({3});
  CHECK_FALSE(once.split());
  CHECK(once.labels() == labels);
  const PartSplit twice = run({2, 4});
  REQUIRE(twice.split());
  CHECK(twice.split()->piece == 3);
  CHECK(twice.split()->first_frame == 2);  // the first step that set it apart
  for (std::size_t v = 0; v < m.V.size(); ++v) {
    const double x = m.V[v].x();
    CHECK(twice.labels()[v] == (x >= 5 && x <= 9 ? 3 : x < 5 ? 0 : labels[v]));
  }
}

namespace {
// Two clusters of the 12-column strip: x <= 5 translating along z, and x > 5, whose end x >= 8
// also turns about the line x = 7.5 (0.05 f rad); positions of frames 1..6 carry Gaussian noise
// of sigma 0.002. Searched with `t_transf`: the yardstick alone refuses, and the noise pays for
// the cut at the joint, the turning end on one side and 5 < x < 8 on the other (which side takes
// the new id is the seed's business). Returns the split.
Split noise_cut_at_the_joint(double t_transf) {
  const TriangleMesh m = test::grid(12, 2);
  std::vector<int> labels(m.V.size());
  for (std::size_t v = 0; v < m.V.size(); ++v) labels[v] = m.V[v].x() <= 5 ? 0 : 1;
  const double sigma = 0.002;
  const auto frames = frames_of(m, 6, 0.05, sigma);
  auto run = [&](double noise_per_pair) { return run_search(m, labels, 2, frames, 3, t_transf, noise_per_pair); };
  CHECK_FALSE(run(0.0).split());  // the yardstick alone refuses
  const PartSplit s = run(3.0 * sigma * sigma);  // frame 0 exact: 3 sigma^2 a point pair
  REQUIRE(s.split());
  CHECK(s.split()->within_noise);
  CHECK(s.split()->parent == 1);
  const int far = s.labels()[m.V.size() - 1];  // x = 12
  const int near = s.labels()[6 * 3];          // x = 6
  CHECK(far != near);
  for (std::size_t v = 0; v < m.V.size(); ++v) {
    const double x = m.V[v].x();
    CHECK(s.labels()[v] == (x <= 5 ? 0 : x >= 8 ? far : near));
  }
  return *s.split();
}
}  // namespace

TEST_CASE("Under noise, a split that leaves its sides rigid up to the noise is made whatever the yardstick", "[split]") {
  // Merging the two clusters is the only merge, and it costs more than cutting the turning end
  // gains, so the yardstick refuses; the cut leaves both sides rigid up to the noise.
  noise_cut_at_the_joint(0.05);
}

TEST_CASE("A piece the noise pays for may be smaller than min_size when a relaxation sizes it", "[split]") {
  // Two clusters: x <= 3 and x > 3 (27 vertices); the end x >= 10 (9 vertices) turns about the
  // line x = 9.5, everything translates; noise of sigma 0.002. With min_size 12 the turning end
  // is too small to be cut unless a relaxation follows, which places its boundary over the
  // sequence and dissolves it if it stays under min_size (the part is larger than the core the
  // search finds: the vertices either side explains as well go to the rest).
  const TriangleMesh m = test::grid(12, 2);
  std::vector<int> labels(m.V.size());
  for (std::size_t v = 0; v < m.V.size(); ++v) labels[v] = m.V[v].x() <= 3 ? 0 : 1;
  const double sigma = 0.002;
  const auto frames = frames_of(m, 6, 0.05, sigma, 9.5);
  auto run = [&](bool sized) { return run_search(m, labels, 2, frames, 12, 0.05, 3.0 * sigma * sigma, sized); };
  CHECK_FALSE(run(false).split());
  const PartSplit s = run(true);
  REQUIRE(s.split());
  CHECK(s.split()->within_noise);
  for (std::size_t v = 0; v < m.V.size(); ++v) {
    const double x = m.V[v].x();
    CHECK(s.labels()[v] == (x <= 3 ? 0 : x >= 10 ? s.split()->piece : 1));
  }
}

TEST_CASE("The yardstick leaves out the boundaries of the clusters it is told to", "[split]") {
  // The strip of frames_of in three clusters: x <= 2 and 2 < x <= 4 move alike (their merge
  // costs nothing: the yardstick is 0), x > 4 holds the turning end. Told to leave the middle
  // cluster's boundaries out (a piece the noise paid for), no pair is left to price, and no
  // split is made by the yardstick.
  const TriangleMesh m = test::grid(14, 2);
  std::vector<int> labels(m.V.size());
  for (std::size_t v = 0; v < m.V.size(); ++v) labels[v] = m.V[v].x() <= 2 ? 0 : m.V[v].x() <= 4 ? 1 : 2;
  const auto frames = frames_of(m);
  auto run = [&](std::set<int> left_out) { return run_search(m, labels, 3, frames, 3, 0.05, 0.0, false, left_out); };
  const PartSplit priced = run({});
  REQUIRE(priced.split());
  CHECK(priced.split()->parent == 2);
  CHECK(priced.split()->weakest[0] == 0);
  CHECK(priced.split()->weakest[1] == 1);
  CHECK(priced.split()->loss < 1e-12);
  CHECK_FALSE(run({1}).split());
}

TEST_CASE("A piece the noise pays for must be apart by more than the noise, not by t_transf", "[split]") {
  // The same strip searched with a t_transf of 10, far above any motion of it (a step's
  // tolerance of a sequence whose steps are long): the noise still pays for the cut at the
  // joint, apart by more than the noise leaves one point from the first frame on.
  CHECK(noise_cut_at_the_joint(10.0).first_frame == 0);
}
