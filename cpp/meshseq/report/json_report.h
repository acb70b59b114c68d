// segmentation_json: the document written as OUT/segmentation.json (docs/output.md).
//
// Inputs  seg (after its last step) and Report: the vertex count of every frame, the
//         input paths, the frame-0 diagonal, which thresholds were derived (and the
//         Thresholds they came from), and `extra`: further top-level members as a JSON
//         object text ("{}" for none), which Python uses for the matching section.
// Output  the JSON text. Motions are in input coordinates; rotation is row-major 3x3.
#pragma once
#include <string>
#include <vector>

#include "meshseq/segmentation/segmenter.h"
#include "meshseq/segmentation/thresholds.h"

namespace meshseq {

struct Report {
  std::vector<std::size_t> vertex_counts;
  std::vector<std::string> inputs;
  double diag = 0.0;
  bool t_static_derived = false;
  bool t_transf_derived = false;
  Thresholds thresholds;  // meaningful where something was derived
  std::string extra = "{}";
};

std::string segmentation_json(const Segmenter& seg, const Report& r);

// A JSON string literal of s (quotes and escapes).
std::string json_string(const std::string& s);

}  // namespace meshseq
