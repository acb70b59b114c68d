// finish_over_sequence: what the segmentation does with the whole sequence after its last
// step, the same for the Python module and the C++ executable.
//
// 0. SequenceStatic, a dynamic mesh only (one pass over the positions): the regions of a static
//    cluster that moved away from frame 0 by T_static, and, where T_transf = T_static, of a
//    rigid root that moved away from its rigid motion by T_static, become rigid clusters
//    (Segmenter::apply_moving_piece).
// 0b. SequenceKinds (one pass over the positions): rigid clusters whose motion since frame 0
//    never moves them by T_static become static, those a uniaxial stretch explains become
//    stretched (Segmenter::apply_kinds).
//    A registered sequence's rigid clusters get the stretch test twice more after the stretch
//    merges (2b): on positions averaged within each cluster (SequenceKinds with the adjacency),
//    then, when `surfaces` is given, on the frames' own surfaces (SurfaceKinds), which also
//    finds rigid clusters still (those then merge with the still clusters beside them, as in 2);
//    SurfaceKinds runs once more after the splits (3) when one was made.
// 1. SequenceRelaxation, p.relax_rounds rounds (one pass over the frames each): boundaries
//    move to where the motions from frame 0 to every frame put them; for a registered
//    sequence (registered = true), where the motions of every step put them (its tracked
//    positions drift from frame 0 on, each step's displacement does not).
// 2. SequenceMerge, when p.merge_limit > 0 (a registered sequence by default): adjacent
//    clusters whose motions composed over the steps differ by no more than the steps' errors
//    could make are merged (Segmenter::apply_merges), then the relaxation runs again.
// 2b. SequenceStretchMerge (one pass over the positions): adjacent clusters that one uniaxial
//    stretch since frame 0 explains as well as their own motions become one stretched cluster
//    (Segmenter::apply_stretch_merges), then the relaxation runs again.
// 3. PartSplit, at most p.splits splits (-1: while one pays, at most as many as the steps
//    made clusters): make the new part (cut from one cluster, or from between two) that gains
//    most when it gains more than the cheapest merge would lose (of its two sides, the one
//    that goes on with the motion they shared keeps the cluster: one more pass over the
//    steps); each is followed by the relaxation again.
// 3b. SequenceDates: a cluster whose motion parted from its parent's before the step that cut
//    it is dated from there.
// 3c. SurfaceRelaxation, a registered sequence with `surfaces` and p.relax_rounds > 0 (one pass
//    over the frames SurfaceKinds reads): the final boundaries move to where every cluster's
//    motion onto the frames' own surfaces puts them.
// 4. The recorded per-step motions are refitted to the final clusters, and frame 0 re-posed
//    by them (Segmenter::reconstruction_rmse).
//
// seg         a Segmenter that has taken every step; changed in place.
// X0          frame-0 positions.
// positions   positions(use) calls use(Xf) for f = 1 .. N-1 in order: the positions of the
//             frame-0 vertices (tracked, for a registered sequence); called again at each pass.
// steps       steps(use) calls use(X, D) for every step in order, as Segmenter::add_step took them.
// progress    progress(stage, pass): called after each pass (may be empty).
// registered  the steps come from a matching (see 1.).
// surfaces   surfaces(frames, use) calls use(Xf, mesh) for each f of frames (ascending, of
//             1 .. N-1), reading only those: the positions of the frame-0 vertices at f (as
//             positions gives them) and frame f's own mesh; for a registered sequence's kind
//             test on the surfaces (may be empty: not run).
// point_noise sigma per coordinate of the positions' noise (Thresholds::sigma; 0: unknown): for
//             a dynamic mesh, the split search then also makes a split that leaves its sides
//             rigid up to that noise (PartSplit, noise_per_pair = 6 sigma^2: the noise of frame
//             f and of frame 0, 3 sigma^2 each, in every fit from frame 0 to f).
// Returns the splits made. Memory: one frame at a time, plus per frame and cluster sums.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "meshseq/segmentation/part_split.h"
#include "meshseq/segmentation/segmenter.h"

namespace meshseq {

using PointsUse = std::function<void(const std::vector<Eigen::Vector3d>&)>;
using StepUse = std::function<void(const std::vector<Eigen::Vector3d>&, const std::vector<Eigen::Vector3d>&)>;
using PositionsPass = std::function<void(const PointsUse&)>;
using StepsPass = std::function<void(const StepUse&)>;
using PassProgress = std::function<void(const std::string&, int)>;
using SurfaceUse = std::function<void(const std::vector<Eigen::Vector3d>&, const TriangleMesh&)>;
using SurfacesPass = std::function<void(const std::vector<int>&, const SurfaceUse&)>;

std::vector<Split> finish_over_sequence(Segmenter& seg, const std::vector<Eigen::Vector3d>& X0,
                                       const PositionsPass& positions, const StepsPass& steps,
                                       const PassProgress& progress = {}, bool registered = false,
                                       double point_noise = 0.0, const SurfacesPass& surfaces = {});

}  // namespace meshseq
