// SequenceDates on a strip of two clusters over five steps: x <= 4 (cluster 0, first step
// `parent_first`) translates by (0, 0, 1) a step; x > 4 (cluster 1, its child, cut at step 3)
// moves with it and, from step `from` on, by an extra (0, 0, extra) a step. With a step error
// of a, the child's r at those steps is extra / (a sqrt 2): when that exceeds the limit the
// child is dated from `from` (not before its parent's first step), else it keeps step 3. With
// `gap`, the columns 4 < x <= 6 are a third cluster (2, moving with 0), so the child does not
// border its parent. A child whose parent is not final, or does not border it, is dated
// against the final clusters that border it: back as long as it parts from all of them.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <utility>

#include "meshes.h"
#include "meshseq/segmentation/sequence_dates.h"

using namespace meshseq;

namespace {
constexpr double kError = 0.02;

// `steps` steps of the strip m: every vertex translates by (0, 0, 1) a step, plus extra(v, step).
template <class Extra>
void feed(SequenceDates& d, const TriangleMesh& m, int steps, Extra extra) {
  std::vector<Eigen::Vector3d> X = m.V;
  for (int step = 0; step < steps; ++step) {
    std::vector<Eigen::Vector3d> D(X.size(), Eigen::Vector3d(0, 0, 1));
    for (std::size_t v = 0; v < X.size(); ++v) D[v] += extra(v, step);
    d.add_step(X, D);
    for (std::size_t v = 0; v < X.size(); ++v) X[v] += D[v];
  }
}

// SequenceDates over the strip m cut into three rigid clusters 0, 1, 2 by `labels`, with the
// first step and parent of each, the step error kError and the limit 1.
SequenceDates three_rigid(const TriangleMesh& m, const std::vector<int>& labels, std::map<int, int> first,
                          std::map<int, int> parent, int pause_steps = kPauseSteps) {
  return SequenceDates(Adjacency(m.V.size(), m.F), labels,
                       {{0, ClusterKind::rigid}, {1, ClusterKind::rigid}, {2, ClusterKind::rigid}}, std::move(first),
                       std::move(parent), kError, 1.0, pause_steps);
}

// The strip's labels in three bands along x: 0 for x <= 4, `middle` to x <= 8, `end` beyond.
std::vector<int> three_bands(const TriangleMesh& m, int middle, int end) {
  std::vector<int> labels(m.V.size());
  for (std::size_t v = 0; v < m.V.size(); ++v) labels[v] = m.V[v].x() <= 4 ? 0 : m.V[v].x() <= 8 ? middle : end;
  return labels;
}

std::vector<DateChange> run(double extra, int from, int parent_first, int parent = 0, bool gap = false) {
  const TriangleMesh m = test::grid(12, 2);
  std::vector<int> labels(m.V.size());
  for (std::size_t v = 0; v < m.V.size(); ++v) labels[v] = m.V[v].x() <= 4 ? 0 : gap && m.V[v].x() <= 6 ? 2 : 1;
  SequenceDates d = three_rigid(m, labels, {{0, parent_first}, {1, 3}, {2, 0}}, {{0, -1}, {1, parent}, {2, -1}});
  feed(d, m, 5, [&](std::size_t v, int step) {
    return Eigen::Vector3d(0, 0, labels[v] == 1 && step >= from ? extra : 0.0);
  });
  return d.dates();
}
}  // namespace

TEST_CASE("A child whose motion parted from its parent's before its cut is dated from there", "[dates]") {
  const auto d = run(3.0 * kError * std::sqrt(2.0), 1, 0);
  REQUIRE(d.size() == 1);
  CHECK(d[0].cluster == 1);
  CHECK(d[0].from == 3);
  CHECK(d[0].to == 1);  // at step 0 the two moved alike
  CHECK(d[0].ratio == Approx(3.0).epsilon(1e-9));
}

TEST_CASE("A child is not dated before its parent's first step", "[dates]") {
  // x <= 2 is cluster 2 (first step 0, no parent), the parent of cluster 0 (2 < x <= 4, first
  // step 2), which moves with it: the parent is not dated back, and its child stops at step 2.
  const TriangleMesh m = test::grid(12, 2);
  std::vector<int> labels(m.V.size());
  for (std::size_t v = 0; v < m.V.size(); ++v) labels[v] = m.V[v].x() <= 2 ? 2 : m.V[v].x() <= 4 ? 0 : 1;
  SequenceDates d = three_rigid(m, labels, {{0, 2}, {1, 3}, {2, 0}}, {{0, 2}, {1, 0}, {2, -1}});
  feed(d, m, 5, [&](std::size_t v, int) {
    return Eigen::Vector3d(0, 0, labels[v] == 1 ? 3.0 * kError * std::sqrt(2.0) : 0.0);
  });
  const auto changes = d.dates();
  REQUIRE(changes.size() == 1);
  CHECK(changes[0].cluster == 1);
  CHECK(changes[0].to == 2);
}

TEST_CASE("A difference within the steps' error keeps the date", "[dates]") {
  CHECK(run(0.5 * kError * std::sqrt(2.0), 0, 0).empty());
  CHECK(run(0.5 * kError * std::sqrt(2.0), 0, 0, 7).empty());  // against its neighbour too
}

TEST_CASE("Without a final parent, a child is dated against the clusters that border it", "[dates]") {
  for (int parent : {7, -1}) {  // 7: a cluster the steps replaced (not final); -1: none
    const auto d = run(3.0 * kError * std::sqrt(2.0), 0, 0, parent);
    REQUIRE(d.size() == 1);
    CHECK(d[0].cluster == 1);
    CHECK(d[0].to == 0);
  }
}

TEST_CASE("A child that does not border its parent is dated against its neighbour", "[dates]") {
  // Cluster 2 lies between the child and its parent and moves with the parent: the child
  // parts from it, its only neighbour, from step 1 on.
  const auto d = run(3.0 * kError * std::sqrt(2.0), 1, 0, 0, true);
  REQUIRE(d.size() == 1);
  CHECK(d[0].cluster == 1);
  CHECK(d[0].to == 1);
}

TEST_CASE("A cluster is dated back only while it parts from every neighbour", "[dates]") {
  // x <= 4: cluster 0, still-moving base; 4 < x <= 8: cluster 1 (cut at step 3, its parent
  // replaced), extra motion from step 0; x > 8: cluster 2, with cluster 1's motion at steps 0
  // and 1, then with cluster 0's. Cluster 1 parts from both only from step 2.
  const TriangleMesh m = test::grid(12, 2);
  const std::vector<int> labels = three_bands(m, 1, 2);
  SequenceDates d = three_rigid(m, labels, {{0, 0}, {1, 3}, {2, 0}}, {{0, -1}, {1, 7}, {2, 0}});
  const double extra = 3.0 * kError * std::sqrt(2.0);
  feed(d, m, 5, [&](std::size_t v, int step) {
    return Eigen::Vector3d(0, 0, labels[v] == 1 || (labels[v] == 2 && step < 2) ? extra : 0.0);
  });
  const auto changes = d.dates();
  REQUIRE(changes.size() == 1);
  CHECK(changes[0].cluster == 1);
  CHECK(changes[0].to == 2);
}

namespace {
// x <= 4: cluster 0 (first step 0), translating by (0, 0, 1) a step. From step 2 A (4 < x <= 8)
// and B (8 < x <= 10) move 3 bounds further along z, as one; from step 3 A alone also moves 3
// bounds along y, while B goes on. The steps made cluster 1 at step 2 and its child 2 at
// `child_first` (4: late, or 3: at the change); `swapped` gives cluster 1 the side that changed
// (A) and the child B, as the steps can; else cluster 1 is B and the child A. The columns
// x > 10 are cluster 3 (first step 0), moving with cluster 0: with `beyond`, B borders it, so
// that each of A and B borders a cluster besides the other and the chain does not say which
// went on; without it they belong to B, the end of the chain.
std::pair<std::vector<DateChange>, std::vector<int>> chain(bool swapped, int child_first = 4, bool beyond = true) {
  const TriangleMesh m = test::grid(12, 2);
  std::vector<int> labels(m.V.size());
  for (std::size_t v = 0; v < m.V.size(); ++v) {
    const double x = m.V[v].x();
    const bool a = x > 4 && x <= 8;
    labels[v] = x <= 4 ? 0 : beyond && x > 10 ? 3 : (a == swapped ? 1 : 2);
  }
  SequenceDates d(Adjacency(m.V.size(), m.F), labels,
                  {{0, ClusterKind::rigid}, {1, ClusterKind::rigid}, {2, ClusterKind::rigid}, {3, ClusterKind::rigid}},
                  {{0, 0}, {1, 2}, {2, child_first}, {3, 0}}, {{0, -1}, {1, 0}, {2, 1}, {3, -1}}, kError, 1.0,
                  kPauseSteps);
  const double extra = 3.0 * kError * std::sqrt(2.0);
  feed(d, m, 6, [&](std::size_t v, int step) {
    const double x = m.V[v].x();
    const bool moving = x > 4 && !(beyond && x > 10);
    return Eigen::Vector3d(0, x > 4 && x <= 8 && step >= 3 ? extra : 0.0, moving && step >= 2 ? extra : 0.0);
  });
  auto changes = d.dates();
  return {changes, d.labels()};
}

// The label chain() should end with: A the child (2), B the parent (1), cluster 3 beyond.
int went_on_label(double x, bool beyond) { return x <= 4 ? 0 : x <= 8 ? 2 : beyond && x > 10 ? 3 : 1; }
}  // namespace

TEST_CASE("A child dated back that went on with the shared motion trades vertices with its parent", "[dates]") {
  const TriangleMesh m = test::grid(12, 2);
  for (bool swapped : {true, false}) {
    const auto [changes, labels] = chain(swapped);
    REQUIRE(changes.size() == 1);
    CHECK(changes[0].cluster == 2);
    CHECK(changes[0].to == 3);                         // A parted from B at step 3
    CHECK(changes[0].traded == (swapped ? 1 : -1));    // only the swapped labels trade
    for (std::size_t v = 0; v < m.V.size(); ++v)       // either way: B is 1, A (new at 3) is 2
      CHECK(labels[v] == went_on_label(m.V[v].x(), true));
  }
}

TEST_CASE("A child cut at the change that went on with the shared motion trades too", "[dates]") {
  const TriangleMesh m = test::grid(12, 2);
  const auto [changes, labels] = chain(true, 3);  // cut at step 3: nothing to date back
  REQUIRE(changes.size() == 1);
  CHECK(changes[0].cluster == 2);
  CHECK(changes[0].from == 3);
  CHECK(changes[0].to == 3);
  CHECK(changes[0].traded == 1);
  for (std::size_t v = 0; v < m.V.size(); ++v) CHECK(labels[v] == went_on_label(m.V[v].x(), true));
  CHECK(chain(false, 3).first.empty());  // the right sides: nothing to do
}

TEST_CASE("At the end of a chain the side nearer the rest keeps the parent, whatever the motions", "[dates]") {
  // Without cluster 3, B ends the chain: A, between it and cluster 0, holds the older motion
  // (the upper leg, when the knee starts to bend), though it is the side whose motion changed.
  const TriangleMesh m = test::grid(12, 2);
  for (int child_first : {4, 3}) {
    for (bool swapped : {true, false}) {
      const auto [changes, labels] = chain(swapped, child_first, false);
      // swapped: cluster 1 is A already and B, the child, is only dated back (when cut late);
      // else the child A trades with B.
      const std::size_t expected = swapped ? (child_first == 4 ? 1 : 0) : 1;
      REQUIRE(changes.size() == expected);
      if (expected) {
        CHECK(changes[0].cluster == 2);
        CHECK(changes[0].to == 3);
        CHECK(changes[0].traded == (swapped ? -1 : 1));
      }
      for (std::size_t v = 0; v < m.V.size(); ++v) {  // either way: A is 1, B (new at 3) is 2
        const double x = m.V[v].x();
        CHECK(labels[v] == (x <= 4 ? 0 : x <= 8 ? 1 : 2));
      }
    }
  }
}

TEST_CASE("Dating back passes over a pause of two steps, not three", "[dates]") {
  // The child (x > 4) moves off its parent at steps 0 and 1, is still with it at the steps
  // between, and is cut at step `cut`: two steps alike are a pause (dated 0), three end it. A
  // registered sequence (pause_steps 0) stops at the first step alike.
  for (int pause_steps : {kPauseSteps, 0}) {
    for (int cut : {4, 5}) {
      const TriangleMesh m = test::grid(12, 2);
      std::vector<int> labels(m.V.size());
      for (std::size_t v = 0; v < m.V.size(); ++v) labels[v] = m.V[v].x() <= 4 ? 0 : 1;
      SequenceDates d = three_rigid(m, labels, {{0, 0}, {1, cut}}, {{0, -1}, {1, 0}}, pause_steps);
      feed(d, m, cut + 2, [&](std::size_t v, int step) {
        const bool off = step < 2 || step >= cut;
        return Eigen::Vector3d(0, 0, labels[v] == 1 && off ? 3.0 * kError * std::sqrt(2.0) : 0.0);
      });
      const auto changes = d.dates();
      if (cut == 4 && pause_steps == kPauseSteps) {
        REQUIRE(changes.size() == 1);
        CHECK(changes[0].to == 0);
      } else {
        CHECK(changes.empty());
      }
    }
  }
}

TEST_CASE("A child between its parent and the rest is dated against the rest", "[dates]") {
  // x <= 4: the body (0, the root); 4 < x <= 8: the neck (2), cut at step 5 from the cluster of
  // the head (1, x > 8, first step 1), which nods (y) from step 1 while the neck carries both
  // (z) from step 3. Against the head the neck parts from step 1; against the body from 3.
  const TriangleMesh m = test::grid(12, 2);
  const std::vector<int> labels = three_bands(m, 2, 1);
  SequenceDates d = three_rigid(m, labels, {{0, 0}, {1, 1}, {2, 5}}, {{0, -1}, {1, 0}, {2, 1}});
  const double extra = 3.0 * kError * std::sqrt(2.0);
  feed(d, m, 6, [&](std::size_t v, int step) {
    return Eigen::Vector3d(0, labels[v] == 1 && step >= 1 ? extra : 0.0, labels[v] != 0 && step >= 3 ? extra : 0.0);
  });
  const auto changes = d.dates();
  REQUIRE(changes.size() == 1);
  CHECK(changes[0].cluster == 2);
  CHECK(changes[0].to == 3);
  CHECK(changes[0].traded == -1);
}

namespace {
// The strip's steps with no common motion: D = extra(v, step) only.
template <class Extra>
void feed_still(SequenceDates& d, const TriangleMesh& m, int steps, Extra extra) {
  std::vector<Eigen::Vector3d> X = m.V;
  for (int step = 0; step < steps; ++step) {
    std::vector<Eigen::Vector3d> D(X.size());
    for (std::size_t v = 0; v < X.size(); ++v) D[v] = extra(v, step);
    d.add_step(X, D);
    for (std::size_t v = 0; v < X.size(); ++v) X[v] += D[v];
  }
}

// The strip in two: x <= 4 still from start to end, x > 4 turning away (r = 3) from step
// `moves`. The steps left the moving side with the cluster of frame 0 (`root`, rigid) and cut
// the still side off at step `cut` as cluster 1 (static, its parent `root`).
SequenceDates still_cut(const TriangleMesh& m, int moves, int cut, bool root_final, std::vector<int>& labels) {
  labels.assign(m.V.size(), 0);
  for (std::size_t v = 0; v < m.V.size(); ++v) labels[v] = m.V[v].x() <= 4 ? 1 : root_final ? 0 : 2;
  SequenceDates d(Adjacency(m.V.size(), m.F), labels,
                  {{0, ClusterKind::rigid}, {1, ClusterKind::static_}, {2, ClusterKind::rigid}},
                  {{0, 0}, {1, cut}, {2, cut}}, {{0, -1}, {1, 0}, {2, 0}}, kError, 1.0, 0);
  feed_still(d, m, 6, [&](std::size_t v, int step) {
    return Eigen::Vector3d(0, 0, m.V[v].x() > 4 && step >= moves ? 3.0 * kError * std::sqrt(2.0) : 0.0);
  });
  return d;
}

// still_roots() traded the two: the still side (x <= 4) is the root, 0, the moving side 1.
void check_still_side_took_root(SequenceDates& d, const TriangleMesh& m) {
  const auto trades = d.still_roots();
  REQUIRE(trades.size() == 1);
  CHECK(trades[0] == std::make_pair(1, 0));
  for (std::size_t v = 0; v < m.V.size(); ++v) CHECK(d.labels()[v] == (m.V[v].x() <= 4 ? 0 : 1));
}
}  // namespace

TEST_CASE("A still part cut from the moving cluster of frame 0 it moved with takes its place", "[dates]") {
  // At frame 0 nothing moves: the side that went on as it was is the still one. The two trade
  // vertices and kinds; the moving side keeps the cut's step (it moved from there).
  const TriangleMesh m = test::grid(12, 2);
  std::vector<int> labels;
  SequenceDates d = still_cut(m, 2, 2, true, labels);
  check_still_side_took_root(d, m);
  CHECK(d.dates().empty());
}

TEST_CASE("A still part cut a step after the two parted takes the place of frame 0's cluster too", "[dates]") {
  // The moving side turns from step 2, the steps cut the still side off at step 3 (a cut comes
  // once the parting passes T_transf). The two had moved alike before step 2: they trade, and the
  // moving side, which now carries the cut's step, is dated back to 2.
  const TriangleMesh m = test::grid(12, 2);
  std::vector<int> labels;
  SequenceDates d = still_cut(m, 2, 3, true, labels);
  check_still_side_took_root(d, m);
  const auto changes = d.dates();
  REQUIRE(changes.size() == 1);
  CHECK(changes[0].cluster == 1);
  CHECK(changes[0].from == 3);
  CHECK(changes[0].to == 2);

  // Cut at step 3 from a root that moved from step 0: it was never still, no trade.
  SequenceDates moved = still_cut(m, 0, 3, true, labels);
  CHECK(moved.still_roots().empty());
}

TEST_CASE("A still part cut from a cluster of frame 0 that moved before the cut keeps its own id", "[dates]") {
  const TriangleMesh m = test::grid(12, 2);
  std::vector<int> labels;
  SequenceDates d = still_cut(m, 0, 2, true, labels);  // the root moved from step 0
  CHECK(d.still_roots().empty());
  CHECK(d.labels() == labels);
}

TEST_CASE("A still part cut from a cluster of frame 0 that is gone is dated from step 0", "[dates]") {
  // The steps cut both sides off the cluster of frame 0, which kept no vertex.
  const TriangleMesh m = test::grid(12, 2);
  std::vector<int> labels;
  SequenceDates d = still_cut(m, 2, 2, false, labels);
  CHECK(d.still_roots().empty());
  const auto changes = d.dates();
  REQUIRE(changes.size() == 1);
  CHECK(changes[0].cluster == 1);
  CHECK(changes[0].from == 2);
  CHECK(changes[0].to == 0);
  CHECK(d.labels() == labels);
}

namespace {
// The strip in three bands: 0 (x <= 4, the cluster of frame 0), 1 (4 < x <= 8, cut from 0 at
// step 1) and 2 (x > 8, first step `first`, parent `parent`), all rigid. Everything translates
// by (0, 0, 1) a step; from step 1 bands 1 and 2 move 3 bounds further along z, as one; from
// step `turn` band 2 alone also moves 3 bounds along y a step, and by `drift` bounds along y
// at every step from 1.
std::vector<DateChange> chain_end(int first, int parent, int turn, double drift = 0.0) {
  const TriangleMesh m = test::grid(12, 2);
  const std::vector<int> labels = three_bands(m, 1, 2);
  SequenceDates d = three_rigid(m, labels, {{0, 0}, {1, 1}, {2, first}}, {{0, -1}, {1, 0}, {2, parent}}, 0);
  const double bound = kError * std::sqrt(2.0);
  feed(d, m, 8, [&](std::size_t v, int step) {
    const int band = labels[v];
    const double y = band == 2 ? (step >= turn ? 3.0 * bound : 0.0) + (step >= 1 ? drift * bound : 0.0) : 0.0;
    return Eigen::Vector3d(0, y, band > 0 && step >= 1 ? 3.0 * bound : 0.0);
  });
  CHECK(d.dates().empty());  // nothing parted before its cut
  return d.ends();
}
}  // namespace

TEST_CASE("The end of a chain that moved with its only neighbour is dated from the step it parted", "[dates]") {
  // Band 2 as the cluster of frame 0 (the steps left frame 0's id on the far part), or cut
  // with band 1 at step 1: either way it moved as band 1 until step 5. Band 0, the other end,
  // parted from band 1 at band 1's own first step: that is band 1's date, not band 0's.
  for (const auto& [first, parent] : {std::pair{0, -1}, std::pair{1, 0}}) {
    const auto changes = chain_end(first, parent, 5);
    REQUIRE(changes.size() == 1);
    CHECK(changes[0].cluster == 2);
    CHECK(changes[0].from == first);
    CHECK(changes[0].to == 5);
    CHECK(changes[0].parent == 1);
    CHECK(changes[0].ratio > 1.0);
  }
}

TEST_CASE("The end of a chain that parts slowly from its first step keeps about that step", "[dates]") {
  // Band 2 drifts from band 1 by 0.8 bounds a step from step 1, within the limit at every step,
  // then turns at step 5. Composed, the drift passes what the steps' errors add up to at the
  // second step (0.8 x 2 / sqrt 2 = 1.13): a slow parting is not pushed to the turn.
  const auto changes = chain_end(1, 0, 5, 0.8);
  REQUIRE(changes.size() <= 1);
  if (!changes.empty()) CHECK(changes[0].to <= 2);
  CHECK(chain_end(1, 0, 1).empty());  // it turned at its cut: nothing to move
}

namespace {
// The strip in two (x <= 4 the parent, first step 0; x > 4 the child, cut at step 4, where it
// turns off by 3 bounds along y). At steps 1-3 the child is pushed along z by `push` bounds a
// step: as a whole (a translation), or by push x (1 + 1.5 cos(pi (x - 4) / 2)) (a wave along the
// child, which no rigid motion takes up). Registered dating (pause 0), with or without
// compose_back.
std::vector<DateChange> pushed(double push, bool smooth, bool compose_back, int parent = 0) {
  const TriangleMesh m = test::grid(12, 2);
  std::vector<int> labels(m.V.size());
  for (std::size_t v = 0; v < m.V.size(); ++v) labels[v] = m.V[v].x() <= 4 ? 0 : 1;
  SequenceDates d(Adjacency(m.V.size(), m.F), labels, {{0, ClusterKind::rigid}, {1, ClusterKind::rigid}}, {{0, 0}, {1, 4}},
                  {{0, -1}, {1, parent}}, kError, 1.0, 0, compose_back);
  const double bound = kError * std::sqrt(2.0);
  feed(d, m, 6, [&](std::size_t v, int step) {
    if (labels[v] != 1) return Eigen::Vector3d::Zero().eval();
    const double wave = 1.0 + 1.5 * std::cos(M_PI * (m.V[v].x() - 4.0) / 2.0);
    const double z = step >= 1 && step <= 3 ? push * bound * (smooth ? wave : 1.0) : 0.0;
    return Eigen::Vector3d(0, step >= 4 ? 3.0 * bound : 0.0, z);
  });
  return d.dates();
}
}  // namespace

TEST_CASE("A registered child pushed slowly before its cut is dated from the push, composed over the steps",
          "[dates]") {
  // 0.8 bounds a step: within the limit at every step, so the walk back stops at step 3; composed
  // over steps 1-3 the push is 2.4 bounds against sqrt 3 of error (1.39 x the bound).
  CHECK(pushed(0.8, false, false).empty());
  const auto changes = pushed(0.8, false, true);
  REQUIRE(changes.size() == 1);
  CHECK(changes[0].from == 4);
  CHECK(changes[0].to == 1);
  CHECK(changes[0].ratio > 1.0);
  // A parent that is not final (7: no vertex left): against the cluster that borders it, alike.
  const auto against_neighbour = pushed(0.8, false, true, 7);
  REQUIRE(against_neighbour.size() == 1);
  CHECK(against_neighbour[0].to == 1);
}

TEST_CASE("A drag before the cut that the child's own rigid motion does not take up keeps the date",
          "[dates]") {
  // CPD's smooth field drags a leg along with its swinging neighbour before its own motion
  // starts, and deforms it: composed the drag passes the bound too (about 1.5), but the child's
  // own fit leaves it further off than the step error, which a part that moves as one does not.
  CHECK(pushed(0.9, true, true).empty());
  CHECK(pushed(0.9, false, true).size() == 1);  // the same push as a whole is dated
}

TEST_CASE("The parent as it was at the cut: a middle cut last from the end of its chain trades with it", "[dates]") {
  // x <= 3: cluster 0, the rest; A (3 < x <= 6), B (6 < x <= 9) and E (x > 9) move on as one
  // from step 2; from step 4 B and E move on their own as one (A goes on), from step 6 E alone.
  // The steps kept the cluster of step 2 on the far end E (1) and cut A from it at step 5 (2)
  // and B at step 7 (3): A does not border its parent, which at step 4 was B and E together.
  const TriangleMesh m = test::grid(12, 2);
  std::vector<int> labels(m.V.size());
  for (std::size_t v = 0; v < m.V.size(); ++v) {
    const double x = m.V[v].x();
    labels[v] = x <= 3 ? 0 : x <= 6 ? 2 : x <= 9 ? 3 : 1;
  }
  SequenceDates d(Adjacency(m.V.size(), m.F), labels,
                  {{0, ClusterKind::rigid}, {1, ClusterKind::rigid}, {2, ClusterKind::rigid}, {3, ClusterKind::rigid}},
                  {{0, 0}, {1, 2}, {2, 5}, {3, 7}}, {{0, -1}, {1, 0}, {2, 1}, {3, 1}}, kError, 1.0, kPauseSteps);
  const double extra = 3.0 * kError * std::sqrt(2.0);
  feed(d, m, 8, [&](std::size_t v, int step) {
    const double x = m.V[v].x();
    return Eigen::Vector3d(x > 9 && step >= 6 ? extra : 0.0, x > 6 && step >= 4 ? extra : 0.0,
                           x > 3 && step >= 2 ? extra : 0.0);
  });
  const auto changes = d.dates();
  REQUIRE(changes.size() == 2);
  CHECK(changes[0].cluster == 2);  // A parted at step 4 and went on: it takes the cluster of step 2
  CHECK(changes[0].to == 4);
  CHECK(changes[0].traded == 1);
  CHECK(changes[1].cluster == 3);  // B, against A now its parent, from step 4 too
  CHECK(changes[1].to == 4);
  CHECK(changes[1].traded == -1);
  const auto& after = d.labels();
  for (std::size_t v = 0; v < m.V.size(); ++v) {
    const double x = m.V[v].x();
    CHECK(after[v] == (x <= 3 ? 0 : x <= 6 ? 1 : x <= 9 ? 3 : 2));
  }
}
