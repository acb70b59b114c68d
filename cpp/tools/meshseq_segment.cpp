// meshseq-segment: segment a mesh sequence from mesh files, without Python.
//
//   meshseq-segment INPUT... -o OUT [--t-static F] [--t-transf F] [--absolute]
//                   [--error average|max|difference] [--neighbours N] [--min-cluster F]
//                   [--stride K] [--matching MATCHDIR] [--quiet]
//
// INPUT: mesh files in frame order, directories or glob patterns (OBJ, OFF, PLY); with
// --matching, a saved matching (meshseq match, docs/matching.md) gives the correspondence of
// a sequence whose vertices change, and INPUT defaults to its frames.txt.
// Writes OUT/segmentation.json and OUT/frames/frame_NNNN.ply (docs/output.md), all or
// nothing. --stride K segments every K-th frame (and the last): a dynamic mesh's labels hold for
// every frame; with a matching each step sums its pairs' displacements along the tracks, and
// every frame is labelled through the tracking. The document gives every step as the input
// frame it starts at. Without it the stride is derived as meshseq segment derives it
// (segmentation/stride.h; a matched sequence's on the frames' surfaces, surface_misfit.h).
// Frames are read one at a time (twice when thresholds are derived), so memory
// holds two frames whatever the sequence length. Exit 0 on success, 1 on bad input or
// output (one line on stderr naming the file), 2 on bad usage.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <algorithm>
#include <map>
#include <memory>
#include <mutex>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "meshseq/io/frame_cache.h"
#include "meshseq/io/mesh_io.h"
#include "meshseq/io/npy.h"
#include "meshseq/remapping/remap.h"
#include "meshseq/segmentation/cluster_poses.h"
#include "meshseq/io/sequence_input.h"
#include "meshseq/output/output_dir.h"
#include "meshseq/output/palette.h"
#include "meshseq/parallel.h"
#include "meshseq/report/json_report.h"
#include "meshseq/segmentation/segmenter.h"
#include "meshseq/segmentation/stride.h"
#include "meshseq/segmentation/surface_misfit.h"
#include "meshseq/segmentation/whole_sequence.h"
#include "meshseq/segmentation/thresholds.h"

using namespace meshseq;

namespace {

struct Options {
  std::vector<std::string> inputs;
  std::string out;
  std::optional<double> t_static, t_transf;
  bool absolute = false;
  std::string error;  // default: difference for a dynamic mesh, average with a matching
  std::string matching;
  int neighbours = 3;
  double min_cluster = 0.03;
  std::optional<int> relax_rounds;  // default: 2 (with a matching, over every step's motion)
  std::optional<double> merge_limit;  // default: kMergeLimit
  std::optional<int> splits;         // default: -1 (until none pays); with a matching over every step's motion
  std::optional<int> stride;         // every stride-th frame is segmented; default: derived
  bool quiet = false;
};

const char* kUsage =
    "usage: meshseq-segment INPUT... -o OUT [--t-static F] [--t-transf F] [--absolute]\n"
    "                       [--error average|max|difference] [--neighbours N] [--min-cluster F]\n"
    "                       [--relax-rounds N] [--merge-limit F] [--splits N] [--stride K]\n"
    "                       [--matching MATCHDIR] [--quiet]\n";

[[noreturn]] void usage_error(const std::string& what) {
  std::cerr << "meshseq-segment: " << what << "\n" << kUsage;
  std::exit(2);
}

double number(const std::string& flag, const std::string& v) {
  try {
    std::size_t used = 0;
    const double x = std::stod(v, &used);
    if (used != v.size() || !std::isfinite(x)) throw std::invalid_argument("");
    return x;
  } catch (const std::exception&) {
    usage_error(flag + " takes a number, not '" + v + "'");
  }
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage_error(a + " needs a value");
      return argv[++i];
    };
    if (a == "-h" || a == "--help") {
      std::cout << kUsage;
      std::exit(0);
    } else if (a == "-o" || a == "--output") {
      o.out = value();
    } else if (a == "--t-static") {
      o.t_static = number(a, value());
    } else if (a == "--t-transf") {
      o.t_transf = number(a, value());
    } else if (a == "--absolute") {
      o.absolute = true;
    } else if (a == "--error") {
      o.error = value();
    } else if (a == "--neighbours") {
      o.neighbours = static_cast<int>(number(a, value()));
    } else if (a == "--min-cluster") {
      o.min_cluster = number(a, value());
    } else if (a == "--relax-rounds") {
      o.relax_rounds = static_cast<int>(number(a, value()));
    } else if (a == "--merge-limit") {
      o.merge_limit = number(a, value());
    } else if (a == "--splits") {
      o.splits = static_cast<int>(number(a, value()));
    } else if (a == "--stride") {
      const double k = number(a, value());
      if (k < 1 || k != std::floor(k) || k > 1e9) usage_error("--stride must be a whole number >= 1");
      o.stride = static_cast<int>(k);
    } else if (a == "--matching") {
      o.matching = value();
    } else if (a == "--quiet" || a == "-q") {
      o.quiet = true;
    } else if (!a.empty() && a[0] == '-') {
      usage_error("unknown option " + a);
    } else {
      o.inputs.push_back(a);
    }
  }
  if (o.inputs.empty() && o.matching.empty()) usage_error("no INPUT given");
  if (o.out.empty()) usage_error("-o OUT is required");
  if (o.t_static && *o.t_static < 0) usage_error("--t-static must be >= 0");
  if (o.t_transf && *o.t_transf <= 0) usage_error("--t-transf must be > 0");
  if (o.neighbours < 0) usage_error("--neighbours must be >= 0");
  if (o.relax_rounds && *o.relax_rounds < 0) usage_error("--relax-rounds must be >= 0");
  if (o.splits && *o.splits < -1) usage_error("--splits must be >= -1");
  if (o.merge_limit && *o.merge_limit < 0) usage_error("--merge-limit must be >= 0");
  if (o.min_cluster < 0 || o.min_cluster >= 1) usage_error("--min-cluster must be in [0, 1)");
  if (o.error.empty()) o.error = o.matching.empty() ? "difference" : "average";
  try {
    parse_error_type(o.error);
  } catch (const std::exception& e) {
    usage_error(e.what());
  }
  return o;
}

// Frame k of a dynamic mesh, checked against frame 0.
TriangleMesh frame(FrameCache& frames, std::size_t k, const TriangleMesh& f0) {
  TriangleMesh m = frames.get(k);
  if (m.V.size() != f0.V.size())
    throw MeshError(frames.name(k) + ": has " + std::to_string(m.V.size()) + " vertices, frame 0 has " +
                    std::to_string(f0.V.size()) +
                    " (a sequence whose vertex count changes needs its matching: meshseq match)");
  return m;
}

void progress(const Options& o, const char* what, std::size_t k, std::size_t n) {
  if (o.quiet) return;
  std::fprintf(stderr, "\r%s %zu/%zu", what, k, n);
  if (k == n) std::fprintf(stderr, "\n");
}

// The frames of a saved matching, in order.
std::vector<std::string> matching_frames(const std::string& dir) {
  std::ifstream in(dir + "/frames.txt");
  if (!in) throw MeshError(dir + ": not a saved matching (no frames.txt)");
  std::vector<std::string> out;
  std::string line;
  while (std::getline(in, line))
    if (!line.empty()) out.push_back(line);
  if (out.empty()) throw MeshError(dir + "/frames.txt: lists no frame (a matching of arrays: give INPUT)");
  return out;
}

std::string pair_file(const std::string& dir, std::size_t i, const char* what) {
  char name[64];
  std::snprintf(name, sizeof name, "/pair_%04zu.%s.npy", i, what);
  return dir + name;
}

// Steps of a matched sequence between the kept frames `keep` (0, ..., the last; every frame
// without a stride): X, the tracked frame-0 vertices at the step's first frame, and D, their
// displacements summed along the tracks over the step's pairs. Returns the tracking into every
// frame when `tracks` is given.
template <class Step>
void tracked_steps(FrameCache& frames, const std::string& dir, const TriangleMesh& f0, const std::vector<int>& keep,
                   Step step, std::vector<std::vector<int>>* tracks = nullptr) {
  std::vector<int> track(f0.V.size());
  for (std::size_t a = 0; a < track.size(); ++a) track[a] = static_cast<int>(a);
  if (tracks) tracks->push_back(track);
  std::vector<char> starts(frames.size(), 0);
  for (std::size_t j = 0; j + 1 < keep.size(); ++j) starts[keep[j]] = 1;
  std::vector<Eigen::Vector3d> X, D;
  std::size_t made = 0;
  for (std::size_t i = 0; i + 1 < frames.size(); ++i) {
    const TriangleMesh fi = i == 0 ? f0 : frames.get(i);
    const std::vector<int> map = read_npy_int(pair_file(dir, i, "map"));
    const std::vector<Eigen::Vector3d> disp = read_npy_points(pair_file(dir, i, "displacement"));
    if (map.size() != fi.V.size() || disp.size() != fi.V.size())
      throw MeshError(pair_file(dir, i, "map") + ": has " + std::to_string(map.size()) + " entries, " + frames.name(i) +
                      " has " + std::to_string(fi.V.size()) + " vertices");
    if (starts[i]) {
      if (!X.empty()) step(made++, X, D);
      X.resize(track.size());
      D.assign(track.size(), Eigen::Vector3d::Zero());
      for (std::size_t a = 0; a < track.size(); ++a) X[a] = fi.V[track[a]];
    }
    for (std::size_t a = 0; a < track.size(); ++a) D[a] += disp[track[a]];
    for (auto& t : track) t = map[t];
    if (tracks) tracks->push_back(track);
  }
  if (!X.empty()) step(made, X, D);
}

// The positions in mesh m of the frame-0 vertices tracked into it (track: frame-0 vertex ->
// vertex of m).
std::vector<Eigen::Vector3d> tracked_positions(const std::vector<int>& track, const TriangleMesh& m) {
  std::vector<Eigen::Vector3d> X(track.size());
  for (std::size_t a = 0; a < X.size(); ++a) X[a] = m.V[track[a]];
  return X;
}

std::vector<Eigen::Vector3d> difference(const TriangleMesh& b, const TriangleMesh& a) {
  std::vector<Eigen::Vector3d> d(a.V.size());
  for (std::size_t v = 0; v < d.size(); ++v) d[v] = b.V[v] - a.V[v];
  return d;
}

// One segmentation of the input frames `keep`: thresholds (those not given), steps, the
// whole-sequence stage. With a matching, every pair is read and the tracking goes into every
// frame (Run::tracks), each step between kept frames summing its pairs' displacements.
struct Run {
  std::unique_ptr<Segmenter> seg;
  Thresholds thresholds;
  std::vector<std::vector<int>> tracks;  // with a matching: frame-0 vertex -> vertex of frame k
};

Run segment_frames(const Options& o, const Options& po, FrameCache& frames, const std::vector<int>& keep,
                   const TriangleMesh& f0, double unit) {
  const bool matched = !o.matching.empty();
  const std::size_t steps = keep.size() - 1;
  Params p;
  p.error = parse_error_type(o.error);
  p.neighbours = o.neighbours;
  p.min_cluster = o.min_cluster;
  p.relax_rounds = o.relax_rounds ? *o.relax_rounds : 2;
  p.splits = o.splits ? *o.splits : -1;
  p.merge_limit = o.merge_limit ? *o.merge_limit : kMergeLimit;
  // Kept frame k >= 1 as read for every pass after the first: checked against frame 0 when dynamic.
  auto mesh_at = [&](std::size_t k) { return matched ? frames.get(keep[k]) : frame(frames, keep[k], f0); };
  // Every step of the kept frames, as (i, X, D): the identity for a dynamic mesh, the saved
  // matching's tracking otherwise.
  auto for_steps = [&](auto&& step, std::vector<std::vector<int>>* tracks) {
    if (matched) {
      tracked_steps(frames, o.matching, f0, keep, step, tracks);
      return;
    }
    TriangleMesh prev = f0;
    for (std::size_t k = 1; k < keep.size(); ++k) {
      TriangleMesh cur = mesh_at(k);
      step(k - 1, prev.V, difference(cur, prev));
      prev = std::move(cur);
    }
  };
  Run run;
  // Measured also when both thresholds are given, for a dynamic mesh: the split search uses
  // the positions' noise (PartSplit's noise test).
  if (!o.t_static || !o.t_transf || !matched) {
    ThresholdEstimator est(f0, matched);
    for_steps(
        [&](std::size_t i, const std::vector<Eigen::Vector3d>& X, const std::vector<Eigen::Vector3d>& D) {
          est.add_step(X, D);
          progress(po, "estimating thresholds", i + 1, steps);
        },
        nullptr);
    run.thresholds = est.estimate();
  }
  p.t_static = o.t_static ? *o.t_static * unit : run.thresholds.t_static;
  p.t_transf = o.t_transf ? *o.t_transf * unit : run.thresholds.t_transf;

  run.seg = std::make_unique<Segmenter>(f0, p);
  Segmenter& seg = *run.seg;
  for_steps(
      [&](std::size_t i, const std::vector<Eigen::Vector3d>& X, const std::vector<Eigen::Vector3d>& D) {
        seg.add_step(X, D);
        progress(po, "segmenting", i + 1, steps);
      },
      matched ? &run.tracks : nullptr);
  if (p.whole_sequence()) {
    // The whole-sequence stage: positions of the frame-0 vertices at the kept frames 1 .. at
    // each pass (through the tracking when matched; from the cache's binary copies, not parsed
    // again), and the steps for the refit.
    // The positions at kept frame k of the frame-0 vertices tracked into its mesh m.
    auto tracked = [&](std::size_t k, const TriangleMesh& m) { return tracked_positions(run.tracks[keep[k]], m); };
    const PositionsPass positions = [&](const PointsUse& use) {
      for (std::size_t k = 1; k < keep.size(); ++k) {
        const TriangleMesh m = mesh_at(k);
        use(matched ? tracked(k, m) : m.V);
      }
    };
    const StepsPass steps_pass = [&](const StepUse& use) {
      for_steps([&](std::size_t, const std::vector<Eigen::Vector3d>& X,
                    const std::vector<Eigen::Vector3d>& D) { use(X, D); },
                nullptr);
    };
    // With a matching, the tracked positions and the own meshes of the kept frames asked for,
    // for the kind test on the surfaces.
    SurfacesPass surfaces;
    if (matched)
      surfaces = [&](const std::vector<int>& wanted, const SurfaceUse& use) {
        for (int k : wanted) {
          const TriangleMesh m = mesh_at(static_cast<std::size_t>(k));
          use(tracked(static_cast<std::size_t>(k), m), m);
        }
      };
    finish_over_sequence(seg, f0.V, positions, steps_pass, [&](const std::string& stage, int pass) {
      if (!po.quiet) std::fprintf(stderr, "\rwhole sequence: %s, pass %d", stage.c_str(), pass);
    }, matched, run.thresholds.sigma, surfaces);
    if (!po.quiet) std::fprintf(stderr, "\n");
  }
  return run;
}

// runs[j] = segment_frames at stride ks[j] for j >= 1 (runs[0], k = 1, is done). The tries are
// independent, so they share the cores (parallel_for, as meshseq's worker processes do), each
// with its own Segmenter and quiet; the results are those of one try after the other.
void run_tries(const Options& o, const Options& po, FrameCache& frames, const std::vector<int>& ks,
               const TriangleMesh& f0, double unit, std::vector<Run>& runs) {
  const std::size_t n = frames.size(), tries = ks.size() - 1;
  Options quiet = po;
  quiet.quiet = true;
  std::vector<std::exception_ptr> failed(tries);
  std::mutex shown;
  std::size_t done = 0;
  progress(po, "trying strides", 0, tries);
  parallel_for(tries, [&](std::size_t j) {
    try {
      runs[j + 1] = segment_frames(o, quiet, frames, stride_frames(n, ks[j + 1]), f0, unit);
    } catch (...) {
      failed[j] = std::current_exception();
    }
    const std::lock_guard<std::mutex> lock(shown);
    progress(po, "trying strides", ++done, tries);
  });
  for (const auto& e : failed)
    if (e) std::rethrow_exception(e);
}

// The kind of every final cluster.
std::map<int, ClusterKind> final_kinds(const Segmenter& seg) {
  std::map<int, ClusterKind> out;
  for (const auto& c : seg.clusters())
    if (c.alive && c.size > 0) out[c.id] = c.kind;
  return out;
}

// A registered sequence's SurfaceMisfit share of each segmentation (frame-0 labels and final
// kinds), read on the frames it asks for through the tracking of `first` (the same for every
// stride), with first's t_transf.
std::vector<double> surface_misfits(FrameCache& frames, const Run& first, const std::vector<std::vector<int>>& labels,
                                    const std::vector<std::map<int, ClusterKind>>& kinds, const TriangleMesh& f0) {
  SurfaceMisfit misfit(labels, kinds, f0.V, first.seg->params().t_transf, static_cast<int>(frames.size()) - 1);
  for (int f : misfit.frames()) {
    const TriangleMesh m = frames.get(static_cast<std::size_t>(f));
    misfit.add_frame(tracked_positions(first.tracks[static_cast<std::size_t>(f)], m), m);
  }
  return misfit.errors();
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  try {
    const bool matched = !o.matching.empty();
    const std::vector<std::string> files = o.inputs.empty() ? matching_frames(o.matching) : expand_inputs(o.inputs);
    if (files.size() < 2) throw MeshError(files[0] + ": a sequence needs at least 2 frames, got 1");
    OutputDir out(o.out);
    FrameCache frames(files);
    const TriangleMesh f0 = frames.get(0);
    const double diag = bbox_diagonal(f0.V);
    const double unit = o.absolute ? 1.0 : diag;
    Options po = o;
    po.quiet = o.quiet || !::isatty(2);
    const std::size_t n = files.size();

    // The stride: given, or derived (segmentation/stride.h; a registered sequence's from its
    // surfaces, segmentation/surface_misfit.h), as meshseq does.
    int k = o.stride ? *o.stride : 1;
    std::string how;
    Run chosen = segment_frames(o, po, frames, stride_frames(n, k), f0, unit);
    if (!o.stride) {
      // A dynamic mesh tries longer strides when the gate says so and judges them by their
      // residuals from frame 0; a registered one always tries them and judges them on the
      // frames' own surfaces (SurfaceMisfit).
      const std::vector<int> ks = strides(n);
      const FrameVertices at = [&](std::size_t f) { return f == 0 ? f0.V : frame(frames, f, f0).V; };
      const StrideGate gate = matched ? StrideGate{} : strides_worth_trying(at, n, chosen.seg->params().t_static);
      if (matched ? ks.size() == 1 : !gate.try_strides) {
        how = stride_without_tries(gate, n).how;
      } else {
        std::vector<Run> runs(ks.size());
        runs[0] = std::move(chosen);
        run_tries(o, po, frames, ks, f0, unit, runs);
        std::vector<std::vector<int>> labels;
        std::vector<std::map<int, ClusterKind>> kinds;
        for (const Run& r : runs) {
          labels.push_back(r.seg->labels());
          kinds.push_back(final_kinds(*r.seg));
        }
        const StrideChoice c = matched ? pick_registered_stride(ks, surface_misfits(frames, runs[0], labels, kinds, f0))
                                       : pick_stride(gate, ks, sequence_errors(at, n, labels, kinds), diag);
        k = c.k;
        how = c.how;
        chosen = std::move(runs[std::find(ks.begin(), ks.end(), k) - ks.begin()]);
      }
    }
    const std::vector<int> step_frames = stride_frames(n, k);
    Segmenter& seg = *chosen.seg;
    const std::vector<std::vector<int>>& tracks = chosen.tracks;
    auto mesh_at = [&](std::size_t f) { return matched ? frames.get(f) : frame(frames, f, f0); };

    Report report;
    report.diag = diag;
    report.inputs = files;
    if (matched) report.extra = "{\"matching\": {\"mode\": \"saved\", \"saved\": " + json_string(o.matching) + "}}";
    report.thresholds = chosen.thresholds;
    report.t_static_derived = !o.t_static;
    report.t_transf_derived = !o.t_transf;
    report.stride = k;
    report.stride_derived = how;
    if (k > 1) report.step_frames = step_frames;
    const std::vector<int> labels = seg.labels();
    const auto palette = cluster_palette(seg.adjacency(), labels);
    const ClusterPoses poses(labels, final_kinds(seg), f0.V);

    std::filesystem::create_directory(out.path("frames"));
    // Every input frame is written; with a stride, the frames between take the same labels.
    for (std::size_t k = 0; k < files.size(); ++k) {
      const TriangleMesh m = k == 0 ? f0 : mesh_at(k);
      // A registered frame's labels go where each cluster's motion onto its surface carries the
      // cluster's vertices (ClusterPoses), the tracking giving the fits' starts.
      const std::vector<int> lk =
          matched && k > 0 ? remap_labels(m, poses.at(m, tracked_positions(tracks[k], m)).track, labels, nullptr,
                                           seg.params().min_cluster_vertices(m.V.size()))
                          : labels;
      std::vector<std::array<std::uint8_t, 3>> rgb(lk.size());
      for (std::size_t v = 0; v < lk.size(); ++v) rgb[v] = palette.count(lk[v]) ? palette.at(lk[v]) : cluster_colour(-1);
      char name[64];
      std::snprintf(name, sizeof name, "frames/frame_%04zu.ply", k);
      write_ply(out.path(name), m, lk, rgb);
      report.vertex_counts.push_back(m.V.size());
      progress(po, "writing", k + 1, files.size());
    }
    const std::string json = segmentation_json(seg, report);
    std::FILE* f = std::fopen(out.path("segmentation.json").c_str(), "wb");
    if (!f || std::fwrite(json.data(), 1, json.size(), f) != json.size() || std::fclose(f) != 0)
      throw MeshError(o.out + ": cannot write segmentation.json");
    out.commit();
    if (!o.quiet)
      std::fprintf(stderr, "%zu frames, %zu clusters -> %s\n", files.size(), final_kinds(seg).size(), o.out.c_str());
  } catch (const MeshError& e) {
    std::cerr << "meshseq-segment: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "meshseq-segment: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
