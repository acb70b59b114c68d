#include "meshseq/io/frame_cache.h"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <system_error>

#include <sys/vfs.h>

namespace meshseq {

namespace fs = std::filesystem;

fs::path frame_copy_root() {
  std::error_code ec;
  fs::path t = fs::temp_directory_path(ec);
  struct statfs info;
  constexpr long tmpfs_magic = 0x01021994;
  if (!ec && ::statfs(t.c_str(), &info) == 0 && static_cast<long>(info.f_type) == tmpfs_magic) {
    if (const char* home = std::getenv("HOME")) {
      const fs::path cache = fs::path(home) / ".cache";
      if (fs::create_directories(cache, ec) || fs::is_directory(cache, ec)) return cache;
    }
  }
  return t;
}

std::size_t default_copy_budget() {
  std::error_code ec;
  const fs::space_info s = fs::space(frame_copy_root(), ec);
  return ec ? 0 : static_cast<std::size_t>(s.available / 4);
}

FrameCache::FrameCache(std::vector<std::string> files, std::size_t budget)
    : files_(std::move(files)), copied_(files_.size(), 0), budget_(budget) {}

FrameCache::~FrameCache() {
  if (dir_.empty()) return;
  std::error_code ec;
  fs::remove_all(dir_, ec);
}

fs::path FrameCache::copy_path(std::size_t k) const { return dir_ / ("frame_" + std::to_string(k) + ".bin"); }

// Layout: two uint64 (vertex and triangle counts), the doubles of V, the ints of F.
void FrameCache::copy(std::size_t k, const TriangleMesh& m) {
  const std::size_t bytes = 16 + m.V.size() * sizeof(m.V[0]) + m.F.size() * sizeof(m.F[0]);
  if (used_ + bytes > budget_) return;
  std::error_code ec;
  if (dir_.empty()) {
    std::random_device rd;
    const fs::path d = frame_copy_root() / ("meshseq-frames-" + std::to_string(rd()) + std::to_string(rd()));
    if (ec || !fs::create_directory(d, ec) || ec) return;
    dir_ = d;
  }
  const fs::path p = copy_path(k);
  std::FILE* f = std::fopen(p.c_str(), "wb");
  if (!f) return;
  const std::uint64_t head[2] = {m.V.size(), m.F.size()};
  bool ok = std::fwrite(head, sizeof head, 1, f) == 1;
  ok = ok && (m.V.empty() || std::fwrite(m.V.data(), sizeof(m.V[0]), m.V.size(), f) == m.V.size());
  ok = ok && (m.F.empty() || std::fwrite(m.F.data(), sizeof(m.F[0]), m.F.size(), f) == m.F.size());
  ok = std::fclose(f) == 0 && ok;
  if (!ok) {  // a full disk: parse this frame again next time
    fs::remove(p, ec);
    return;
  }
  copied_[k] = 1;
  used_ += bytes;
}

TriangleMesh FrameCache::get(std::size_t k) {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (copied_.at(k)) {
    TriangleMesh m;
    std::FILE* f = std::fopen(copy_path(k).c_str(), "rb");
    std::uint64_t head[2] = {0, 0};
    bool ok = f && std::fread(head, sizeof head, 1, f) == 1;
    if (ok) {
      m.V.resize(head[0]);
      m.F.resize(head[1]);
      ok = (m.V.empty() || std::fread(m.V.data(), sizeof(m.V[0]), m.V.size(), f) == m.V.size()) &&
           (m.F.empty() || std::fread(m.F.data(), sizeof(m.F[0]), m.F.size(), f) == m.F.size());
    }
    if (f) std::fclose(f);
    if (ok) return m;
    copied_[k] = 0;  // the copy went missing: parse the file again
  }
  TriangleMesh m = read_mesh(files_[k]);
  copy(k, m);
  return m;
}

}  // namespace meshseq
