#include "meshseq/io/sequence_input.h"

#include <glob.h>
#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "meshseq/io/mesh_io.h"

namespace meshseq {

namespace fs = std::filesystem;

bool natural_less(const std::string& a, const std::string& b) {
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (std::isdigit(static_cast<unsigned char>(a[i])) && std::isdigit(static_cast<unsigned char>(b[j]))) {
      std::size_t ie = i, je = j;
      while (ie < a.size() && std::isdigit(static_cast<unsigned char>(a[ie]))) ++ie;
      while (je < b.size() && std::isdigit(static_cast<unsigned char>(b[je]))) ++je;
      std::string na = a.substr(i, ie - i), nb = b.substr(j, je - j);
      na.erase(0, std::min(na.find_first_not_of('0'), na.size()));
      nb.erase(0, std::min(nb.find_first_not_of('0'), nb.size()));
      if (na.size() != nb.size()) return na.size() < nb.size();
      if (na != nb) return na < nb;
      i = ie;
      j = je;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i;
      ++j;
    }
  }
  return (a.size() - i) < (b.size() - j);
}

namespace {
bool is_mesh_file(const fs::path& p) {
  std::string e = p.extension().string();
  for (auto& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e == ".obj" || e == ".off" || e == ".ply";
}
}  // namespace

std::vector<std::string> expand_inputs(const std::vector<std::string>& args) {
  std::vector<std::string> out;
  for (const auto& arg : args) {
    std::error_code ec;
    if (fs::is_directory(arg, ec)) {
      std::vector<std::string> found;
      for (const auto& entry : fs::directory_iterator(arg, ec))
        if (entry.is_regular_file() && is_mesh_file(entry.path())) found.push_back(entry.path().string());
      if (found.empty()) throw MeshError(arg + ": directory holds no .obj, .off or .ply file");
      std::sort(found.begin(), found.end(), natural_less);
      out.insert(out.end(), found.begin(), found.end());
    } else if (fs::exists(arg, ec)) {
      out.push_back(arg);
    } else if (arg.find_first_of("*?[") != std::string::npos) {
      glob_t g{};
      const int rc = ::glob(arg.c_str(), 0, nullptr, &g);
      std::vector<std::string> found;
      if (rc == 0)
        for (std::size_t k = 0; k < g.gl_pathc; ++k) found.emplace_back(g.gl_pathv[k]);
      globfree(&g);
      if (found.empty()) throw MeshError(arg + ": pattern matches no file");
      std::sort(found.begin(), found.end(), natural_less);
      out.insert(out.end(), found.begin(), found.end());
    } else {
      throw MeshError(arg + ": no such file or directory");
    }
  }
  return out;
}

}  // namespace meshseq
