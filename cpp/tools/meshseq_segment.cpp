// meshseq-segment: segment a dynamic mesh sequence from mesh files, without Python.
//
//   meshseq-segment INPUT... -o OUT [--t-static F] [--t-transf F] [--absolute]
//                   [--error average|max|difference] [--neighbours N] [--min-cluster F]
//                   [--quiet]
//
// INPUT: mesh files in frame order, directories or glob patterns (OBJ, OFF, PLY).
// Writes OUT/segmentation.json and OUT/frames/frame_NNNN.ply (docs/output.md), all or
// nothing. Frames are read one at a time (twice when thresholds are derived), so memory
// holds two frames whatever the sequence length. Exit 0 on success, 1 on bad input or
// output (one line on stderr naming the file), 2 on bad usage.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "meshseq/io/mesh_io.h"
#include "meshseq/io/sequence_input.h"
#include "meshseq/output/output_dir.h"
#include "meshseq/output/palette.h"
#include "meshseq/report/json_report.h"
#include "meshseq/segmentation/segmenter.h"
#include "meshseq/segmentation/thresholds.h"

using namespace meshseq;

namespace {

struct Options {
  std::vector<std::string> inputs;
  std::string out;
  std::optional<double> t_static, t_transf;
  bool absolute = false;
  std::string error = "difference";
  int neighbours = 3;
  double min_cluster = 0.03;
  bool quiet = false;
};

const char* kUsage =
    "usage: meshseq-segment INPUT... -o OUT [--t-static F] [--t-transf F] [--absolute]\n"
    "                       [--error average|max|difference] [--neighbours N] [--min-cluster F] [--quiet]\n";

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
    } else if (a == "--quiet" || a == "-q") {
      o.quiet = true;
    } else if (!a.empty() && a[0] == '-') {
      usage_error("unknown option " + a);
    } else {
      o.inputs.push_back(a);
    }
  }
  if (o.inputs.empty()) usage_error("no INPUT given");
  if (o.out.empty()) usage_error("-o OUT is required");
  if (o.t_static && *o.t_static < 0) usage_error("--t-static must be >= 0");
  if (o.t_transf && *o.t_transf <= 0) usage_error("--t-transf must be > 0");
  if (o.neighbours < 0) usage_error("--neighbours must be >= 0");
  if (o.min_cluster < 0 || o.min_cluster >= 1) usage_error("--min-cluster must be in [0, 1)");
  try {
    parse_error_type(o.error);
  } catch (const std::exception& e) {
    usage_error(e.what());
  }
  return o;
}

// Reads frame k and checks it against frame 0.
TriangleMesh frame(const std::vector<std::string>& files, std::size_t k, const TriangleMesh& f0) {
  TriangleMesh m = read_mesh(files[k]);
  if (m.V.size() != f0.V.size())
    throw MeshError(files[k] + ": has " + std::to_string(m.V.size()) + " vertices, frame 0 has " +
                    std::to_string(f0.V.size()) +
                    " (a sequence whose vertex count changes needs its matching: meshseq match)");
  return m;
}

void progress(const Options& o, const char* what, std::size_t k, std::size_t n) {
  if (o.quiet) return;
  std::fprintf(stderr, "\r%s %zu/%zu", what, k, n);
  if (k == n) std::fprintf(stderr, "\n");
}

std::vector<Eigen::Vector3d> difference(const TriangleMesh& b, const TriangleMesh& a) {
  std::vector<Eigen::Vector3d> d(a.V.size());
  for (std::size_t v = 0; v < d.size(); ++v) d[v] = b.V[v] - a.V[v];
  return d;
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  try {
    const std::vector<std::string> files = expand_inputs(o.inputs);
    if (files.size() < 2) throw MeshError(files[0] + ": a sequence needs at least 2 frames, got 1");
    OutputDir out(o.out);
    const TriangleMesh f0 = read_mesh(files[0]);
    const double diag = bbox_diagonal(f0.V);
    const double unit = o.absolute ? 1.0 : diag;
    const bool quiet_tty = o.quiet || !::isatty(2);
    Options po = o;
    po.quiet = quiet_tty;

    Report report;
    report.diag = diag;
    report.inputs = files;
    Params p;
    p.error = parse_error_type(o.error);
    p.neighbours = o.neighbours;
    p.min_cluster = o.min_cluster;
    if (!o.t_static || !o.t_transf) {
      ThresholdEstimator est(f0);
      TriangleMesh prev = f0;
      for (std::size_t k = 1; k < files.size(); ++k) {
        TriangleMesh cur = frame(files, k, f0);
        est.add_step(prev.V, difference(cur, prev));
        prev = std::move(cur);
        progress(po, "estimating thresholds", k, files.size() - 1);
      }
      report.thresholds = est.estimate();
    }
    report.t_static_derived = !o.t_static;
    report.t_transf_derived = !o.t_transf;
    p.t_static = o.t_static ? *o.t_static * unit : report.thresholds.t_static;
    p.t_transf = o.t_transf ? *o.t_transf * unit : report.thresholds.t_transf;

    Segmenter seg(f0, p);
    report.vertex_counts.push_back(f0.V.size());
    TriangleMesh prev = f0;
    for (std::size_t k = 1; k < files.size(); ++k) {
      TriangleMesh cur = frame(files, k, f0);
      seg.add_step(prev.V, difference(cur, prev));
      report.vertex_counts.push_back(cur.V.size());
      prev = std::move(cur);
      progress(po, "segmenting", k, files.size() - 1);
    }
    const std::vector<int> labels = seg.labels();
    const auto palette = cluster_palette(seg.adjacency(), labels);
    std::vector<std::array<std::uint8_t, 3>> rgb(labels.size());
    for (std::size_t v = 0; v < labels.size(); ++v) rgb[v] = palette.at(labels[v]);

    std::filesystem::create_directory(out.path("frames"));
    for (std::size_t k = 0; k < files.size(); ++k) {
      const TriangleMesh m = k == 0 ? f0 : frame(files, k, f0);
      char name[64];
      std::snprintf(name, sizeof name, "frames/frame_%04zu.ply", k);
      write_ply(out.path(name), m, labels, rgb);
      progress(po, "writing", k + 1, files.size());
    }
    const std::string json = segmentation_json(seg, report);
    std::FILE* f = std::fopen(out.path("segmentation.json").c_str(), "wb");
    if (!f || std::fwrite(json.data(), 1, json.size(), f) != json.size() || std::fclose(f) != 0)
      throw MeshError(o.out + ": cannot write segmentation.json");
    out.commit();
    if (!o.quiet) {
      std::size_t final_count = 0;
      for (const auto& c : seg.clusters()) final_count += c.alive && c.size > 0;
      std::fprintf(stderr, "%zu frames, %zu clusters -> %s\n", files.size(), final_count, o.out.c_str());
    }
  } catch (const MeshError& e) {
    std::cerr << "meshseq-segment: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "meshseq-segment: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
