#include "meshseq/segmentation/segmenter.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

#include "meshseq/fit/centred_points.h"
#include "meshseq/segmentation/boundary_relaxation.h"
#include "meshseq/segmentation/decompose.h"

namespace meshseq {

namespace {
Eigen::Vector3d eig(const Point3& p) { return {p.x(), p.y(), p.z()}; }
Point3 pt(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
}  // namespace

Segmenter::Segmenter(const TriangleMesh& frame0, const Params& p)
    : p_(p), mesh_(to_surface_mesh(frame0)), adj_(frame0) {
  if (frame0.V.empty()) throw std::invalid_argument("frame 0 has no vertex");
  centre_ = centroid(frame0.V);
  tracked_ = mesh_.add_property_map<VertexIndex, Point3>("v:tracked", Point3(0, 0, 0)).first;
  displacement_ = mesh_.add_property_map<VertexIndex, Vector3>("v:displacement", Vector3(0, 0, 0)).first;
  cluster_ = mesh_.add_property_map<VertexIndex, int>("v:cluster", -1).first;
  reposed_ = mesh_.add_property_map<VertexIndex, Point3>("v:reposed", Point3(0, 0, 0)).first;
  for (auto v : mesh_.vertices()) reposed_[v] = mesh_.point(v);
}

int Segmenter::new_record(ClusterKind kind, int parent, std::size_t size) {
  ClusterRecord r;
  r.id = static_cast<int>(records_.size());
  r.kind = kind;
  r.first_frame = step_;
  r.last_frame = step_;
  r.parent = parent;
  r.size = size;
  records_.push_back(r);
  return r.id;
}

// A cluster ends at this step: one that existed before lived until the previous step; one
// made at this step never lived through one and is dropped (size 0).
void Segmenter::end_record(int id) {
  ClusterRecord& r = records_[id];
  r.alive = false;
  if (r.first_frame == step_) r.size = 0;
  else r.last_frame = step_ - 1;
}

// rigid_fit, when given, receives a rigid cluster's fit at this step (moving_region's input).
bool Segmenter::holds(const Live& c, const StepPoints& P, Motion* rigid_fit) const {
  switch (c.kind) {
    case ClusterKind::static_:
      for (int v : c.members)
        if ((P.Y[v] - P.X[v]).norm() >= p_.t_static) return false;
      return true;
    case ClusterKind::stretched:
      return is_stretched(c.members, sums_of(c.members, P), P, p_, p_.error);
    case ClusterKind::rigid: {
      const Motion m = fit_rigid(sums_of(c.members, P));
      if (rigid_fit) *rigid_fit = m;
      return residual_stats(m, c.members, P.X, P.Y).error(p_.error) <= p_.t_transf;
    }
  }
  return false;
}

// A cluster that no longer holds is kept whole when one new motion explains all of it:
// every point, so the test takes the largest residual whatever the error type.
bool Segmenter::whole_kind(const Live& c, const StepPoints& P, ClusterKind& kind) const {
  bool all_still = true;
  for (int v : c.members)
    if ((P.Y[v] - P.X[v]).norm() >= p_.t_static) {
      all_still = false;
      break;
    }
  if (all_still) {
    kind = ClusterKind::static_;
    return c.kind != kind;
  }
  const FitSums S = sums_of(c.members, P);
  // A static cluster changes kind only if it moves as a whole: a few vertices over
  // t_static at its edge are split off by the decomposition instead.
  if (c.kind == ClusterKind::static_) {
    const Motion m = fit_rigid(S);
    double moved = 0.0;
    for (int v : c.members) moved += (m.apply(P.X[v]) - P.X[v]).norm();
    if (moved < p_.t_static * static_cast<double>(c.members.size())) return false;
  }
  if (c.kind != ClusterKind::rigid &&
      residual_stats(fit_rigid(S), c.members, P.X, P.Y).max <= p_.t_transf) {
    kind = ClusterKind::rigid;
    return true;
  }
  if (c.kind != ClusterKind::stretched && is_stretched(c.members, S, P, p_, ErrorType::max)) {
    kind = ClusterKind::stretched;
    return true;
  }
  return false;
}

std::vector<std::vector<int>> Segmenter::neighbour_slots(const std::vector<int>& slot_of) const {
  std::vector<std::vector<int>> nb(live_.size());
  for (std::size_t s = 0; s < live_.size(); ++s) {
    for (int v : live_[s].members)
      for (int u : adj_.neighbours(v))
        if (slot_of[u] >= 0 && slot_of[u] != static_cast<int>(s)) nb[s].push_back(slot_of[u]);
    std::sort(nb[s].begin(), nb[s].end());
    nb[s].erase(std::unique(nb[s].begin(), nb[s].end()), nb[s].end());
  }
  return nb;
}

// The members of `c` in connected regions of at least min_cluster vertices that its rigid fit
// at this step, m (holds()'s), leaves more than t_transf off: a part moving apart, which the
// average residual of a large cluster hides (E_T average). Empty for other kinds and error types.
std::vector<int> Segmenter::moving_region(const Live& c, const Motion& m, const StepPoints& P) const {
  std::vector<int> region;
  if (c.kind != ClusterKind::rigid || p_.error != ErrorType::average) return region;
  const std::size_t min_size = std::max<std::size_t>(1, p_.min_cluster_vertices(adj_.size()));
  std::vector<char> over(adj_.size(), 0);  // 1: off, not yet visited; 2: visited
  std::size_t count = 0;
  for (int v : c.members)
    if ((m.apply(P.X[v]) - P.Y[v]).norm() > p_.t_transf) {
      over[v] = 1;
      ++count;
    }
  if (count < min_size) return region;
  std::vector<int> component;
  for (int s : c.members) {
    if (over[s] != 1) continue;
    over[s] = 2;
    component.assign(1, s);
    for (std::size_t k = 0; k < component.size(); ++k)
      for (int u : adj_.neighbours(component[k]))
        if (over[u] == 1) {
          over[u] = 2;
          component.push_back(u);
        }
    if (component.size() >= min_size) region.insert(region.end(), component.begin(), component.end());
  }
  return region;
}

void Segmenter::refine(const StepPoints& P, std::vector<char>& touched) {
  std::vector<Live> next;
  const std::size_t min_size = p_.min_cluster_vertices(adj_.size());
  for (auto& c : live_) {
    Motion fit;
    if (holds(c, P, &fit)) {
      // A part moving apart inside a cluster that holds on average is cut from it: the
      // cluster keeps the rest, its id and its birth, and the part is decomposed into new
      // clusters, children of it (docs/method.md, "Parts that the average hides").
      std::vector<int> region = moving_region(c, fit, P);
      std::vector<int> rest;
      if (!region.empty()) {
        std::vector<char> in(adj_.size(), 0);
        for (int v : region) in[v] = 1;
        for (int v : c.members)
          if (!in[v]) rest.push_back(v);
      }
      if (region.empty() || rest.size() < std::max<std::size_t>(1, min_size)) {
        next.push_back(std::move(c));
        touched.push_back(0);
        continue;
      }
      const int id = c.id;
      const Motion motion = c.motion;
      std::vector<Piece> pieces = decompose(adj_, region, P, p_);
      // The side that goes on with the cluster's previous motion continues it, as in a
      // decomposition below: the rest, unless a piece of the region of the cluster's kind, not
      // under min_cluster, is explained better by that motion. The step's fit of the whole
      // cluster is a compromise, and the region it leaves off can be the part that went on
      // (a tube's two last parts, moving as one, when the last starts to turn on its own).
      int heir = -1;
      if (c.kind == ClusterKind::rigid && residual_stats(motion, rest, P.X, P.Y).error(p_.error) > p_.t_transf) {
        double best = p_.t_transf;
        for (std::size_t k = 0; k < pieces.size(); ++k) {
          if (pieces[k].kind != c.kind || pieces[k].members.size() < min_size) continue;
          const double r = residual_stats(motion, pieces[k].members, P.X, P.Y).error(p_.error);
          if (r <= best) {
            best = r;
            heir = static_cast<int>(k);
          }
        }
      }
      if (heir >= 0) std::swap(rest, pieces[heir].members);
      c.members = std::move(rest);
      next.push_back(std::move(c));
      touched.push_back(1);
      for (auto& piece : pieces) {
        const int child = new_record(piece.kind, id, piece.members.size());
        next.push_back(Live{child, piece.kind, std::move(piece.members), motion});
        touched.push_back(1);
      }
      continue;
    }
    ClusterKind kind;
    if (whole_kind(c, P, kind)) {  // kept whole, its new kind recorded (paper 4.5)
      events_.push_back(Event{Event::Type::kind_change, step_, c.id, -1, kind, c.kind});
      c.kind = kind;
      next.push_back(std::move(c));
      touched.push_back(0);
      continue;
    }
    std::vector<Piece> pieces = decompose(adj_, c.members, P, p_);
    // One piece continues the cluster and keeps its id (paper Fig. 3): by preference a
    // piece not too small to stand (min_cluster), of the cluster's kind, that its previous
    // motion still explains within t_transf (of a rigid cluster, the one it explains best:
    // when a change of motion begins, both sides can be within t_transf); then, of the others
    // of its kind, the one its previous motion explains best (for a rigid cluster: E_T under
    // it; matching error can push every piece over t_transf, and the piece whose motion went
    // on is still the closest); then the largest (its kind change recorded).
    // How far the previous motion leaves a piece: E_T, but the mean residual where E_T is the
    // spread (difference), which reads a piece the motion leaves off by a uniform offset (a part
    // carried along, or moved apart by a translation) as explained.
    const ErrorType off = p_.error == ErrorType::difference ? ErrorType::average : p_.error;
    int keep = -1, keep_rank = -1;
    double keep_score = 0.0;
    for (std::size_t k = 0; k < pieces.size(); ++k) {
      const bool same = pieces[k].kind == c.kind;
      const double residual = same && c.kind == ClusterKind::rigid
                                  ? residual_stats(c.motion, pieces[k].members, P.X, P.Y).error(off)
                                  : 0.0;
      const bool explained = same && residual <= p_.t_transf;
      const int rank = (pieces[k].members.size() >= min_size ? 4 : 0) + (explained ? 2 : same ? 1 : 0);
      // Within a rank: for a rigid cluster the piece of its kind that its previous motion
      // explains best, else the largest.
      const double score = same && c.kind == ClusterKind::rigid ? -residual
                                                                 : static_cast<double>(pieces[k].members.size());
      if (rank > keep_rank || (rank == keep_rank && score > keep_score)) {
        keep = static_cast<int>(k);
        keep_rank = rank;
        keep_score = score;
      }
    }
    if (keep >= 0 && pieces[keep].kind != c.kind)
      events_.push_back(Event{Event::Type::kind_change, step_, c.id, -1, pieces[keep].kind, c.kind});
    if (keep < 0) end_record(c.id);
    for (std::size_t k = 0; k < pieces.size(); ++k) {
      const int id = static_cast<int>(k) == keep ? c.id : new_record(pieces[k].kind, c.id, pieces[k].members.size());
      next.push_back(Live{id, pieces[k].kind, std::move(pieces[k].members), c.motion});
      touched.push_back(1);
    }
  }
  live_ = std::move(next);
}

// Clusters under min_cluster of the vertices, made at this step, join the neighbour whose
// motion maps them best (largest residual), smallest first (paper 4.4).
void Segmenter::merge_small(const StepPoints& P, std::vector<char>& touched) {
  const std::size_t n = adj_.size();
  const std::size_t min_size = p_.min_cluster_vertices(n);
  std::vector<int> slot_of(n, -1);
  for (std::size_t s = 0; s < live_.size(); ++s)
    for (int v : live_[s].members) slot_of[v] = static_cast<int>(s);
  std::vector<FitSums> sums(live_.size());
  for (std::size_t s = 0; s < live_.size(); ++s) sums[s] = sums_of(live_[s].members, P);
  std::vector<std::vector<int>> nb = neighbour_slots(slot_of);
  std::vector<char> dead(live_.size(), 0);
  std::vector<char> alone(live_.size(), 0);  // a piece with no neighbour that no motion explains

  while (true) {
    int small = -1;
    for (std::size_t s = 0; s < live_.size(); ++s)
      if (!dead[s] && !alone[s] && touched[s] && live_[s].members.size() < min_size &&
          (small < 0 || live_[s].members.size() < live_[small].members.size()))
        small = static_cast<int>(s);
    if (small < 0) break;
    // A piece with no neighbour (a vertex in no triangle, a small separate component: an eye,
    // a button) has only its motion to go by: it may join any cluster whose motion maps it
    // within t_transf, as growing would take it; one that moves on its own stays a cluster (in
    // another one it would spoil that cluster's fit, and with it the cluster's later steps).
    std::vector<int> candidates = nb[small];
    const bool separate = candidates.empty();
    if (separate)
      for (std::size_t t = 0; t < live_.size(); ++t)
        if (!dead[t] && static_cast<int>(t) != small) candidates.push_back(static_cast<int>(t));
    if (candidates.empty()) break;
    // A piece that moves goes to a moving neighbour when it has one: a static cluster that
    // took it would fail its check at the next step.
    bool still = true;
    for (int v : live_[small].members)
      if ((P.Y[v] - P.X[v]).norm() >= p_.t_static) {
        still = false;
        break;
      }
    bool moving_neighbour = false;
    for (int t : candidates) moving_neighbour = moving_neighbour || live_[t].kind != ClusterKind::static_;
    int target = -1;
    double best = std::numeric_limits<double>::infinity();
    for (int t : candidates) {
      if (!still && moving_neighbour && live_[t].kind == ClusterKind::static_) continue;
      const Motion m = fit_motion(live_[t].kind, sums[t]);
      const double e = residual_stats(m, live_[small].members, P.X, P.Y).max;
      if (e < best) {
        best = e;
        target = t;
      }
    }
    if (separate && !(best <= p_.t_transf)) {
      alone[small] = 1;
      continue;
    }
    Live& S = live_[small];
    Live& T = live_[target];
    for (int v : S.members) slot_of[v] = target;
    T.members.insert(T.members.end(), S.members.begin(), S.members.end());
    sums[target] += sums[small];
    S.members.clear();
    dead[small] = 1;
    for (int u : nb[small]) {
      auto& un = nb[u];
      std::replace(un.begin(), un.end(), small, target);
      std::sort(un.begin(), un.end());
      un.erase(std::unique(un.begin(), un.end()), un.end());
      un.erase(std::remove(un.begin(), un.end(), u), un.end());
      if (u != target) nb[target].push_back(u);
    }
    auto& tn = nb[target];
    tn.erase(std::remove(tn.begin(), tn.end(), small), tn.end());
    std::sort(tn.begin(), tn.end());
    tn.erase(std::unique(tn.begin(), tn.end()), tn.end());
    nb[small].clear();
    end_record(S.id);
  }
  std::vector<Live> kept;
  std::vector<char> kept_touched;
  for (std::size_t s = 0; s < live_.size(); ++s)
    if (!dead[s]) {
      kept.push_back(std::move(live_[s]));
      kept_touched.push_back(touched[s]);
    }
  live_ = std::move(kept);
  touched = std::move(kept_touched);
}

void Segmenter::add_step(const std::vector<Eigen::Vector3d>& X, const std::vector<Eigen::Vector3d>& D) {
  const std::size_t n = adj_.size();
  if (X.size() != n || D.size() != n)
    throw std::invalid_argument("step " + std::to_string(step_) + ": expected " + std::to_string(n) +
                                " positions and displacements");
  Points Xc(n), Yc(n);
  for (auto v : mesh_.vertices()) {
    const std::size_t k = v.idx();
    tracked_[v] = pt(X[k]);
    displacement_[v] = Vector3(D[k].x(), D[k].y(), D[k].z());
    Xc[k] = eig(tracked_[v]) - centre_;
    Yc[k] = Xc[k] + D[k];
  }
  const StepPoints P{Xc, Yc};
  std::vector<char> touched;
  if (step_ == 0) {
    std::vector<int> all(n);
    for (std::size_t k = 0; k < n; ++k) all[k] = static_cast<int>(k);
    for (auto& pc : decompose(adj_, all, P, p_)) {
      const int id = new_record(pc.kind, -1, pc.members.size());
      live_.push_back(Live{id, pc.kind, std::move(pc.members), Motion{}});
      touched.push_back(1);
    }
  } else {
    refine(P, touched);
  }
  merge_small(P, touched);
  if (relax(P, touched)) merge_small(P, touched);

  // Records, motions and the step-by-step re-posing of frame 0.
  for (auto& c : live_) {
    ClusterRecord& r = records_[c.id];
    c.motion = fit_motion(c.kind, sums_of(c.members, P));
    r.size = c.members.size();
    r.last_frame = step_;
    r.alive = true;
    if (r.first_frame == step_)
      events_.push_back(Event{Event::Type::created, step_, c.id, r.parent, c.kind, c.kind});
    r.kind = c.kind;
    if (c.kind != ClusterKind::static_) r.motions.push_back(StepMotion{step_, c.kind, c.motion.uncentred(centre_)});
    for (int v : c.members) cluster_[VertexIndex(static_cast<Mesh::size_type>(v))] = c.id;
    repose(c.members, c.motion, Yc);
  }
  sse_count_ += static_cast<double>(n);
  ++step_;
}

// Boundaries of the clusters made or changed at this step move to the best-fitting side.
bool Segmenter::relax(const StepPoints& P, std::vector<char>& touched) {
  std::vector<char> active(live_.size(), 0);
  std::vector<ClusterKind> kinds(live_.size());
  std::vector<int> label(adj_.size(), -1);
  bool any = false;
  for (std::size_t s = 0; s < live_.size(); ++s) {
    kinds[s] = live_[s].kind;
    for (int v : live_[s].members) label[v] = static_cast<int>(s);
    active[s] = s < touched.size() ? touched[s] : 0;
    any = any || active[s];
  }
  if (!any || relax_boundaries(adj_, P, label, kinds, active, p_.t_static) == 0) return false;
  std::vector<std::size_t> before(live_.size());
  for (std::size_t s = 0; s < live_.size(); ++s) {
    before[s] = live_[s].members.size();
    live_[s].members.clear();
  }
  for (std::size_t v = 0; v < label.size(); ++v)
    if (label[v] >= 0) live_[label[v]].members.push_back(static_cast<int>(v));
  std::vector<Live> kept;
  std::vector<char> kept_touched;
  for (std::size_t s = 0; s < live_.size(); ++s) {
    Live& c = live_[s];
    if (!c.members.empty()) {
      // A cluster the relaxation shrank counts as touched: merge_small then takes it when it
      // fell below min_cluster (an untouched neighbour gives vertices to a touched one).
      const bool shrank = c.members.size() < before[s];
      kept.push_back(std::move(c));
      kept_touched.push_back(touched[s] || shrank);
    } else {
      end_record(c.id);
    }
  }
  live_ = std::move(kept);
  touched = std::move(kept_touched);
  return true;
}

void Segmenter::adopt_labels(const std::vector<int>& labels) {
  if (labels.size() != adj_.size()) throw std::invalid_argument("adopt_labels: one label per frame-0 vertex");
  std::map<int, std::vector<int>> members;
  for (std::size_t v = 0; v < labels.size(); ++v) members[labels[v]].push_back(static_cast<int>(v));
  for (auto& c : live_) {
    auto it = members.find(c.id);
    c.members = it == members.end() ? std::vector<int>{} : std::move(it->second);
    records_[c.id].size = c.members.size();
    records_[c.id].alive = !c.members.empty();
  }
  live_.erase(std::remove_if(live_.begin(), live_.end(), [](const Live& c) { return c.members.empty(); }), live_.end());
  for (auto v : mesh_.vertices()) cluster_[v] = labels[v.idx()];
}

// A cluster the whole-sequence stage made: its record (alive to the last step), a live entry
// and its creation event, kept in frame order.
void Segmenter::add_sequence_record(int id, ClusterKind kind, int parent, int first_frame) {
  ClusterRecord r;
  r.id = id;
  r.kind = kind;
  r.first_frame = first_frame;
  r.last_frame = step_ - 1;
  r.parent = parent;
  records_.push_back(r);
  live_.push_back(Live{r.id, r.kind, {}, Motion{}});
  Event e{Event::Type::created, first_frame, r.id, parent, r.kind, r.kind};
  events_.insert(std::upper_bound(events_.begin(), events_.end(), e,
                                  [](const Event& a, const Event& b) { return a.frame < b.frame; }),
                 e);
}

void Segmenter::apply_split(const std::vector<int>& labels, const Split& s) {
  if (s.piece != static_cast<int>(records_.size()) || s.parent < 0 || s.parent >= s.piece)
    throw std::invalid_argument("apply_split: the split does not follow this segmentation");
  add_sequence_record(s.piece, records_[s.parent].kind, s.parent, s.first_frame);
  splits_.push_back(s);
  adopt_labels(labels);
}

void Segmenter::mark_split_undone() {
  if (splits_.empty()) throw std::logic_error("mark_split_undone: no split applied");
  splits_.back().undone = true;
}

void Segmenter::apply_moving_piece(const std::vector<int>& labels, const MovingPiece& p) {
  if (p.piece != static_cast<int>(records_.size()) || p.parent < 0 || p.parent >= p.piece ||
      (records_[p.parent].kind != ClusterKind::static_ && records_[p.parent].kind != ClusterKind::rigid))
    throw std::invalid_argument("apply_moving_piece: the piece does not follow this segmentation");
  add_sequence_record(p.piece, ClusterKind::rigid, p.parent, p.first_frame);
  moving_pieces_.push_back(p);
  adopt_labels(labels);
}

void Segmenter::apply_kinds(const std::vector<KindChange>& k) {
  for (const auto& c : k) {
    if (c.cluster < 0 || c.cluster >= static_cast<int>(records_.size()))
      throw std::invalid_argument("apply_kinds: no such cluster");
    ClusterRecord& r = records_[c.cluster];
    const ClusterKind from = r.kind;
    r.kind = c.to;
    for (auto& l : live_)
      if (l.id == c.cluster) l.kind = c.to;
    for (auto& m : r.motions)
      if (m.kind == from) m.kind = c.to;
    if (c.to == ClusterKind::static_) r.motions.clear();  // a static cluster records no motion
    for (auto& e : events_)
      if (e.cluster == c.cluster && e.type == Event::Type::created && e.kind == from) e.kind = c.to;
    kind_changes_.push_back(c);
  }
}

void Segmenter::trade_kinds(int a, int b, const char* read) {
  const int n = static_cast<int>(records_.size());
  if (a < 0 || a >= n || b < 0 || b >= n || a == b) throw std::invalid_argument("trade_kinds: no such pair of clusters");
  ClusterRecord& A = records_[a];
  ClusterRecord& B = records_[b];
  std::swap(A.kind, B.kind);
  std::swap(A.motions, B.motions);
  for (auto& l : live_) {
    if (l.id == a) l.kind = A.kind;
    else if (l.id == b) l.kind = B.kind;
  }
  for (auto& e : events_) {
    if (e.type != Event::Type::created) continue;
    if (e.cluster == a) e.kind = A.kind;
    else if (e.cluster == b) e.kind = B.kind;
  }
  kind_changes_.push_back(KindChange{b, B.kind, 0.0, read});
  kind_changes_.push_back(KindChange{a, A.kind, 0.0, read});
}

void Segmenter::apply_merges(const std::vector<int>& labels, const std::vector<Merge>& m) {
  merges_.insert(merges_.end(), m.begin(), m.end());
  adopt_labels(labels);
}

void Segmenter::apply_stretch_merges(const std::vector<int>& labels, const std::vector<Merge>& m,
                                     const std::vector<KindChange>& k) {
  stretch_merges_.insert(stretch_merges_.end(), m.begin(), m.end());
  adopt_labels(labels);
  apply_kinds(k);
}

void Segmenter::apply_dates(const std::vector<DateChange>& d) {
  for (const auto& c : d) {
    if (c.cluster < 0 || c.cluster >= static_cast<int>(records_.size()) || c.to < 0 || (c.to > c.from && c.parent < 0))
      throw std::invalid_argument("apply_dates: no such cluster, or a later step without the neighbour it moved with");
    if (c.parent >= static_cast<int>(records_.size()) || (c.parent >= 0 && descends(c.parent, c.cluster)))
      throw std::invalid_argument("apply_dates: the new parent is no cluster, or descends from the cluster");
    ClusterRecord& r = records_[c.cluster];
    if (c.to > c.from) {  // later: until then it moved with its neighbour, now its parent
      r.parent = c.parent;
      r.motions.erase(std::remove_if(r.motions.begin(), r.motions.end(), [&](const StepMotion& m) { return m.frame < c.to; }),
                      r.motions.end());
    } else if (r.kind != ClusterKind::static_ && !r.motions.empty()) {
      // A piece the whole-sequence stage cut records no steps of its own (the refit takes its
      // parent's kinds at every step, kind_at): it gains none here either.
      std::vector<StepMotion> gained;
      for (int f = c.to; f < r.first_frame; ++f) gained.push_back(StepMotion{f, r.kind, Motion{}});
      r.motions.insert(r.motions.begin(), gained.begin(), gained.end());
    }
    r.first_frame = c.to;
    for (auto& e : events_)
      if (e.cluster == c.cluster && e.type == Event::Type::created) e.frame = c.to;
    date_changes_.push_back(c);
  }
  std::stable_sort(events_.begin(), events_.end(), [](const Event& a, const Event& b) { return a.frame < b.frame; });
}

void Segmenter::adopt_surface_labels(const std::vector<int>& labels, const std::vector<Merge>& dissolved) {
  adopt_labels(labels);
  dissolved_.insert(dissolved_.end(), dissolved.begin(), dissolved.end());
}

void Segmenter::begin_refit() {
  old_kinds_.clear();
  for (const auto& c : live_) {
    auto& kinds = old_kinds_[c.id];
    for (const auto& m : records_[c.id].motions) kinds[m.frame] = m.kind;
    records_[c.id].motions.clear();
  }
  // The re-posing starts again from frame 0, now with the final clusters' motions.
  for (auto v : mesh_.vertices()) reposed_[v] = mesh_.point(v);
  sse_ = 0.0;
  sse_count_ = 0.0;
  refit_ = 0;
}

void Segmenter::refit_step(const std::vector<Eigen::Vector3d>& X, const std::vector<Eigen::Vector3d>& D) {
  if (refit_ < 0 || refit_ >= step_) throw std::logic_error("refit_step: call begin_refit, then once per step");
  if (X.size() != adj_.size() || D.size() != adj_.size()) throw std::invalid_argument("refit_step: one point per frame-0 vertex");
  Points Xc(X.size()), Yc(X.size());
  for (std::size_t v = 0; v < X.size(); ++v) {
    Xc[v] = X[v] - centre_;
    Yc[v] = Xc[v] + D[v];
  }
  const StepPoints P{Xc, Yc};
  for (auto& c : live_) {
    const ClusterKind kind = kind_at(c.id, refit_);
    const Motion m = kind == ClusterKind::static_ ? Motion{} : fit_motion(kind, sums_of(c.members, P));
    if (kind != ClusterKind::static_) records_[c.id].motions.push_back(StepMotion{refit_, kind, m.uncentred(centre_)});
    repose(c.members, m, Yc);
  }
  sse_count_ += static_cast<double>(adj_.size());
  if (++refit_ == step_) {
    refit_ = -1;
    old_kinds_.clear();
  }
}

bool Segmenter::descends(int id, int ancestor) const {
  for (; id >= 0; id = records_[id].parent)
    if (id == ancestor) return true;
  return false;
}

// The kind a cluster moved by at a step, while refitting: from its own motions of the steps,
// static at its steps without one; before its first step, its parent's (the region it was part
// of then), static before any.
ClusterKind Segmenter::kind_at(int id, int step) const {
  for (; id >= 0; id = records_[id].parent) {
    const ClusterRecord& r = records_[id];
    if (step < r.first_frame) continue;
    const auto old = old_kinds_.find(id);
    if (old == old_kinds_.end()) {  // an ancestor: its motions as the steps recorded them
      for (const auto& m : r.motions)
        if (m.frame == step) return m.kind;
      return ClusterKind::static_;
    }
    // A moving piece the whole-sequence stage cut has no steps of its own: its parent's are its.
    if (old->second.empty() && r.kind != ClusterKind::static_) continue;
    const auto at = old->second.find(step);
    return at != old->second.end() ? at->second : ClusterKind::static_;
  }
  return ClusterKind::static_;
}

std::vector<int> Segmenter::labels() const {
  std::vector<int> out(adj_.size(), -1);
  for (auto v : mesh_.vertices()) out[v.idx()] = cluster_[v];
  return out;
}

// Frame 0 re-posed by one more step: every member moved by m, and its distance to Y counted.
void Segmenter::repose(const std::vector<int>& members, const Motion& m, const Points& Y) {
  for (int v : members) {
    const VertexIndex vi(static_cast<Mesh::size_type>(v));
    const Eigen::Vector3d z = m.apply(eig(reposed_[vi]) - centre_);
    reposed_[vi] = pt(z + centre_);
    sse_ += (z - Y[v]).squaredNorm();
  }
}

double Segmenter::reconstruction_rmse() const { return sse_count_ > 0 ? std::sqrt(sse_ / sse_count_) : 0.0; }

}  // namespace meshseq
