#include "meshseq/io/frame_cache.h"

#include <algorithm>

#include <unistd.h>

namespace meshseq {

std::size_t default_frame_budget() {
  constexpr std::size_t floor = std::size_t{64} << 20;
  const long pages = ::sysconf(_SC_AVPHYS_PAGES);
  const long page = ::sysconf(_SC_PAGESIZE);
  if (pages <= 0 || page <= 0) return floor;
  return std::max(floor, static_cast<std::size_t>(pages) * static_cast<std::size_t>(page) / 4);
}

FrameCache::FrameCache(std::vector<std::string> files, std::size_t budget)
    : files_(std::move(files)), kept_(files_.size()), budget_(budget) {}

std::shared_ptr<const TriangleMesh> FrameCache::get(std::size_t k) {
  if (kept_.at(k)) return kept_[k];
  auto m = std::make_shared<const TriangleMesh>(read_mesh(files_[k]));
  const std::size_t bytes = m->V.size() * sizeof(m->V[0]) + m->F.size() * sizeof(m->F[0]);
  if (used_ + bytes <= budget_) {
    kept_[k] = m;
    used_ += bytes;
  }
  return m;
}

}  // namespace meshseq
