// Segmenter: the on-the-fly segmentation of a sequence (paper 4.2-4.5).
//
// Construction  frame0: frame 0 (V, F); its connectivity defines neighbourhoods and the
//               clusters are sets of its vertices, connected on it.
//               p: resolved parameters (input units).
// add_step(X, D)  step i (pair (i, i+1)): X[a] the position at frame i of frame-0 vertex
//               a (the vertex it is tracked to), D[a] that vertex's displacement, so
//               that X[a] + D[a] is its position at frame i+1. Both are #V(frame 0)
//               long. Step 0 computes the initial segmentation; every later step
//               checks each cluster and decomposes those that no longer hold.
// Results       labels(): the cluster id of every frame-0 vertex after the last step;
//               clusters(): every cluster ever created, by id (ClusterRecord), with
//               size 0 for one made and merged away at the same step;
//               events(): creations and kind changes, in step order;
//               reconstruction_rmse(): frame 0 re-posed step by step by the motion of
//               each vertex's cluster, RMS distance to X + D over all steps: the clusters
//               of each step as it was taken, or, after a refit (begin_refit, refit_step),
//               the final clusters' refitted motions.
// Per-vertex data are property maps of mesh(): "v:tracked" (Point3), "v:displacement"
// (Vector3), "v:cluster" (int), "v:reposed" (Point3). Memory holds frame 0 and one step.
#pragma once
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "meshseq/mesh.h"
#include "meshseq/segmentation/adjacency.h"
#include "meshseq/segmentation/cluster_merging.h"
#include "meshseq/segmentation/params.h"
#include "meshseq/segmentation/part_split.h"
#include "meshseq/segmentation/sequence_static.h"
#include "meshseq/segmentation/sequence_dates.h"
#include "meshseq/segmentation/sequence_kinds.h"
#include "meshseq/segmentation/sequence_merge.h"

namespace meshseq {

struct StepMotion {
  int frame;         // the step i: motion from frame i to frame i+1
  ClusterKind kind;  // what the cluster did over that step
  Motion motion;     // in input coordinates
};

// What happened at a step: a cluster was created (split from `parent`, or at step 0 by
// the initial segmentation), or a whole cluster changed its kind of motion.
struct Event {
  enum class Type { created, kind_change } type;
  int frame;
  int cluster;
  int parent;         // created: the cluster it split from (-1 at step 0)
  ClusterKind kind;   // the kind it has from this step on
  ClusterKind before; // kind_change: the kind it had
};

struct ClusterRecord {
  int id = -1;
  ClusterKind kind = ClusterKind::rigid;  // at its last step
  int first_frame = 0;  // the step whose motion created it
  int last_frame = 0;   // the last step it existed at
  int parent = -1;      // -1 for none
  std::size_t size = 0; // vertices, at its last step
  bool alive = true;    // part of the final segmentation
  std::vector<StepMotion> motions;  // one a step while rigid or stretched
};

class Segmenter {
 public:
  Segmenter(const TriangleMesh& frame0, const Params& p);
  void add_step(const std::vector<Eigen::Vector3d>& X, const std::vector<Eigen::Vector3d>& D);

  int steps() const { return step_; }
  // Replace the final labels (after SequenceRelaxation): cluster sizes follow; a cluster left
  // with no vertex is no longer final.
  void adopt_labels(const std::vector<int>& labels);
  // Take a whole-sequence split (PartSplit) with the labels it left: the piece gets a record
  // (its parent's kind, created at s.first_frame, which may precede the parent's own record:
  // the steps did not see it) and a creation event. Then refit the motions.
  void apply_split(const std::vector<int>& labels, const Split& s);
  // The last split applied was undone (a side of it holds no vertex now): its report says so.
  void mark_split_undone();
  // Take a moving piece of a static cluster or a rigid root (SequenceStatic) with the labels that give it
  // p.piece, the next record id: a rigid record created at p.first_frame, and its creation
  // event (SequenceKinds may then find it stretched).
  void apply_moving_piece(const std::vector<int>& labels, const MovingPiece& p);
  // Take kinds decided over the sequence (SequenceKinds): the cluster's record, its creation
  // event and its recorded rigid steps take the new kind.
  void apply_kinds(const std::vector<KindChange>& k);
  // Two clusters that traded vertices (SequenceDates::still_roots) trade kinds and recorded
  // motions too, and their creation events the kinds; recorded as two kind changes (b's, then
  // a's) read as `read`.
  void trade_kinds(int a, int b, const char* read);
  // Take whole-sequence merges (SequenceMerge) with the labels they left.
  void apply_merges(const std::vector<int>& labels, const std::vector<Merge>& m);
  // Take whole-sequence stretch merges (SequenceStretchMerge) with the labels they left and
  // the clusters they made stretched.
  void apply_stretch_merges(const std::vector<int>& labels, const std::vector<Merge>& m,
                            const std::vector<KindChange>& k);
  // Take first steps decided over the sequence (SequenceDates): the record and its creation
  // event move to the earlier step, and the steps gained move by the cluster's kind (the refit
  // fits them). A later step (SequenceDates::ends) needs the neighbour it moved with until then,
  // which becomes its parent (not one that descends from it); the steps before it are dropped
  // from its record (the refit poses them by the parent's kind).
  void apply_dates(const std::vector<DateChange>& d);
  // Take the final boundaries on the surfaces (SurfaceRelaxation) with the slices it gave away
  // whole (each recorded as a merge into the cluster that took most of it).
  void adopt_surface_labels(const std::vector<int>& labels, const std::vector<Merge>& dissolved);
  // Whether cluster id is `ancestor` or descends from it (by the parents recorded).
  bool descends(int id, int ancestor) const;
  // Refit the recorded per-step motions of the final clusters to their final vertices, at
  // every step they moved (before a cluster's first step, by its parent's kind then), and
  // re-pose frame 0 with them: call begin_refit(), then refit_step(X, D) for every step in
  // order, as add_step was called.
  void begin_refit();
  void refit_step(const std::vector<Eigen::Vector3d>& X, const std::vector<Eigen::Vector3d>& D);
  std::vector<int> labels() const;
  const std::vector<ClusterRecord>& clusters() const { return records_; }
  const std::vector<Event>& events() const { return events_; }
  const std::vector<Split>& splits() const { return splits_; }
  const std::vector<MovingPiece>& moving_pieces() const { return moving_pieces_; }
  const std::vector<Merge>& merges() const { return merges_; }
  const std::vector<Merge>& stretch_merges() const { return stretch_merges_; }
  const std::vector<Merge>& dissolved() const { return dissolved_; }
  const std::vector<KindChange>& kind_changes() const { return kind_changes_; }
  const std::vector<DateChange>& date_changes() const { return date_changes_; }
  double reconstruction_rmse() const;
  const Params& params() const { return p_; }
  const Mesh& mesh() const { return mesh_; }
  const Adjacency& adjacency() const { return adj_; }

 private:
  struct Live {
    int id;
    ClusterKind kind;
    std::vector<int> members;
    Motion motion;  // at the latest step, centred coordinates
  };
  bool holds(const Live& c, const StepPoints& P, Motion* rigid_fit = nullptr) const;
  std::vector<int> moving_region(const Live& c, const Motion& m, const StepPoints& P) const;
  bool whole_kind(const Live& c, const StepPoints& P, ClusterKind& kind) const;
  int new_record(ClusterKind kind, int parent, std::size_t size);
  void add_sequence_record(int id, ClusterKind kind, int parent, int first_frame);
  void end_record(int id);
  void refine(const StepPoints& P, std::vector<char>& touched);
  void merge_small(const StepPoints& P, std::vector<char>& touched);
  bool relax(const StepPoints& P, std::vector<char>& touched);
  void repose(const std::vector<int>& members, const Motion& m, const Points& Y);
  ClusterKind kind_at(int id, int step) const;
  std::vector<std::vector<int>> neighbour_slots(const std::vector<int>& slot_of) const;

  Params p_;
  Mesh mesh_;
  Adjacency adj_;
  Eigen::Vector3d centre_;
  Mesh::Property_map<VertexIndex, Point3> tracked_;
  Mesh::Property_map<VertexIndex, Vector3> displacement_;
  Mesh::Property_map<VertexIndex, int> cluster_;
  Mesh::Property_map<VertexIndex, Point3> reposed_;
  std::vector<Live> live_;
  std::vector<ClusterRecord> records_;
  std::vector<Event> events_;
  std::vector<Split> splits_;
  std::vector<MovingPiece> moving_pieces_;
  std::vector<Merge> merges_;
  std::vector<Merge> stretch_merges_;
  std::vector<Merge> dissolved_;
  std::vector<KindChange> kind_changes_;
  std::vector<DateChange> date_changes_;
  int step_ = 0;
  int refit_ = -1;  // the next step refit_step expects; -1 outside a refit
  std::map<int, std::map<int, ClusterKind>> old_kinds_;  // per final cluster, step -> kind, while refitting
  double sse_ = 0.0;
  double sse_count_ = 0.0;
};

}  // namespace meshseq
