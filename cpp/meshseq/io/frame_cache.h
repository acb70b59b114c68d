// FrameCache: the frames of a sequence parsed once; later reads come from a binary copy on disk.
//
// The whole-sequence stage reads every frame at each of its passes (about 25 on the horse
// gallop); parsing OBJ text at each pass was most of the run. Memory stays at the frames in
// use (method notes: two frames at a time): the copies are files in a private temporary folder
// (under ~/.cache when the temporary folder is in memory, tmpfs), removed with the cache, at
// most `budget` bytes of them; frames past the budget are parsed again.
//
// Construction  files: the frame paths in order; budget: bytes the copies may take on disk
//               (default_copy_budget(): a quarter of the free space where they go).
// get(k)        the mesh of files[k]: read from its copy, or parsed (and copied if it fits).
//               Throws MeshError as read_mesh. Safe to call from several threads at once (the
//               stride's tries share one cache).
// copied_bytes() what the copies take; folder() where they are (empty before the first).
#pragma once
#include <cstddef>
#include <filesystem>
#include <mutex>
#include <string>
#include <vector>

#include "meshseq/io/mesh_io.h"

namespace meshseq {

// Where the copies go: the temporary folder, unless it lives in memory (tmpfs, as /tmp is on
// some systems), where copies would cost the memory they are meant to save; then ~/.cache.
std::filesystem::path frame_copy_root();
// A quarter of the free space there (0 when it cannot be read).
std::size_t default_copy_budget();

class FrameCache {
 public:
  explicit FrameCache(std::vector<std::string> files, std::size_t budget = default_copy_budget());
  ~FrameCache();
  FrameCache(const FrameCache&) = delete;
  FrameCache& operator=(const FrameCache&) = delete;
  TriangleMesh get(std::size_t k);
  std::size_t size() const { return files_.size(); }
  const std::string& name(std::size_t k) const { return files_.at(k); }
  std::size_t copied_bytes() const { return used_; }
  const std::filesystem::path& folder() const { return dir_; }

 private:
  std::vector<std::string> files_;
  std::vector<char> copied_;
  std::filesystem::path dir_;  // empty until the first copy
  std::size_t budget_;
  std::size_t used_ = 0;
  std::mutex mutex_;  // get() from several threads
  std::filesystem::path copy_path(std::size_t k) const;
  void copy(std::size_t k, const TriangleMesh& m);
};

}  // namespace meshseq
