// The segmenter on small hand-checkable meshes: a strip of quads whose halves move.
#include <catch2/catch.hpp>

#include <set>

#include "meshes.h"
#include "meshseq/segmentation/segmenter.h"
#include "meshseq/segmentation/sequence_relaxation.h"

#include <map>

using namespace meshseq;

namespace {
TriangleMesh strip(int nx, int ny) { return test::grid(nx, ny); }
Params params() {
  Params p;
  p.t_static = 1e-6;
  p.t_transf = 1e-3;
  p.error = ErrorType::max;
  return p;
}

// A strip of 40 x 2 quads (123 vertices) translating by (0, 0, 1) a step for two steps, segmented
// with E_T average, t_transf 0.1 and min_cluster 0.1 (13 vertices); at step 1 the vertices whose
// frame-0 x `further` picks move 0.3 further. Returns the cluster of vertex 0 after step 0.
// The two steps of that motion, each given to take(step, X, D).
template <class Pick, class Take>
void translate_then_part_steps(const TriangleMesh& m, Pick further, Take take) {
  std::vector<Eigen::Vector3d> X = m.V;
  for (int step = 0; step < 2; ++step) {
    std::vector<Eigen::Vector3d> D(X.size(), Eigen::Vector3d(0, 0, 1));
    if (step == 1)
      for (std::size_t v = 0; v < X.size(); ++v)
        if (further(m.V[v].x())) D[v].z() += 0.3;
    take(step, X, D);
    for (std::size_t v = 0; v < X.size(); ++v) X[v] += D[v];
  }
}
template <class Pick>
int translate_then_part(Segmenter& seg, const TriangleMesh& m, Pick further) {
  int first = -1;
  translate_then_part_steps(m, further, [&](int step, const auto& X, const auto& D) {
    seg.add_step(X, D);
    if (step == 0) first = seg.labels()[0];
  });
  return first;
}
// The refit (begin_refit, refit_step) over the same two steps.
template <class Pick>
void refit_translate_then_part(Segmenter& seg, const TriangleMesh& m, Pick further) {
  seg.begin_refit();
  translate_then_part_steps(m, further, [&](int, const auto& X, const auto& D) { seg.refit_step(X, D); });
}
Params average_params() {
  Params p = params();
  p.t_transf = 0.1;
  p.error = ErrorType::average;
  p.min_cluster = 0.1;
  return p;
}
}  // namespace

TEST_CASE("Static half and translating half give two clusters of the right kinds", "[segmenter]") {
  const TriangleMesh m = strip(10, 3);
  Segmenter seg(m, params());
  std::vector<Eigen::Vector3d> X = m.V, D(m.V.size(), Eigen::Vector3d::Zero());
  for (std::size_t v = 0; v < X.size(); ++v)
    if (X[v].x() > 5.0) D[v] = Eigen::Vector3d(0, 0, 0.5);
  seg.add_step(X, D);
  const auto labels = seg.labels();
  std::set<int> left, right;
  for (std::size_t v = 0; v < X.size(); ++v) (X[v].x() > 5.0 ? right : left).insert(labels[v]);
  REQUIRE(left.size() == 1);
  REQUIRE(right.size() == 1);
  CHECK(*left.begin() != *right.begin());
  CHECK(seg.clusters()[*left.begin()].kind == ClusterKind::static_);
  CHECK(seg.clusters()[*right.begin()].kind == ClusterKind::rigid);
  // The rigid cluster's motion is the translation.
  const auto& mo = seg.clusters()[*right.begin()].motions.back().motion;
  CHECK((mo.b - Eigen::Vector3d(0, 0, 0.5)).norm() < 1e-9);
  CHECK((mo.R - Eigen::Matrix3d::Identity()).norm() < 1e-9);
}

TEST_CASE("A motion starting at a later step creates a cluster at that step", "[segmenter]") {
  const TriangleMesh m = strip(12, 2);
  Segmenter seg(m, params());
  std::vector<Eigen::Vector3d> X = m.V;
  for (int step = 0; step < 5; ++step) {
    std::vector<Eigen::Vector3d> D(X.size(), Eigen::Vector3d::Zero());
    if (step >= 3) {
      // Rotate the part x > 6 about the line x = 6, y axis, by 0.2 rad a step.
      const Eigen::Matrix3d R = Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()).toRotationMatrix();
      for (std::size_t v = 0; v < X.size(); ++v)
        if (m.V[v].x() > 6.0) {
          const Eigen::Vector3d c(6, X[v].y(), 0);
          D[v] = (R * (X[v] - c) + c) - X[v];
        }
    }
    seg.add_step(X, D);
    for (std::size_t v = 0; v < X.size(); ++v) X[v] += D[v];
  }
  const auto labels = seg.labels();
  const int moving = labels[m.V.size() - 1], still = labels[0];
  REQUIRE(moving != still);
  CHECK(seg.clusters()[moving].first_frame == 3);
  CHECK(seg.clusters()[moving].parent == still);
  CHECK(seg.clusters()[moving].kind == ClusterKind::rigid);
  CHECK(seg.clusters()[still].kind == ClusterKind::static_);
  CHECK(seg.clusters()[still].first_frame == 0);
  for (std::size_t v = 0; v < m.V.size(); ++v) CHECK(labels[v] == (m.V[v].x() > 6.0 ? moving : still));
}

TEST_CASE("A uniformly stretched strip is labelled stretched, a translated one rigid", "[segmenter]") {
  const TriangleMesh m = strip(20, 2);
  for (bool stretch : {true, false}) {
    Segmenter seg(m, params());
    std::vector<Eigen::Vector3d> D(m.V.size());
    for (std::size_t v = 0; v < D.size(); ++v)
      D[v] = stretch ? Eigen::Vector3d(0.3 + 0.05 * m.V[v].x(), 0, 0) : Eigen::Vector3d(0.5, 0, 0);
    seg.add_step(m.V, D);
    const auto labels = seg.labels();
    CHECK(std::set<int>(labels.begin(), labels.end()).size() == 1);
    CHECK(seg.clusters()[labels[0]].kind == (stretch ? ClusterKind::stretched : ClusterKind::rigid));
  }
}

TEST_CASE("A part moving apart is cut even when the average residual of its cluster hides it", "[segmenter]") {
  // A strip translating as one; at step 1 its last 5 columns (15 of 123 vertices) move 0.3
  // further. The rigid fit of the whole strip then errs by 0.062 on average, under t_transf =
  // 0.1 (the cluster holds, E_T average), and by 0.17-0.19 on those 15: a connected region
  // over t_transf of at least min_cluster (13 vertices). It is cut off as a child cluster made
  // at step 1; the strip's cluster keeps the rest, its id and its birth at step 0.
  const TriangleMesh m = strip(40, 2);
  Segmenter seg(m, average_params());
  translate_then_part(seg, m, [](double x) { return x >= 36.0; });
  const auto labels = seg.labels();
  const int far = labels[m.V.size() - 1], near = labels[0];
  REQUIRE(far != near);
  CHECK(seg.clusters()[near].first_frame == 0);
  CHECK(seg.clusters()[far].first_frame == 1);
  CHECK(seg.clusters()[far].parent == near);
  for (std::size_t v = 0; v < m.V.size(); ++v) CHECK(labels[v] == (m.V[v].x() >= 36.0 ? far : near));
}

TEST_CASE("Steps of the wrong length are refused", "[segmenter]") {
  const TriangleMesh m = strip(2, 2);
  Segmenter seg(m, params());
  CHECK_THROWS_AS(seg.add_step(std::vector<Eigen::Vector3d>(3), std::vector<Eigen::Vector3d>(3)), std::invalid_argument);
}

namespace {
// A strip(10, 2): x <= 5 still, x > 5 turns about the line x = 5 a little more
// every frame; frames 0 .. 4.
std::vector<std::vector<Eigen::Vector3d>> turning_frames(const TriangleMesh& m) {
  std::vector<std::vector<Eigen::Vector3d>> frames{m.V};
  for (int f = 1; f <= 4; ++f) {
    const Eigen::Matrix3d R = Eigen::AngleAxisd(0.15 * f, Eigen::Vector3d::UnitY()).toRotationMatrix();
    std::vector<Eigen::Vector3d> X = m.V;
    for (auto& x : X)
      if (x.x() > 5.0) {
        const Eigen::Vector3d c(5, x.y(), 0);
        x = R * (x - c) + c;
      }
    frames.push_back(X);
  }
  return frames;
}
}  // namespace

TEST_CASE("Sequence relaxation moves a misplaced boundary column back", "[relaxation]") {
  const TriangleMesh m = strip(10, 2);
  // Truth: x <= 5 still, x > 5 turns about the line x = 5 a little more every frame.
  std::vector<int> labels(m.V.size());
  for (std::size_t v = 0; v < m.V.size(); ++v) labels[v] = m.V[v].x() > 4.0 ? 1 : 0;  // column x = 5 misplaced
  std::map<int, ClusterKind> kinds{{0, ClusterKind::static_}, {1, ClusterKind::rigid}};
  SequenceRelaxation relax(Adjacency(m.V.size(), m.F), labels, kinds, m.V);
  const auto frames = turning_frames(m);
  for (std::size_t f = 1; f < frames.size(); ++f) relax.add_frame(frames[f]);
  CHECK(relax.end_round() == 3);  // the three vertices of column x = 5
  for (std::size_t v = 0; v < m.V.size(); ++v) CHECK(relax.labels()[v] == (m.V[v].x() > 5.0 ? 1 : 0));
}


TEST_CASE("Sequence relaxation over steps ignores drift that positions since frame 0 carry", "[relaxation]") {
  const TriangleMesh m = strip(10, 2);
  std::vector<int> labels(m.V.size());
  for (std::size_t v = 0; v < m.V.size(); ++v) labels[v] = m.V[v].x() > 4.0 ? 1 : 0;  // column x = 5 misplaced
  const std::map<int, ClusterKind> kinds{{0, ClusterKind::static_}, {1, ClusterKind::rigid}};
  const auto frames = turning_frames(m);
  // A tracking that drifts: every frame, column x = 5 lies 0.2 further along -z, as if it
  // turned with x > 5; each step's own displacement is right.
  std::vector<std::vector<Eigen::Vector3d>> tracked = frames;
  for (std::size_t f = 1; f < tracked.size(); ++f)
    for (std::size_t v = 0; v < m.V.size(); ++v)
      if (m.V[v].x() == 5.0) tracked[f][v].z() -= 0.2 * static_cast<double>(f);
  SequenceRelaxation by_frames(Adjacency(m.V.size(), m.F), labels, kinds, m.V);
  SequenceRelaxation by_steps(Adjacency(m.V.size(), m.F), labels, kinds, m.V);
  for (std::size_t f = 1; f < frames.size(); ++f) {
    by_frames.add_frame(tracked[f]);
    std::vector<Eigen::Vector3d> Y = tracked[f - 1];  // the step's displacement, without the drift
    for (std::size_t v = 0; v < m.V.size(); ++v) Y[v] += frames[f][v] - frames[f - 1][v];
    by_steps.add_pair(tracked[f - 1], Y);
  }
  by_frames.end_round();
  CHECK(by_steps.end_round() == 3);
  for (std::size_t v = 0; v < m.V.size(); ++v) {
    CHECK(by_steps.labels()[v] == (m.V[v].x() > 5.0 ? 1 : 0));
    if (m.V[v].x() == 5.0) CHECK(by_frames.labels()[v] == 1);  // the drift kept it on the wrong side
  }
}

TEST_CASE("Sequence relaxation takes no vertex from a cluster at the minimum size", "[relaxation]") {
  const TriangleMesh m = strip(10, 2);
  std::vector<int> labels(m.V.size());
  for (std::size_t v = 0; v < m.V.size(); ++v) labels[v] = m.V[v].x() > 4.0 ? 1 : 0;
  const std::size_t ones = static_cast<std::size_t>(std::count(labels.begin(), labels.end(), 1));
  SequenceRelaxation relax(Adjacency(m.V.size(), m.F), labels, {{0, ClusterKind::static_}, {1, ClusterKind::rigid}},
                           m.V, 3, ones);
  const auto frames = turning_frames(m);
  for (std::size_t f = 1; f < frames.size(); ++f) relax.add_frame(frames[f]);
  CHECK(relax.end_round() == 0);
  CHECK(relax.labels() == labels);
}

TEST_CASE("A region cut off because the rest changed its motion keeps the cluster's id and birth",
          "[segmenter]") {
  // The strip of the case above translating as one; at step 1 all but its last 5 columns move
  // 0.3 further, and those 15 vertices go on as before. The step's fit of the whole leaves the
  // 15 off by more than t_transf, the rest within it: the 15 are the region cut off. But the
  // rest is the side whose motion changed (0.3 from the step-0 motion, over t_transf) and the
  // region went on with it exactly: the region continues the cluster, its id and its birth at
  // step 0, and the rest is the child made at step 1.
  const TriangleMesh m = strip(40, 2);
  Segmenter seg(m, average_params());
  const int id = translate_then_part(seg, m, [](double x) { return x < 36.0; });
  const auto labels = seg.labels();
  const int far = labels[m.V.size() - 1], near = labels[0];
  REQUIRE(far != near);
  CHECK(far == id);
  CHECK(seg.clusters()[far].first_frame == 0);
  CHECK(seg.clusters()[near].first_frame == 1);
  CHECK(seg.clusters()[near].parent == far);
  for (std::size_t v = 0; v < m.V.size(); ++v) CHECK(labels[v] == (m.V[v].x() >= 36.0 ? far : near));
}

namespace {
// A strip of 10 x 2 quads (x = 0 .. 10) translating by t = (0, 0, 0.5) for one step (one rigid
// cluster), then by t plus `off` on x <= `cut` and `away` on x > `cut` (the larger side): the
// side x <= cut should keep the cluster's id, and the other side be its child of step 1.
void check_kept_by_near_side(double cut, const Eigen::Vector3d& off, const Eigen::Vector3d& away) {
  const TriangleMesh m = strip(10, 2);
  Segmenter seg(m, params());
  const Eigen::Vector3d t(0, 0, 0.5);
  seg.add_step(m.V, std::vector<Eigen::Vector3d>(m.V.size(), t));
  const int id = seg.labels()[0];
  std::vector<Eigen::Vector3d> X = m.V, D(m.V.size());
  for (auto& x : X) x += t;
  for (std::size_t v = 0; v < X.size(); ++v) D[v] = t + (m.V[v].x() > cut ? away : off);
  seg.add_step(X, D);
  const auto labels = seg.labels();
  for (std::size_t v = 0; v < X.size(); ++v) CHECK((labels[v] == id) == (m.V[v].x() <= cut));
  const int other = labels.back();
  CHECK(seg.clusters()[other].first_frame == 1);
  CHECK(seg.clusters()[other].parent == id);
}
}  // namespace

TEST_CASE("The piece whose motion went on keeps the cluster's id, even when no piece is within t_transf",
          "[segmenter]") {
  // x <= 3 goes on with t, off by 2 t_transf (matching error); x > 3 leaves it by 10.
  check_kept_by_near_side(3.0, Eigen::Vector3d(0, 2e-3, 0), Eigen::Vector3d(0, 10e-3, 0));
}

TEST_CASE("Of two pieces both within t_transf of the previous motion, the closer keeps the id",
          "[segmenter]") {
  // Along the strip (no rotation takes it up): x <= 2 goes on with t, off by half t_transf;
  // x > 2 leaves it by 0.9 t_transf. Both are within t_transf of the previous motion, but the
  // whole is not rigid within it (its fit leaves x <= 2 off by 1.12 t_transf).
  check_kept_by_near_side(2.0, Eigen::Vector3d(-0.5e-3, 0, 0), Eigen::Vector3d(0.9e-3, 0, 0));
}

TEST_CASE("A cluster dated earlier over the sequence moves its record, event and steps", "[segmenter]") {
  // The strip of translate_then_part: the far columns are cut at step 1. Dated from step 0
  // (as SequenceDates would, had they moved apart then), the record and its creation event
  // say 0, the events stay in step order, and the refit gives it a motion at step 0 too.
  const TriangleMesh m = strip(40, 2);
  Segmenter seg(m, average_params());
  translate_then_part(seg, m, [](double x) { return x >= 36.0; });
  const int far = seg.labels()[m.V.size() - 1];
  REQUIRE(seg.clusters()[far].first_frame == 1);
  CHECK_THROWS_AS(seg.apply_dates({DateChange{far, 1, 2, 3.0}}), std::invalid_argument);
  seg.apply_dates({DateChange{far, 1, 0, 3.0}});
  CHECK(seg.clusters()[far].first_frame == 0);
  REQUIRE(seg.date_changes().size() == 1);
  int previous = -1;
  bool found = false;
  for (const auto& e : seg.events()) {
    CHECK(e.frame >= previous);
    previous = e.frame;
    if (e.cluster == far && e.type == Event::Type::created) found = e.frame == 0;
  }
  CHECK(found);
  refit_translate_then_part(seg, m, [](double x) { return x >= 36.0; });
  const auto& motions = seg.clusters()[far].motions;
  REQUIRE(motions.size() == 2);
  CHECK(motions[0].frame == 0);
  CHECK((motions[0].motion.b - Eigen::Vector3d(0, 0, 1)).norm() < 1e-9);
}

TEST_CASE("A piece cut over the sequence and dated earlier moves with its parent's kind at every step",
          "[segmenter]") {
  // The strip of translate_then_part; the whole-sequence stage cuts the columns x < 10 from the
  // near cluster, dated from step 1, and SequenceDates moves that to step 0. The piece has no
  // steps of its own: the refit fits it at both steps (it used to get a motion at step 0 only
  // and stand still at step 1, which the re-posing counted as error).
  const TriangleMesh m = strip(40, 2);
  Segmenter seg(m, average_params());
  translate_then_part(seg, m, [](double x) { return x >= 36.0; });
  const int near = seg.labels()[0];
  Split s;
  s.parent = near;
  s.piece = static_cast<int>(seg.clusters().size());
  s.first_frame = 1;
  std::vector<int> labels = seg.labels();
  for (std::size_t v = 0; v < labels.size(); ++v)
    if (m.V[v].x() < 10.0) labels[v] = s.piece;
  seg.apply_split(labels, s);
  seg.apply_dates({DateChange{s.piece, 1, 0, 3.0}});
  CHECK(seg.clusters()[s.piece].first_frame == 0);
  refit_translate_then_part(seg, m, [](double x) { return x >= 36.0; });
  const auto& motions = seg.clusters()[s.piece].motions;
  REQUIRE(motions.size() == 2);
  CHECK(motions[1].frame == 1);
  CHECK((motions[1].motion.b - Eigen::Vector3d(0, 0, 1)).norm() < 1e-9);
  CHECK(seg.reconstruction_rmse() < 1e-9);
}

TEST_CASE("A cluster dated later over the sequence takes the neighbour it moved with as its parent", "[segmenter]") {
  // The far columns, cut at step 1, dated from step 2 (as SequenceDates::ends would, had they
  // moved with the rest until then): the record, its parent and its creation event say so, and
  // the steps before 2 are no longer its own.
  const TriangleMesh m = strip(40, 2);
  Segmenter seg(m, average_params());
  translate_then_part(seg, m, [](double x) { return x >= 36.0; });
  const int far = seg.labels()[m.V.size() - 1], near = seg.labels()[0];
  REQUIRE(seg.clusters()[far].first_frame == 1);
  REQUIRE_FALSE(seg.clusters()[far].motions.empty());
  CHECK_THROWS_AS(seg.apply_dates({DateChange{far, 1, 2, 1.5}}), std::invalid_argument);  // no neighbour
  CHECK_THROWS_AS(seg.apply_dates({DateChange{near, 0, 1, 1.5, -1, far}}), std::invalid_argument);  // a cycle
  CHECK(seg.descends(far, near));
  CHECK_FALSE(seg.descends(near, far));
  seg.apply_dates({DateChange{far, 1, 2, 1.5, -1, near}});
  CHECK(seg.clusters()[far].first_frame == 2);
  CHECK(seg.clusters()[far].parent == near);
  CHECK(seg.clusters()[far].motions.empty());
  bool found = false;
  for (const auto& e : seg.events())
    if (e.cluster == far && e.type == Event::Type::created) found = e.frame == 2;
  CHECK(found);
}

TEST_CASE("Vertices in no triangle join the cluster whose motion they share, not clusters of their own",
          "[segmenter]") {
  // The strip of the first case plus two vertices in no triangle: one still, one moving with
  // the right half. Each would be a cluster of one vertex (no neighbour to merge into).
  TriangleMesh m = strip(10, 3);
  const std::size_t n = m.V.size();
  m.V.push_back(Eigen::Vector3d(2.0, 9.0, 0.0));
  m.V.push_back(Eigen::Vector3d(8.0, 9.0, 0.0));
  Params p = params();
  p.min_cluster = 0.05;
  Segmenter seg(m, p);
  std::vector<Eigen::Vector3d> X = m.V, D(m.V.size(), Eigen::Vector3d::Zero());
  for (std::size_t v = 0; v < X.size(); ++v)
    if (X[v].x() > 5.0) D[v] = Eigen::Vector3d(0, 0, 0.5);
  seg.add_step(X, D);
  const auto labels = seg.labels();
  std::set<int> ids(labels.begin(), labels.end());
  CHECK(ids.size() == 2);
  CHECK(labels[n] == labels[0]);           // the still one with the still half
  CHECK(labels[n + 1] == labels[n - 1]);   // the moving one with the moving half
}

TEST_CASE("A small separate piece that moves on its own stays a cluster, dated when it starts",
          "[segmenter]") {
  // The strip of 10 x 3 quads, its right half moving up from step 0, and beside it a separate
  // square of 2 x 2 quads (9 vertices, under min_cluster) that is still at step 0 and turns
  // about its own centre at step 1. Taken into any cluster, it would spoil that cluster's fit.
  TriangleMesh m = strip(10, 3);
  const int n = static_cast<int>(m.V.size());
  const TriangleMesh sq = test::grid(2, 2);
  for (const auto& v : sq.V) m.V.push_back(v * 0.5 + Eigen::Vector3d(2.0, 6.0, 0.0));
  for (const auto& f : sq.F) m.F.push_back({f[0] + n, f[1] + n, f[2] + n});
  Params p = params();
  p.min_cluster = 0.2;  // 29 vertices: the square is under it
  Segmenter seg(m, p);
  std::vector<Eigen::Vector3d> X = m.V;
  const Eigen::Vector3d c(2.5, 6.5, 0.0);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (int step = 0; step < 3; ++step) {
    std::vector<Eigen::Vector3d> D(X.size(), Eigen::Vector3d::Zero());
    for (int v = 0; v < n; ++v)
      if (m.V[v].x() > 5.0) D[v] = Eigen::Vector3d(0, 0, 0.5);
    if (step >= 1)
      for (std::size_t v = n; v < X.size(); ++v) D[v] = R * (X[v] - c) + c - X[v];
    seg.add_step(X, D);
    for (std::size_t v = 0; v < X.size(); ++v) X[v] += D[v];
  }
  const auto labels = seg.labels();
  CHECK(std::set<int>(labels.begin(), labels.end()).size() == 3);
  CHECK(labels[0] != labels[n - 1]);  // the strip's still and moving halves
  for (std::size_t v = n; v < labels.size(); ++v) {
    CHECK(labels[v] == labels[n]);  // the square, one cluster of its own
    CHECK(labels[v] != labels[0]);
    CHECK(labels[v] != labels[n - 1]);
  }
  const ClusterRecord& square = seg.clusters().at(labels[n]);
  CHECK(square.kind == ClusterKind::rigid);
  CHECK(square.first_frame == 1);
  // The strip's halves are exact: the still half static from step 0, the moving one rigid.
  CHECK(seg.clusters().at(labels[0]).kind == ClusterKind::static_);
  CHECK(seg.clusters().at(labels[n - 1]).first_frame == 0);
}

TEST_CASE("Two clusters that trade vertices trade kinds and motions, and the refit follows", "[segmenter]") {
  // The strip whose part x > 6 turns from step 3: the still cluster and the turning one trade
  // vertices, as SequenceDates::still_roots trades them, then kinds: each id keeps its first
  // step and parent, and the refit gives the turning part's motions to the id it now holds.
  const TriangleMesh m = strip(12, 2);
  Segmenter seg(m, params());
  auto steps = [&](auto&& take) {
    std::vector<Eigen::Vector3d> X = m.V;
    for (int step = 0; step < 5; ++step) {
      std::vector<Eigen::Vector3d> D(X.size(), Eigen::Vector3d::Zero());
      const Eigen::Matrix3d R = Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()).toRotationMatrix();
      for (std::size_t v = 0; v < X.size() && step >= 3; ++v)
        if (m.V[v].x() > 6.0) {
          const Eigen::Vector3d c(6, X[v].y(), 0);
          D[v] = (R * (X[v] - c) + c) - X[v];
        }
      take(X, D);
      for (std::size_t v = 0; v < X.size(); ++v) X[v] += D[v];
    }
  };
  steps([&](const auto& X, const auto& D) { seg.add_step(X, D); });
  std::vector<int> labels = seg.labels();
  const int moving = labels[m.V.size() - 1], still = labels[0];
  REQUIRE(seg.clusters()[moving].motions.size() == 2);
  trade_labels(labels, moving, still);
  seg.adopt_labels(labels);
  seg.trade_kinds(moving, still, "still side");
  CHECK(seg.clusters()[still].kind == ClusterKind::rigid);
  CHECK(seg.clusters()[moving].kind == ClusterKind::static_);
  CHECK(seg.clusters()[still].motions.size() == 2);
  CHECK(seg.clusters()[moving].motions.empty());
  CHECK(seg.clusters()[moving].first_frame == 3);
  REQUIRE(seg.kind_changes().size() == 2);
  CHECK(seg.kind_changes()[0].cluster == still);
  CHECK(std::string(seg.kind_changes()[1].read) == "still side");
  seg.begin_refit();
  steps([&](const auto& X, const auto& D) { seg.refit_step(X, D); });
  const auto& motions = seg.clusters()[still].motions;
  REQUIRE(motions.size() == 2);
  CHECK(motions[0].frame == 3);
  CHECK(seg.clusters()[moving].motions.empty());
}
