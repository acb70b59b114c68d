#include "meshseq/io/npy.h"

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "meshseq/io/mesh_io.h"

namespace meshseq {

namespace {

struct Header {
  std::string descr;
  bool fortran = false;
  std::vector<long long> shape;
  std::size_t data_offset = 0;
};

[[noreturn]] void fail(const std::string& path, const std::string& what) { throw MeshError(path + ": " + what); }

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot open");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Header parse(const std::string& path, const std::string& d) {
  if (d.size() < 10 || d.compare(0, 6, "\x93NUMPY") != 0) fail(path, "not a .npy file");
  const int major = static_cast<unsigned char>(d[6]);
  std::size_t hlen, start;
  if (major == 1) {
    hlen = static_cast<unsigned char>(d[8]) | (static_cast<unsigned char>(d[9]) << 8);
    start = 10;
  } else {
    if (d.size() < 12) fail(path, "truncated .npy header");
    hlen = 0;
    for (int k = 0; k < 4; ++k) hlen |= static_cast<std::size_t>(static_cast<unsigned char>(d[8 + k])) << (8 * k);
    start = 12;
  }
  if (start + hlen > d.size()) fail(path, "truncated .npy header");
  const std::string h = d.substr(start, hlen);
  Header out;
  out.data_offset = start + hlen;
  auto value_of = [&](const std::string& key) {
    const auto k = h.find("'" + key + "'");
    if (k == std::string::npos) fail(path, "npy header lacks " + key);
    return h.substr(h.find(':', k) + 1);
  };
  std::string dv = value_of("descr");
  const auto q1 = dv.find('\''), q2 = dv.find('\'', q1 + 1);
  out.descr = dv.substr(q1 + 1, q2 - q1 - 1);
  out.fortran = value_of("fortran_order").find("True") < value_of("fortran_order").find(',');
  std::string sv = value_of("shape");
  sv = sv.substr(sv.find('(') + 1, sv.find(')') - sv.find('(') - 1);
  std::istringstream ss(sv);
  std::string tok;
  while (std::getline(ss, tok, ','))
    if (tok.find_first_not_of(" ") != std::string::npos) out.shape.push_back(std::stoll(tok));
  return out;
}

std::string header_text(const std::string& descr, const std::string& shape) {
  std::string h = "{'descr': '" + descr + "', 'fortran_order': False, 'shape': " + shape + ", }";
  const std::size_t total = 10 + h.size() + 1;
  h.append((64 - total % 64) % 64, ' ');
  h += '\n';
  std::string out = "\x93NUMPY";
  out += static_cast<char>(1);
  out += static_cast<char>(0);
  out += static_cast<char>(h.size() & 0xff);
  out += static_cast<char>((h.size() >> 8) & 0xff);
  return out + h;
}

void write_all(const std::string& path, const std::string& data) {
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) fail(path, "cannot write");
  const bool ok = std::fwrite(data.data(), 1, data.size(), f) == data.size();
  if (std::fclose(f) != 0 || !ok || std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    fail(path, "write failed");
  }
}

}  // namespace

std::vector<int> read_npy_int(const std::string& path) {
  const std::string d = slurp(path);
  const Header h = parse(path, d);
  if (h.shape.size() != 1) fail(path, "expected a 1-D array");
  const std::size_t n = static_cast<std::size_t>(h.shape[0]);
  std::vector<int> out(n);
  if (h.descr == "<i4") {
    if (h.data_offset + 4 * n > d.size()) fail(path, "truncated data");
    std::memcpy(out.data(), d.data() + h.data_offset, 4 * n);
  } else if (h.descr == "<i8") {
    if (h.data_offset + 8 * n > d.size()) fail(path, "truncated data");
    for (std::size_t k = 0; k < n; ++k) {
      std::int64_t v;
      std::memcpy(&v, d.data() + h.data_offset + 8 * k, 8);
      out[k] = static_cast<int>(v);
    }
  } else {
    fail(path, "expected int32 or int64 data, got " + h.descr);
  }
  return out;
}

std::vector<Eigen::Vector3d> read_npy_points(const std::string& path) {
  const std::string d = slurp(path);
  const Header h = parse(path, d);
  if (h.shape.size() != 2 || h.shape[1] != 3 || h.fortran) fail(path, "expected a C-ordered (n, 3) array");
  const std::size_t n = static_cast<std::size_t>(h.shape[0]);
  std::vector<Eigen::Vector3d> out(n);
  const std::size_t item = h.descr == "<f8" ? 8 : h.descr == "<f4" ? 4 : 0;
  if (!item) fail(path, "expected float64 or float32 data, got " + h.descr);
  if (h.data_offset + 3 * item * n > d.size()) fail(path, "truncated data");
  for (std::size_t k = 0; k < n; ++k)
    for (int j = 0; j < 3; ++j) {
      const char* p = d.data() + h.data_offset + (3 * k + j) * item;
      if (item == 8) {
        double v;
        std::memcpy(&v, p, 8);
        out[k](j) = v;
      } else {
        float v;
        std::memcpy(&v, p, 4);
        out[k](j) = v;
      }
    }
  return out;
}

void write_npy_int(const std::string& path, const std::vector<int>& v) {
  std::string data = header_text("<i4", "(" + std::to_string(v.size()) + ",)");
  data.append(reinterpret_cast<const char*>(v.data()), 4 * v.size());
  write_all(path, data);
}

void write_npy_points(const std::string& path, const std::vector<Eigen::Vector3d>& v) {
  std::string data = header_text("<f8", "(" + std::to_string(v.size()) + ", 3)");
  for (const auto& p : v) data.append(reinterpret_cast<const char*>(p.data()), 24);
  write_all(path, data);
}

}  // namespace meshseq
