// FrameCache: the frames of a sequence read from their files once, and kept in memory while
// they fit a byte budget.
//
// The whole-sequence stage reads every frame at each of its passes (about 25 on the horse
// gallop); from OBJ files that reading is most of the run. A sequence that fits the budget is
// read from disk once; a longer one keeps its first frames and reads the others again at each
// pass, so memory never passes the budget, whatever the frame count.
//
// Construction  files: the frame paths in order; budget: bytes the kept frames may take
//               (default_frame_budget() when not given).
// get(k)        the mesh of files[k]: the kept copy, or a fresh read (kept if it fits).
//               Throws MeshError as read_mesh.
// kept_bytes()  what the kept frames take.
#pragma once
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "meshseq/io/mesh_io.h"

namespace meshseq {

// A quarter of the memory available when called (Linux: sysconf), at least 64 MiB: room for
// the rest of the run and for other programs, documented in docs/method.md.
std::size_t default_frame_budget();

class FrameCache {
 public:
  explicit FrameCache(std::vector<std::string> files, std::size_t budget = default_frame_budget());
  std::shared_ptr<const TriangleMesh> get(std::size_t k);
  std::size_t size() const { return files_.size(); }
  const std::string& name(std::size_t k) const { return files_.at(k); }
  std::size_t kept_bytes() const { return used_; }

 private:
  std::vector<std::string> files_;
  std::vector<std::shared_ptr<const TriangleMesh>> kept_;
  std::size_t budget_;
  std::size_t used_ = 0;
};

}  // namespace meshseq
