#include "meshseq/report/json_report.h"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace meshseq {

std::string json_string(const std::string& s) {
  std::string o = "\"";
  for (unsigned char c : s) {
    switch (c) {
      case '"': o += "\\\""; break;
      case '\\': o += "\\\\"; break;
      case '\n': o += "\\n"; break;
      case '\t': o += "\\t"; break;
      case '\r': o += "\\r"; break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          o += buf;
        } else {
          o += static_cast<char>(c);
        }
    }
  }
  return o + "\"";
}

namespace {

std::string num(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}
// ,\n  "name": [item, ...] with one item a line, [] when empty; item(x) writes one.
template <class T, class Item>
void list(std::ostream& o, const char* name, const std::vector<T>& items, Item item) {
  o << ",\n  \"" << name << "\": [";
  for (std::size_t k = 0; k < items.size(); ++k) {
    o << (k ? ",\n" : "\n") << "    ";
    item(items[k]);
  }
  o << (items.empty() ? "]" : "\n  ]");
}
std::string vec(const Eigen::Vector3d& v) { return "[" + num(v(0)) + ", " + num(v(1)) + ", " + num(v(2)) + "]"; }
std::string mat(const Eigen::Matrix3d& m) {
  return "[" + vec(m.row(0).transpose()) + ", " + vec(m.row(1).transpose()) + ", " + vec(m.row(2).transpose()) + "]";
}
std::string parent(int p) { return p < 0 ? "null" : std::to_string(p); }

}  // namespace

std::string segmentation_json(const Segmenter& seg, const Report& r) {
  const Params& p = seg.params();
  const double d = r.diag > 0 ? r.diag : 1.0;
  // A step index as the input frame it starts at.
  const auto frame = [&](int step) {
    return step >= 0 && static_cast<std::size_t>(step) < r.step_frames.size() ? r.step_frames[step] : step;
  };
  std::ostringstream o;
  o << "{\n  \"format\": \"meshseq-segmentation\",\n  \"version\": 1,\n";
  o << "  \"frames\": " << r.vertex_counts.size() << ",\n  \"vertex_counts\": [";
  for (std::size_t k = 0; k < r.vertex_counts.size(); ++k) o << (k ? ", " : "") << r.vertex_counts[k];
  o << "],\n  \"inputs\": [";
  for (std::size_t k = 0; k < r.inputs.size(); ++k) o << (k ? ", " : "") << json_string(r.inputs[k]);
  o << "],\n  \"diagonal\": " << num(r.diag) << ",\n";
  o << "  \"parameters\": {\n";
  o << "    \"t_static\": " << num(p.t_static) << ",\n    \"t_static_fraction\": " << num(p.t_static / d) << ",\n";
  o << "    \"t_transf\": " << num(p.t_transf) << ",\n    \"t_transf_fraction\": " << num(p.t_transf / d) << ",\n";
  o << "    \"error\": " << json_string(to_string(p.error)) << ",\n";
  o << "    \"neighbours\": " << p.neighbours << ",\n    \"min_cluster\": " << num(p.min_cluster) << ",\n";
  o << "    \"relax_rounds\": " << p.relax_rounds << ",\n    \"merge_limit\": " << num(p.merge_limit) << ",\n";
  o << "    \"splits\": " << p.splits << ",\n    \"stride\": " << r.stride << ",\n";
  o << "    \"min_cluster_vertices\": "
    << p.min_cluster_vertices(seg.adjacency().size()) << ",\n";
  const Thresholds& t = r.thresholds;
  o << "    \"derived\": {\n";
  o << "      \"t_static\": "
    << (r.t_static_derived
            ? json_string(std::string(t.registered ? "max(c x noise, 1.285 x temporal, 1e-5 x diagonal)"
                                                   : "max(c x noise, 1e-5 x diagonal)") +
                          "; noise = median |D_v - mean D of v's neighbours| = " + num(t.noise / d) +
                          " x diagonal over " + std::to_string(t.samples) + " samples; c = " + num(t.noise_factor) +
                          ": the level a still vertex passes once in " + num(t.vertex_steps) +
                          " vertex-steps under Gaussian noise" +
                          (!t.registered ? std::string()
                           : t.temporal_plain > 0.0
                               ? "; temporal = median |D_i - R_i D_(i-1)| of a tracked vertex, R_i the whole "
                                 "sample's turn at step i = " + num(t.temporal / d) + " x diagonal over " +
                                     std::to_string(t.temporal_samples) + " samples (under half the plain |D_i - "
                                     "D_(i-1)|, " + num(t.temporal_plain / d) + " x diagonal: the object turns as a whole)"
                               : "; temporal = median |D_i - D_(i-1)| of a tracked vertex = " + num(t.temporal / d) +
                                     " x diagonal over " + std::to_string(t.temporal_samples) + " samples"))
            : std::string("null"))
    << ",\n";
  o << "      \"t_transf\": "
    << (r.t_transf_derived
            ? json_string("max(ring_p90, t_static, 1e-4 x diagonal); ring_p90 = 90th percentile of the largest "
                          "rigid-fit residual of the 2-ring of moving vertices = " +
                          num(t.ring_p90 / d) + " x diagonal over " + std::to_string(t.moving_samples) + " samples")
            : std::string("null"))
    << ",\n      \"stride\": " << (r.stride_derived.empty() ? std::string("null") : json_string(r.stride_derived))
    << "\n    }\n  },\n";
  o << "  \"reconstruction_rmse\": " << num(seg.reconstruction_rmse() / d) << ",\n";
  o << "  \"clusters\": [";
  bool first = true;
  std::ostringstream final_ids;
  bool ffirst = true;
  for (const auto& c : seg.clusters()) {
    if (c.size == 0) continue;
    if (c.alive) {
      final_ids << (ffirst ? "" : ", ") << c.id;
      ffirst = false;
    }
    o << (first ? "\n" : ",\n") << "    {\"id\": " << c.id << ", \"kind\": " << json_string(to_string(c.kind))
      << ", \"first_frame\": " << frame(c.first_frame) << ", \"last_frame\": " << frame(c.last_frame)
      << ", \"parent\": " << parent(c.parent) << ", \"size\": " << c.size
      << ", \"final\": " << (c.alive ? "true" : "false") << ",\n     \"motions\": [";
    first = false;
    for (std::size_t k = 0; k < c.motions.size(); ++k) {
      const auto& m = c.motions[k];
      o << (k ? ",\n       " : "\n       ") << "{\"frame\": " << frame(m.frame) << ", \"kind\": " << json_string(to_string(m.kind))
        << ", \"rotation\": " << mat(m.motion.R) << ", \"translation\": " << vec(m.motion.b);
      if (m.kind == ClusterKind::stretched)
        o << ", \"stretch\": " << num(m.motion.s) << ", \"axis\": " << vec(m.motion.a)
          << ", \"linear\": " << mat(m.motion.L);
      o << "}";
    }
    o << "]}";
  }
  o << "\n  ],\n  \"final_clusters\": [" << final_ids.str() << "],\n  \"events\": [";
  first = true;
  for (const auto& e : seg.events()) {
    o << (first ? "\n" : ",\n") << "    {\"frame\": " << frame(e.frame) << ", \"cluster\": " << e.cluster;
    if (e.type == Event::Type::created)
      o << ", \"type\": \"created\", \"parent\": " << parent(e.parent) << ", \"kind\": " << json_string(to_string(e.kind));
    else
      o << ", \"type\": \"kind_change\", \"from\": " << json_string(to_string(e.before))
        << ", \"kind\": " << json_string(to_string(e.kind));
    o << "}";
    first = false;
  }
  o << "\n  ]";
  // What the whole-sequence stage changed.
  list(o, "splits", seg.splits(), [&](const Split& w) {
    o << "{\"parent\": " << w.parent << ", \"piece\": " << w.piece << ", \"between\": "
      << (w.between < 0 ? std::string("null") : std::to_string(w.between))
      << ", \"within_noise\": " << (w.within_noise ? "true" : "false") << ", \"first_frame\": " << frame(w.first_frame)
      << ", \"gain\": " << num(w.gain / (d * d)) << ", \"weakest\": [" << w.weakest[0] << ", " << w.weakest[1]
      << "], \"loss\": " << num(w.loss / (d * d)) << ", \"undone\": " << (w.undone ? "true" : "false") << "}";
  });
  list(o, "moved_apart", seg.moving_pieces(), [&](const MovingPiece& m) {
    o << "{\"parent\": " << m.parent << ", \"piece\": " << m.piece << ", \"first_frame\": " << frame(m.first_frame)
      << ", \"size\": " << m.members.size() << "}";
  });
  list(o, "kinds_over_sequence", seg.kind_changes(), [&](const KindChange& k) {
    o << "{\"cluster\": " << k.cluster << ", \"kind\": " << json_string(to_string(k.to))
      << ", \"ratio\": " << num(k.ratio) << ", \"read\": " << json_string(k.read) << "}";
  });
  list(o, "merges", seg.merges(), [&](const Merge& m) {
    o << "{\"cluster\": " << m.cluster << ", \"into\": " << m.into << ", \"ratio\": " << num(m.ratio) << "}";
  });
  list(o, "stretch_merges", seg.stretch_merges(), [&](const Merge& m) {
    o << "{\"cluster\": " << m.cluster << ", \"into\": " << m.into << ", \"fit\": " << num(m.ratio)
      << ", \"read\": " << json_string(m.read) << "}";
  });
  list(o, "dissolved", seg.dissolved(), [&](const Merge& m) {
    o << "{\"cluster\": " << m.cluster << ", \"into\": " << m.into << ", \"fit\": " << num(m.ratio) << "}";
  });
  list(o, "dates_over_sequence", seg.date_changes(), [&](const DateChange& c) {
    o << "{\"cluster\": " << c.cluster << ", \"from\": " << frame(c.from) << ", \"to\": " << frame(c.to)
      << ", \"ratio\": " << num(c.ratio) << ", \"traded_with\": ";
    if (c.traded >= 0) o << c.traded; else o << "null";
    o << ", \"moved_with\": ";
    if (c.parent >= 0) o << c.parent; else o << "null";
    o << "}";
  });
  // Extra members from the caller, spliced into the top-level object.
  std::string extra = r.extra;
  const auto lb = extra.find('{'), rb = extra.rfind('}');
  if (lb != std::string::npos && rb != std::string::npos && rb > lb) {
    const std::string body = extra.substr(lb + 1, rb - lb - 1);
    if (body.find_first_not_of(" \t\n\r") != std::string::npos) o << ",\n  " << body;
  }
  o << "\n}\n";
  return o.str();
}

}  // namespace meshseq
