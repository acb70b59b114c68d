#include "meshseq/output/output_dir.h"

#include <unistd.h>

#include <algorithm>

#include "meshseq/io/mesh_io.h"

namespace meshseq {

namespace fs = std::filesystem;

OutputDir::OutputDir(const std::string& out) : out_(fs::absolute(out)) {
  std::error_code ec;
  if (fs::exists(out_, ec) && !fs::is_directory(out_, ec)) throw MeshError(out + ": exists and is not a directory");
  const fs::path parent = out_.parent_path();
  // Missing parent folders are made (and removed again if nothing is committed).
  for (fs::path p = parent; !p.empty() && !fs::exists(p, ec); p = p.parent_path()) created_.push_back(p);
  std::reverse(created_.begin(), created_.end());
  for (const auto& p : created_)
    if (!fs::create_directory(p, ec)) {
      remove_created();
      throw MeshError(out + ": cannot create the folder " + p.string() + " (" + ec.message() + ")");
    }
  if (!fs::is_directory(parent, ec)) throw MeshError(out + ": parent " + parent.string() + " is not a folder");
  const fs::path probe = fs::exists(out_, ec) ? out_ : parent;
  if (::access(probe.c_str(), W_OK) != 0) {
    remove_created();
    throw MeshError(out + ": not writable");
  }
  stage_ = parent / ("." + out_.filename().string() + ".meshseq-" + std::to_string(::getpid()));
  fs::remove_all(stage_, ec);
  if (!fs::create_directory(stage_, ec)) {
    remove_created();
    throw MeshError(out + ": cannot create a staging folder (" + ec.message() + ")");
  }
}

OutputDir::~OutputDir() { discard(); }

void OutputDir::discard() {
  if (!committed_) {
    std::error_code ec;
    fs::remove_all(stage_, ec);
    remove_created();
    committed_ = true;
  }
}

void OutputDir::remove_created() {
  std::error_code ec;
  for (auto it = created_.rbegin(); it != created_.rend(); ++it) fs::remove(*it, ec);  // only if empty
  created_.clear();
}

std::string OutputDir::path(const std::string& name) const { return (stage_ / name).string(); }

void OutputDir::commit() {
  std::error_code ec;
  if (!fs::exists(out_, ec)) {
    fs::rename(stage_, out_, ec);
    if (ec) throw MeshError(out_.string() + ": cannot move the results in place (" + ec.message() + ")");
    committed_ = true;
    return;
  }
  for (const auto& entry : fs::directory_iterator(stage_)) {
    const fs::path dest = out_ / entry.path().filename();
    fs::remove_all(dest, ec);
    fs::rename(entry.path(), dest, ec);
    if (ec) throw MeshError(dest.string() + ": cannot move in place (" + ec.message() + ")");
  }
  fs::remove_all(stage_, ec);
  committed_ = true;
}

}  // namespace meshseq
