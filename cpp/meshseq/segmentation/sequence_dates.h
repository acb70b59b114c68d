// SequenceDates: after the whole-sequence stage, a cluster whose own motion had already parted
// from its parent's before the step that cut it off is dated from the step where it parted.
//
// A step cuts a region off its cluster once the cluster's model leaves it more than t_transf
// off. A motion that parts slowly from its neighbour's, or one the cluster's model absorbs (the
// generated tube's stretched part and the part it pushes, one stretch within t_transf for two
// steps), is cut steps after it began. Over those steps the region's own motion and its
// parent's already differ by more than the registration error can make: for a final cluster c
// whose parent p is final, with W_c,j and W_p,j their motions at step j (each fitted to its
// final vertices by its kind's model),
//
//     r_j = RMS over the vertices v of c of |W_c,j(x_v) - W_p,j(x_v)|  /  (error x sqrt 2)
//
// (x_v the position at frame j; the bound of one step in SequenceMerge: each fit takes up at
// most the error of its own vertices). Going back from the step before c's first step, as long
// as r_j > limit and j is not before p's first step, c is dated j. A pause of at most
// pause_steps steps with r_j within the limit is passed over: a part that swings back and
// forth (a leg in a gallop) stops for a moment at each end of its swing, relative to its
// neighbour as well, and that zero of the relative motion falls inside one step or on the
// frame between two, leaving one or two steps of small motion (kPauseSteps = 2; three steps
// alike end it). Only where the error is independent from vertex to vertex (a dynamic mesh:
// a fit averages it away, and r_j stays far under the limit before a motion begins): a
// registered sequence's error is smooth, one step of it can pass the bound over a small
// cluster, and beyond a pause such steps date a part too early (pause_steps = 0 there).
// Registered (compose_back): a part pushed slowly before its cut parts by less than the bound at
// every step. Against its parent (or every bordering cluster, as above: from the latest of their
// windows), c is then dated from the s whose window s .. to-1 (the two motions composed from
// frame s to frame `to`) parts most, when that passes limit x error x
// sqrt(2 (to - s)) and c's own model leaves it within the step error over the window (mean
// squared residual a vertex at most error^2): a pushed part moves as one, while the matching's
// smooth field drags a leg along with its swinging neighbour and deforms it (two dragged gallop
// legs read 19 and 41 x error^2 over their windows, the tubes' pushed parts 0.21-0.32;
// docs/method.md).
// Parents come before their children (a child's id is larger), so a parent dated earlier lets
// its child go further back.
// Only against a parent that borders the child: a parent's model carried to vertices beyond
// its neighbours is an extrapolation (a stretch's grows with the distance), and the region
// around such a child is another cluster (a part cut from the stretched part's cluster
// together with the part between them would be dated by the stretch it never followed). A
// child whose parent does not border it, or is not final (the steps re-cut a cluster that
// bends, as a skinned leg does, and replace it: the dynamic horse's final clusters were cut
// at steps 22-46 from clusters the steps had replaced, though every part gallops from step
// 0), is dated against the final clusters that border it instead: back as long as its
// motion parts from every one of them (r_j the smallest over them), down to step 0. So is a
// child that lies between its parent and the rest of the body (chain_side below: the parent
// borders only it), unless the two trade: a neck cut from the cluster of a head that nodded
// before the neck moved would be dated from the head's first nod.
//
// Construction  adj (frame-0 adjacency), labels (final cluster of every frame-0 vertex),
//               kind_of, first_of, parent_of (cluster id -> kind, first step, parent id or
//               -1), error (input units, > 0), limit, pause_steps, compose_back (see above).
// add_step(X, D)  one step, in order: X[a] the position at frame i of frame-0 vertex a, X + D
//               at frame i+1; keeps every cluster's fit sums of the step (no positions).
// still_roots() before dates(): a still cluster (final kind static) cut at step j >= 1 from
//               the cluster of frame 0 (no parent), which moves, where the two moved alike (r
//               within the limit) at every step before they parted (j, or the first of the steps
//               just before j at which r was already over the limit; not when that walk reaches
//               step 0): at frame 0 nothing moves, and the still
//               side is the one that went on as it was; the side that changed is the moving one.
//               The two trade vertices and kinds (the root is then the still part, from step 0;
//               the moving side carries the cut's step and is dated as any child). Returns the
//               trades, {cluster, root} (the cluster now moving, the root still), by id. A
//               still cluster cut so from a root that is not final (its vertices all went to
//               the clusters cut from it) is what is left of it: it is dated from step 0
//               (reported by dates()).
// dates()       the changes, by cluster id: {cluster, from, to, ratio, traded}, ratio the
//               smallest r_j over the steps to .. from-1 (and over the neighbours).
// ends()        after dates(): the end of a chain (a moving cluster that borders exactly one
//               final cluster q) that moved with q for a while after its first step is dated
//               from where it parted from q. The steps can leave frame 0's id, or a piece the
//               noise cut off early, on the far part of a limb, which then moves with its
//               neighbour until its own joint starts to work (a 40-frame registered tube: part
//               3 dated 0 or 4, its joint turns from step 24). Dating goes back only; this
//               goes forward. With c's and q's motions composed from c's first step f to frame
//               k + 1, a real joint's parting adds up linearly, the errors' only as a random
//               walk (SequenceMerge's bound): the first k at which the composed difference
//               passes limit x error x sqrt(2 (k - f + 1)) says they had parted by then, and the
//               parting starts at the s in f .. k whose window s .. k parts most (a drift that
//               began at s0 makes the ratio grow as sqrt(k - s + 1) for s >= s0 and shrink
//               before). A slow parting from f on passes the bound within a few steps and
//               keeps about f; the next step of a two-sided joint (q's own first step at or
//               after the parting) dates q, not c. The changes, {cluster, from, to (later),
//               ratio (of that window), parent = q}: q becomes its parent, whose motion it had
//               until `to`. Each is offered to take(change) as it is found, which applies it
//               and says whether it did (the caller's record of parents: not when q descends
//               from c); the ones taken are returned.
// labels()      after them: a child (dated back or not) whose first step j >= 1 follows a step
//               at which it moved with its parent trades its vertices with the parent when it,
//               not the parent, is the side that went on (the parent as it was at step j: with
//               the clusters cut from it after j, region_at; the child must border that): the
//               steps can cut the two only after the change began, and keep the cluster's id on
//               the side that changed. Which
//               side went on is read first from the chain of clusters: when exactly one of the
//               two borders a cluster other than the other (or is a root: the cluster of
//               frame 0 stands for the rest of the body), that one (a joint that starts to
//               work sets apart what lies beyond it; the side nearer the rest of the body
//               carries the older motion: the upper leg, not the lower, when the knee starts
//               to bend). Else from the motion: the side that goes on at step j with the rigid
//               motion the two shared at step j-1 (the side M leaves nearer, mean squared
//               residual a vertex at most half the other's, which is over the step error
//               squared). Both rigid, and the parent's first step before j; an entry with
//               from = to when it only traded.
// Memory: per step and cluster one FitSums.
#pragma once
#include <functional>
#include <map>
#include <set>
#include <utility>
#include <vector>

#include "meshseq/segmentation/adjacency.h"
#include "meshseq/segmentation/cluster_kind.h"

namespace meshseq {

struct DateChange {
  int cluster;
  int from;      // its first step as the steps made it
  int to;        // the step its motion parted from its parent's (or its neighbours')
  double ratio;  // the smallest r_j over steps to .. from-1 (> limit)
  int traded = -1;  // the parent it traded vertices with (labels()), -1 none
  int parent = -1;  // ends(): the neighbour it moved with until `to`, its parent now; -1 unchanged
};

// Steps of a pause in a relative motion that the dating passes over (see above).
constexpr int kPauseSteps = 2;

class SequenceDates {
 public:
  SequenceDates(const Adjacency& adj, std::vector<int> labels, std::map<int, ClusterKind> kind_of, std::map<int, int> first_of,
                std::map<int, int> parent_of, double error, double limit, int pause_steps, bool compose_back = false);
  void add_step(const std::vector<Eigen::Vector3d>& X, const std::vector<Eigen::Vector3d>& D);
  std::vector<std::pair<int, int>> still_roots();
  std::vector<DateChange> dates();
  std::vector<DateChange> ends(const std::function<bool(const DateChange&)>& take = [](const DateChange&) { return true; });
  const std::vector<int>& labels() const { return labels_; }

 private:
  struct Cluster {
    ClusterKind kind;
    int first;
    int parent;
    std::vector<FitSums> steps;  // per step, relative to that step's centre
  };
  double ratio(const Cluster& c, const Cluster& p, std::size_t step) const;
  // c's first step going back while it parts from every one of `against` (pauses passed over),
  // not before `lowest`; and the smallest r_j over those steps.
  std::pair<int, double> date_back(const Cluster& c, const std::vector<const Cluster*>& against, int lowest) const;
  // Whether c, not its parent p, is the side that went on at step j: by `side` (chain_side's)
  // when that decides (and then only if the two parted at step j), else by child_keeps_motion.
  bool child_goes_on(int side, const Cluster& c, const Cluster& p, std::size_t j) const;
  // Whether c, not p, goes on at step j with the rigid motion the two shared at step j - 1.
  bool child_keeps_motion(const Cluster& c, const Cluster& p, std::size_t j) const;
  // The side the chain of clusters says goes on: +1 the child (it borders a cluster other than
  // the parent, the parent none), -1 the parent (the other way round), 0 neither or both. Each
  // side is given as the clusters it was at the step (region_at, the other side's taken out); a
  // root parent (the cluster of frame 0) counts as bordering the rest.
  int chain_side(const std::set<int>& child, const std::set<int>& parent, bool parent_root) const;
  // Cluster id as it was at `step`: id and the final clusters cut from it after that step
  // (their chain of parents reaches id through clusters all cut after it).
  std::set<int> region_at(int id, int step) const;
  // Whether a cluster of `side` borders one in neither `side` nor `other`.
  bool borders_other(const std::set<int>& side, const std::set<int>& other) const;
  bool borders(int a, int b) const;
  // The clusters that border cluster id, but for those in `except`.
  std::vector<const Cluster*> bordering(int id, const std::set<int>& except) const;
  void trade(int child, int parent);
  // Where c parts from q, going on from step `from`: the first step k at which their motions
  // composed from frame `from` to frame k + 1 differ by more than limit x what k - from + 1
  // steps' errors add up to; then the step s in from .. k whose window s .. k parts most
  // (the start of the parting, not the step it had added up by), and that window's ratio.
  // {steps, 0} if they never part.
  std::pair<int, double> parting_step(const Cluster& c, const Cluster& q, int from) const;
  // The s in lowest .. end whose window s .. end (c's and q's motions composed from frame s to
  // frame end + 1) parts most, and that window's ratio; {end + 1, 0} when none parts at all.
  std::pair<int, double> parting_start(const Cluster& c, const Cluster& q, int lowest, int end) const;
  // Whether c's own model (its kind's fit at each step) leaves it within the step error over
  // steps from .. end: mean squared residual a vertex at most error^2.
  bool moved_by_own_model(const Cluster& c, int from, int end) const;
  // RMS over c's vertices at frame `from` of the difference d of two motions (on positions
  // relative to that step's centre, as centred_difference gives it), over what `steps` steps'
  // errors add up to (error x sqrt(2 steps)). ratio() is its one step.
  double difference_ratio(const Cluster& c, int from, int steps, const Motion& d) const;
  // c's fitted motion of a step, in input coordinates (what composes over the steps).
  Motion step_motion(const Cluster& c, int step) const;

  std::vector<int> labels_;
  std::set<std::pair<int, int>> adjacent_;
  std::map<int, Cluster> clusters_;
  std::vector<Eigen::Vector3d> centres_;  // per step: the centre its sums are relative to
  double error_;
  double limit_;
  int pause_steps_;
  bool compose_back_;
  std::set<int> root_ids_;                // the clusters without a parent, final or not
  std::vector<DateChange> still_dates_;  // still_roots()' dates, which dates() reports
};

}  // namespace meshseq
