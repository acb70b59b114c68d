// PartSplit: a part the whole sequence asks for and the steps did not see. Two shapes of new
// part are searched: a piece cut from one cluster (a split), and a piece cut between two
// adjacent clusters of one kind, from both (a neck between a head and a body, whose halves the
// steps gave to either side). The candidate that gains most is made, when its piece's motion
// since frame 0 differs from every side it was cut from by more than t_transf at some frame
// (RMS over the piece, or over the smaller side of a split, whose own fit is determined there
// even when it is thin: the per-step rule, over the sequence) and
// its gain is larger than what the cheapest merge of two adjacent moving clusters of one kind
// would lose: the new boundary must weigh more than the weakest one the steps drew. When the
// noise of the positions is known (noise_per_pair > 0: the squared residual one point pair keeps
// under the noise alone), a candidate also pays whatever the other boundaries weigh if it turns
// clusters that are not rigid up to the noise into sides that are: their error above
// kNoiseMargin x the noise's and its sides' within it (the noise's error, summed over tens of
// thousands of points and frames, is within a few % of its mean; the rest of the margin is for
// the boundary vertices the passes have not placed yet). Such a piece is the core of a part
// that moves rigidly up to the noise: the vertices that either side explains as well go to the
// other side (reassign), so the part is larger than its core. When a boundary relaxation
// follows (sized_by_relaxation), it places the piece's boundary over the sequence and dissolves
// the piece if it still has fewer than min_size vertices: the min_cluster rule is applied to the
// part, not to its core. Such a piece must differ from its sides by more than the noise leaves
// one point (sqrt(noise_per_pair)), not by t_transf: t_transf is a step's tolerance, and the
// noise rule has already found the sides rigid up to the noise and their union not. Boundaries
// such pieces drew are left out of the yardstick (leave_out_of_yardstick): the noise paid for
// them, and a neck that moves nearly with the head would otherwise price every later split
// against the little that neck and head differ by.
//
// Gain and loss are in the reconstruction figure itself: the sum over frames 1 .. N-1 and
// vertices of |M_c(f)(x0) - x_f|^2, with M_c(f) the motion of c's kind (identity, rigid or
// uniaxial stretch) fitted to cluster c from frame 0 to frame f. The per-step segmentation
// cuts where a step's motion changes; a part that bends a little at every step (a skinned
// leg) stays within T_transf at each step and drifts far from its cluster over the sequence.
// On a sequence whose parts are rigid the split never pays: it only fits noise, while merging
// two parts that move differently costs their whole relative motion (docs/method.md).
//
// Construction  adj, labels, kind_of, X0 as SequenceRelaxation; next_id: the id the new piece
//               takes; min_size: the smallest piece or side kept (the min_cluster vertex
//               count); t_transf: the tolerance that dates the new piece (see Split::first_frame).
// A search is passes over frames 1 .. N-1 in order: add_frame(Xf) for each, then end_pass(),
// which returns true while another pass is needed. Pass 0 fits every cluster and prices every
// merge; each later pass moves the vertices of every candidate to the side whose motion
// explains them better over the sequence (k-means on motions, each side keeping its largest
// connected piece), until the sides settle or after max_passes. A split starts from a seed ball
// of min_size vertices around the vertex the cluster explains worst; a piece between two
// clusters from the band of rings around their common boundary, grown to min_size. Then
// split() is the best candidate if it pays (labels() then holds it applied).
// add_pair(A, B) instead of add_frame compares each step's motion, A -> B (a registered
// sequence, whose tracked positions drift): each pair is registered on its own, so one step's
// difference over t_transf can be that pair's error alone, while a part that moves apart does
// it at more than one step. There the piece's motion must differ by more than t_transf at two
// steps at least (kStepsApart), and first_frame is the first of them.
#pragma once
#include <map>
#include <optional>
#include <set>
#include <utility>
#include <vector>

#include "meshseq/fit/centred_points.h"
#include "meshseq/segmentation/adjacency.h"
#include "meshseq/segmentation/cluster_kind.h"

namespace meshseq {

struct Split {
  int parent = -1;       // the cluster split (for a piece between two: the one it took most from) ...
  int piece = -1;        // ... and the id of the piece cut from it
  int between = -1;      // a piece between two clusters: the other one (-1 for a split)
  bool within_noise = false;  // paid by leaving its sides rigid up to the noise, not by the yardstick
  int first_frame = 0;   // the step i after which the two pieces' motions since frame 0 first
                         // differ by more than t_transf (RMS over the smaller piece; for a split
                         // within_noise, by more than the noise leaves one point)
  double gain = 0.0;     // squared error removed by the split
  int weakest[2] = {-1, -1};  // the adjacent pair whose merge loses least ...
  double loss = 0.0;     // ... and what it loses: the yardstick the gain must pass
  bool undone = false;   // the boundary relaxation after it gave one side back to its neighbours
};

class PartSplit {
 public:
  PartSplit(const Adjacency& adj, std::vector<int> labels, std::map<int, ClusterKind> kind_of,
           const std::vector<Eigen::Vector3d>& X0, int next_id, std::size_t min_size, double t_transf,
           int max_passes = 10, double noise_per_pair = 0.0);
  static constexpr double kNoiseMargin = 1.25;
  static constexpr int kStepsApart = 2;
  void add_frame(const std::vector<Eigen::Vector3d>& Xf);
  void add_pair(const std::vector<Eigen::Vector3d>& A, const std::vector<Eigen::Vector3d>& B);
  bool end_pass();
  const std::optional<Split>& split() const { return split_; }
  // Before the first pass: whether a piece paid by the noise may have fewer than min_size
  // vertices (a relaxation follows that sizes it), and the clusters whose boundaries the
  // yardstick leaves out (pieces the noise paid for).
  void sized_by_relaxation(bool on) { sized_by_relaxation_ = on; }
  void leave_out_of_yardstick(std::set<int> ids) { unpriced_ = std::move(ids); }
  const std::vector<int>& labels() const { return labels_; }

 private:
  struct Candidate {
    std::vector<int> clusters;            // one (a split) or two (a piece between them)
    std::vector<int> members;             // of the clusters, in order
    std::vector<char> side;               // per member: 1 for the piece; 0 (and 2 between two) the rest
    std::vector<char> best;               // the sides of the lowest split_sse measured so far ...
    std::vector<double> best_diff;        // ... and their diff
    std::vector<std::vector<double>> r;   // per side, per member: squared error under its motion
    std::vector<double> diff;             // per frame: how far the piece's motion is from the others'
    std::vector<FitSums> x_sums;          // per side, the x half of its sums this pass (from frame 0)
    double split_sse = 0.0;               // the error of `best`
    bool done = false;
    int sides() const { return clusters.size() == 1 ? 2 : 3; }
  };
  void add(const CentredPoints& from, const std::vector<Eigen::Vector3d>& to);
  void add_candidate(std::vector<int> clusters, std::vector<int> members, std::vector<char> side);
  std::set<std::pair<int, int>> adjacent_moving_pairs() const;
  void start_candidates(const std::set<std::pair<int, int>>& pairs);
  bool reassign(Candidate& c);
  double gain_of(const Candidate& c, bool noise_paid = false) const;
  double upper_bound(const Candidate& c) const;
  bool rigid_within_noise(const Candidate& c) const;
  bool could_never_pay(const Candidate& c) const;
  int frames_apart() const;
  double apart_level(bool noise_paid) const;
  double noise_budget(const Candidate& c) const;
  void price_merges(const std::set<std::pair<int, int>>& pairs);
  void decide();

  Adjacency adj_;  // a copy: the search may outlive the caller's
  std::vector<int> labels_;
  std::map<int, ClusterKind> kind_of_;
  CentredPoints frame0_;  // frame-0 positions, the reference of every fit
  double extent2_ = 0.0;  // their mean squared distance from their centroid (reassign's rounding floor)
  int next_id_;
  std::size_t min_size_;
  double t_transf_;
  int max_passes_;
  double noise_per_pair_;
  std::size_t frames_ = 0;  // frames (or steps) of a pass
  int pass_ = 0;
  std::size_t frame_ = 0;
  bool steps_ = false;  // add_pair: every step's motion, not the motion since frame 0
  std::vector<std::map<int, FitSums>> sums_;  // pass 0: per frame, per cluster
  std::map<int, double> sse_;                 // pass 0: per cluster, over the sequence
  std::vector<double> residual_;              // pass 0: per vertex, under its cluster's motion
  std::vector<int> slot_;                     // per vertex: its index among its cluster's members
  std::vector<Candidate> candidates_;
  double loss_ = 0.0;                 // the cheapest merge's loss (pass 0) ...
  std::pair<int, int> merge_{-1, -1};  // ... and its pair
  std::optional<Split> split_;
  bool sized_by_relaxation_ = false;
  std::set<int> unpriced_;
};

}  // namespace meshseq
