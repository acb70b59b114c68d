// segmentation_json: the document written as OUT/segmentation.json (docs/output.md).
//
// Inputs  seg (after its last step) and Report: the vertex count of every frame, the
//         input paths, the frame-0 diagonal, which thresholds were derived (and the
//         Thresholds they came from), and `extra`: further top-level members as a JSON
//         object text ("{}" for none), which Python uses for the matching section;
//         stride, step_frames: when every k-th frame was segmented, k and the input frame
//         each step starts at (steps + 1 entries; empty: step i is frame i), through which
//         every step index of the document is written as an input frame.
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
  int stride = 1;
  std::string stride_derived;    // how a derived stride was chosen; empty: given
  std::vector<int> step_frames;  // input frame of step i (and of the end of the last step)
};

std::string segmentation_json(const Segmenter& seg, const Report& r);

// A JSON string literal of s (quotes and escapes).
std::string json_string(const std::string& s);

}  // namespace meshseq
