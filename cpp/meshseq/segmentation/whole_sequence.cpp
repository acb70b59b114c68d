#include "meshseq/segmentation/whole_sequence.h"

#include <algorithm>
#include <map>
#include <optional>
#include <set>

#include "meshseq/fit/horn.h"
#include "meshseq/segmentation/sequence_dates.h"
#include "meshseq/segmentation/sequence_kinds.h"
#include "meshseq/segmentation/surface_kinds.h"
#include "meshseq/segmentation/surface_relaxation.h"
#include "meshseq/segmentation/sequence_merge.h"
#include "meshseq/segmentation/sequence_relaxation.h"
#include "meshseq/segmentation/sequence_static.h"
#include "meshseq/segmentation/sequence_stretch_merge.h"
#include "meshseq/segmentation/surface_stretch_merge.h"

namespace meshseq {

namespace {
std::map<int, ClusterKind> kinds_of(const Segmenter& seg) {
  std::map<int, ClusterKind> k;
  for (const auto& r : seg.clusters()) k[r.id] = r.kind;
  return k;
}
std::map<int, int> first_frames_of(const Segmenter& seg) {
  std::map<int, int> f;
  for (const auto& r : seg.clusters()) f[r.id] = r.first_frame;
  return f;
}
std::map<int, int> parents_of(const Segmenter& seg) {
  std::map<int, int> f;
  for (const auto& r : seg.clusters()) f[r.id] = r.parent;
  return f;
}
// Parents as SequenceDates judges a child against them: a parent merged over the sequence
// stands for the cluster it was merged into, which holds its vertices now.
std::map<int, int> merged_parents_of(const Segmenter& seg) {
  std::map<int, int> into;
  for (const auto& m : seg.merges()) into[m.cluster] = m.into;
  for (const auto& m : seg.stretch_merges()) into[m.cluster] = m.into;
  std::map<int, int> f = parents_of(seg);
  for (auto& [id, parent] : f)
    for (auto it = into.find(parent); parent >= 0 && it != into.end(); it = into.find(parent)) parent = it->second;
  return f;
}
// Which side of a split goes on with the motion its two sides shared before they parted: the
// one that the rigid motion of both, at the step before the split's first, leaves nearer at
// that first step (mean squared residual a vertex, at most half the other's). True when it is
// the piece. For a piece cut between two clusters, its sides are the piece and the rest of the
// cluster it took most from (Split::parent). A split parted from step 0 keeps the search's
// sides.
bool piece_goes_on(const std::vector<int>& labels, const Split& s, const StepsPass& steps) {
  const int k = s.first_frame;
  if (k <= 0) return false;
  FitSums both, piece, rest;
  Eigen::Vector3d c_before = Eigen::Vector3d::Zero(), c_at = Eigen::Vector3d::Zero();
  int step = 0;
  steps([&](const std::vector<Eigen::Vector3d>& X, const std::vector<Eigen::Vector3d>& D) {
    if (step == k - 1 || step == k) {
      Eigen::Vector3d c;
      auto S = step_sums_by_label(labels, X, D, c);
      if (step == k - 1) {
        both = S[s.piece] + S[s.parent];
        c_before = c;
      } else {
        piece = S[s.piece];
        rest = S[s.parent];
        c_at = c;
      }
    }
    ++step;
  });
  if (!(both.n > 0.0) || !(piece.n > 0.0) || !(rest.n > 0.0)) return false;
  const auto [to_piece, to_rest] = shared_motion_residuals(both, c_before, piece, rest, c_at);
  return to_piece < 0.5 * to_rest;  // clearly nearer: not a tie
}
}  // namespace

std::vector<Split> finish_over_sequence(Segmenter& seg, const std::vector<Eigen::Vector3d>& X0,
                                       const PositionsPass& positions, const StepsPass& steps,
                                       const PassProgress& progress, bool registered, double point_noise,
                                       const SurfacesPass& surfaces) {
  const Params& p = seg.params();
  int passes = 0;
  auto tick = [&](const char* stage) {
    if (progress) progress(stage, ++passes);
  };
  const std::size_t min_size = p.min_cluster_vertices(X0.size());
  // One pass of the motions the relaxation and the split search judge by: for a registered
  // sequence every step's pair of positions (X, X + D), its tracked positions since frame 0
  // drifting; for a dynamic mesh the positions at frames 1 .. N-1.
  auto motions_pass = [&](auto& judge) {
    if (!registered) {
      positions([&](const std::vector<Eigen::Vector3d>& X) { judge.add_frame(X); });
      return;
    }
    steps([&](const std::vector<Eigen::Vector3d>& X, const std::vector<Eigen::Vector3d>& D) {
      std::vector<Eigen::Vector3d> Y(X.size());
      for (std::size_t v = 0; v < X.size(); ++v) Y[v] = X[v] + D[v];
      judge.add_pair(X, Y);
    });
  };
  auto relax = [&] {
    if (p.relax_rounds <= 0) return;
    SequenceRelaxation r(seg.adjacency(), seg.labels(), kinds_of(seg), X0, 3, min_size);
    std::size_t moved = 0;
    for (int round = 0; round < p.relax_rounds; ++round) {
      motions_pass(r);
      tick("boundaries");
      const std::size_t m = r.end_round();
      moved += m;
      if (m == 0) break;
    }
    if (moved > 0) seg.adopt_labels(r.labels());
  };
  // Slow parts inside static clusters, and inside a rigid root where the rigid tolerance is
  // the noise's (a dynamic mesh: its positions do not drift); no pass over the frames when
  // there is no cluster to search.
  if (!registered && p.t_static > 0.0) {
    const auto kinds = kinds_of(seg);
    std::vector<int> labels = seg.labels();
    std::set<int> roots;
    if (p.t_transf <= p.t_static)
      for (const auto& r : seg.clusters())
        if (r.parent < 0 && r.kind == ClusterKind::rigid) roots.insert(r.id);
    if (std::any_of(labels.begin(), labels.end(),
                    [&](int l) { return kinds.at(l) == ClusterKind::static_ || roots.count(l); })) {
      SequenceStatic still(seg.adjacency(), labels, kinds, X0, p.t_static, min_size, roots);
      positions([&](const std::vector<Eigen::Vector3d>& X) { still.add_frame(X); });
      tick("still");
      for (auto piece : still.pieces()) {
        piece.piece = static_cast<int>(seg.clusters().size());
        for (int v : piece.members) labels[v] = piece.piece;
        seg.apply_moving_piece(labels, piece);
      }
    }
  }
  // The kinds over the sequence on the tracked positions (SequenceKinds, with its arguments):
  // applies its changes, and says whether there were any.
  auto kinds_on_positions = [&](double t_static, const Adjacency* adj, bool still_only) {
    SequenceKinds k(seg.labels(), kinds_of(seg), X0, p.t_transf, t_static, adj, still_only);
    positions([&](const std::vector<Eigen::Vector3d>& X) { k.add_frame(X); });
    tick("kinds");
    const auto changes = k.changes();
    seg.apply_kinds(changes);
    return !changes.empty();
  };
  kinds_on_positions(p.t_static, nullptr, false);
  relax();
  // A test on the surfaces (SurfaceKinds, SurfaceStretchMerge) given the frames it asks for;
  // false when it asks for none.
  auto read_surfaces = [&](auto& test, const char* stage) {
    if (test.frames().empty()) return false;
    surfaces(test.frames(), [&](const std::vector<Eigen::Vector3d>& X, const TriangleMesh& mesh) { test.add_frame(X, mesh); });
    tick(stage);
    return true;
  };
  // SurfaceKinds of the current clusters, read on the frames' own surfaces (a registered
  // sequence), which neither flatten a stretch nor carry the tracking's error, nor drag a still
  // part along with its neighbour; still_only: the stillness test alone. Its changes; none read
  // when there is no frame to read.
  auto kinds_on_surfaces = [&](bool still_only) -> std::optional<std::vector<KindChange>> {
    SurfaceKinds k(seg.labels(), kinds_of(seg), X0, p.t_transf, seg.steps(), still_only);
    if (!read_surfaces(k, "kinds on the surfaces")) return std::nullopt;
    return k.changes();
  };
  auto merge = [&] {
    if (p.merge_limit <= 0.0 || p.t_static <= 0.0) return;
    SequenceMerge m(seg.adjacency(), seg.labels(), kinds_of(seg), first_frames_of(seg), X0, p.step_error(),
                    p.merge_limit, !registered);
    steps([&](const std::vector<Eigen::Vector3d>& X, const std::vector<Eigen::Vector3d>& D) { m.add_step(X, D); });
    tick("merges");
    std::optional<SequenceMerge> unmerged;  // to merge again (below) without another pass over the steps
    if (registered && surfaces) unmerged = m;
    auto merges = m.merge();
    // A registered sequence: when a moving cluster would merge with a still one, the moving
    // clusters are read on the frames' own surfaces (SurfaceKinds' stillness test), which carry
    // no registration error; the ones seen moving there are kept apart from the still ones (a
    // part that moves only over the last steps, whose motion composed from frame 0 is within
    // what the steps' errors could make), and the merges are made again.
    const auto kinds = kinds_of(seg);
    const auto still = [&](int id) {
      const auto k = kinds.find(id);
      return k != kinds.end() && k->second == ClusterKind::static_;
    };
    if (unmerged &&
        std::any_of(merges.begin(), merges.end(), [&](const Merge& x) { return still(x.cluster) != still(x.into); })) {
      if (const auto found_still = kinds_on_surfaces(true)) {
        std::set<int> moving;
        for (int id : seg.labels())
          if (!still(id)) moving.insert(id);
        for (const auto& c : *found_still) moving.erase(c.cluster);
        if (!moving.empty()) {
          m = *unmerged;
          m.keep_moving(std::move(moving));
          merges = m.merge();
        }
      }
    }
    if (!merges.empty()) {
      seg.apply_merges(m.labels(), merges);
      relax();
    }
  };
  merge();
  // Kinds on the frames' own surfaces, applied. still_only: only the clusters found still change.
  auto surface_kinds = [&](bool still_only) {
    if (!registered || !surfaces) return;
    const auto read = kinds_on_surfaces(still_only);
    if (!read || read->empty()) return;
    const auto& changes = *read;
    seg.apply_kinds(changes);
    relax();
    // A cluster found still joins the still clusters beside it, as after SequenceKinds.
    if (std::any_of(changes.begin(), changes.end(), [](const KindChange& c) { return c.to == ClusterKind::static_; }))
      merge();
  };
  // The still clusters first, before the stretch merges: a still part whose tracked positions
  // drift passes their tests together with the stretching part beside it (over 40 frames the
  // drift is a slow stretch of its own), and the union would be a stretched cluster.
  surface_kinds(true);
  // Adjacent clusters that one stretch fits as well as their own motions (SequenceStretchMerge):
  // the slices the steps cut a slow stretch into. Here, and again after the splits.
  auto stretch_merge = [&] {
    SequenceStretchMerge m(seg.adjacency(), seg.labels(), kinds_of(seg), first_frames_of(seg), X0);
    positions([&](const std::vector<Eigen::Vector3d>& X) { m.add_frame(X); });
    steps([&](const std::vector<Eigen::Vector3d>& X, const std::vector<Eigen::Vector3d>& D) { m.add_step(X, D); });
    tick("stretches");
    const auto merges = m.merge();
    if (!merges.empty()) {
      seg.apply_stretch_merges(m.labels(), merges, m.kinds());
      relax();
    }
  };
  stretch_merge();
  // A registered sequence's rigid clusters once more, for a stretch read on positions averaged
  // within each cluster (SequenceKinds): the tracking's own error no longer hides it. After the
  // stretch merges, so that the slices of a slow stretch are joined first, as the merges' limits
  // expect of rigid slices; no cluster is found static here (that was decided above).
  if (registered && kinds_on_positions(0.0, &seg.adjacency(), false)) relax();
  // Every kind once more after the merges, and again after the splits when one was made: a
  // split can leave a still piece of its parent as the rigid side (a galloping quadruped's upper
  // leg cut from the piece of body the steps had given it).
  surface_kinds(false);
  // A slice of a stretched part that the tracked positions left rigid beside it (next to a
  // still part, where the stretch barely moves it), judged on the surfaces.
  if (registered && surfaces) {
    SurfaceStretchMerge m(seg.adjacency(), seg.labels(), kinds_of(seg), X0, seg.steps());
    const auto merges = read_surfaces(m, "stretches on the surfaces") ? m.merge() : std::vector<Merge>{};
    if (!merges.empty()) {
      seg.apply_stretch_merges(m.labels(), merges, {});
      relax();
    }
  }

  std::vector<Split> splits;
  const auto labels0 = seg.labels();
  const std::size_t clusters = std::set<int>(labels0.begin(), labels0.end()).size();
  const std::size_t cap = p.splits < 0 ? clusters : static_cast<std::size_t>(p.splits);
  std::set<int> noise_pieces;  // the ids that hold the pieces the noise paid for
  for (std::size_t tries = 0; tries < cap; ++tries) {  // undone splits count: the bound of the search
    PartSplit search(seg.adjacency(), seg.labels(), kinds_of(seg), X0, static_cast<int>(seg.clusters().size()),
                    min_size, p.t_transf, 10, registered ? 0.0 : 6.0 * point_noise * point_noise);
    search.leave_out_of_yardstick(noise_pieces);
    search.sized_by_relaxation(p.relax_rounds > 0);
    bool more = true;
    while (more) {
      motions_pass(search);
      tick("parts");
      more = search.end_pass();
    }
    if (!search.split()) break;
    std::vector<int> labels = search.labels();
    bool traded = false;
    if (seg.clusters()[search.split()->parent].kind == ClusterKind::rigid &&
        piece_goes_on(labels, *search.split(), steps)) {
      // The piece continues the cluster: the two sides trade labels (the record of the piece,
      // dated at the split's first step, is the side whose motion changed there).
      trade_labels(labels, search.split()->piece, search.split()->parent);
      traded = true;
    }
    const std::vector<int> before = seg.labels();
    seg.apply_split(labels, *search.split());
    relax();
    // The relaxation may give a side of the split back to its neighbours. Then no split was
    // made; and when nothing else changed, the search would find the same split again (a
    // 40-frame registered tube repeated one five times, as many as it has clusters).
    const std::vector<int>& after = seg.labels();
    const auto holds = [&](int id) { return std::find(after.begin(), after.end(), id) != after.end(); };
    if (holds(search.split()->piece) && holds(search.split()->parent)) {
      splits.push_back(*search.split());
      if (splits.back().within_noise) noise_pieces.insert(traded ? splits.back().parent : splits.back().piece);
    } else {
      seg.mark_split_undone();
      if (after == before) break;
    }
  }
  if (!splits.empty()) surface_kinds(false);
  // A dynamic mesh's clusters after a split, for stillness: the parent keeps its kind on the side
  // the piece left, which may be still (a stretched cluster of a still part and the part that
  // stretches, split between the two). Stretched clusters are tested too.
  if (!splits.empty() && !registered && kinds_on_positions(p.t_static, nullptr, true)) {
    relax();
    merge();
  }
  // A split of a rigid cluster that is a slow stretch cuts it into rigid slices, as the steps do
  // (a dynamic mesh under noise: the stretch over a few steps stays within T_transf, so the
  // cluster is rigid, and the split search gains by cutting it): they are joined as a stretch.
  if (!splits.empty()) stretch_merge();
  // First steps: a cluster whose motion had parted from its parent's before the step that cut
  // it, by more than the steps' error, is dated from there (the bound and limit of the merges).
  if (p.merge_limit > 0.0 && p.t_static > 0.0) {
    SequenceDates d(seg.adjacency(), seg.labels(), kinds_of(seg), first_frames_of(seg), merged_parents_of(seg), p.step_error(),
                    p.merge_limit, registered ? 0 : kPauseSteps, registered);
    steps([&](const std::vector<Eigen::Vector3d>& X, const std::vector<Eigen::Vector3d>& D) { d.add_step(X, D); });
    tick("dates");
    // A still part cut from the moving cluster of frame 0 takes its place (the still side went
    // on as it was at frame 0); the two trade kinds and motions as they traded vertices.
    const auto still_sides = d.still_roots();
    if (!still_sides.empty()) seg.adopt_labels(d.labels());
    for (const auto& [moving, root] : still_sides) seg.trade_kinds(moving, root, "still side");
    const auto changes = d.dates();
    if (std::any_of(changes.begin(), changes.end(), [](const DateChange& c) { return c.traded >= 0; }))
      seg.adopt_labels(d.labels());
    seg.apply_dates(changes);
    // The end of a chain that moved with its one neighbour for a while after its first step is
    // dated from where the two parted; not when that neighbour descends from it (a cluster cut
    // from it, whose parent it would become in turn).
    d.ends([&](const DateChange& c) {
      if (seg.descends(c.parent, c.cluster)) return false;
      seg.apply_dates({c});
      return true;
    });
  }
  // The final boundaries where the frames' own surfaces put them (on the frames the kind test
  // reads there): the steps' relaxation judges by matched displacements, which blur across a
  // joint. After the dates, which judge the steps' motions on the boundaries the steps drew.
  if (registered && surfaces && p.relax_rounds > 0) {
    SurfaceRelaxation r(seg.adjacency(), seg.labels(), kinds_of(seg), X0, 3, min_size);
    surfaces(SurfaceKinds::spread_frames(seg.steps()),
             [&](const std::vector<Eigen::Vector3d>& X, const TriangleMesh& mesh) { r.add_frame(X, mesh); });
    tick("boundaries on the surfaces");
    if (r.end() > 0) seg.adopt_surface_labels(r.labels(), r.dissolved());
  }
  // The motions of the final clusters, and the reconstruction figure with them, even when
  // nothing changed here: the clusters of the early steps are not the final ones.
  seg.begin_refit();
  steps([&](const std::vector<Eigen::Vector3d>& X, const std::vector<Eigen::Vector3d>& D) { seg.refit_step(X, D); });
  tick("motions");
  return splits;
}

}  // namespace meshseq
