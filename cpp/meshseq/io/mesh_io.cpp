#include "meshseq/io/mesh_io.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <type_traits>

namespace meshseq {

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what) { throw MeshError(path + ": " + what); }

std::string read_all(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) fail(path, std::string("cannot open (") + std::strerror(errno) + ")");
  std::string data;
  char buf[1 << 16];
  std::size_t got;
  while ((got = std::fread(buf, 1, sizeof buf, f)) > 0) data.append(buf, got);
  const bool err = std::ferror(f);
  std::fclose(f);
  if (err) fail(path, "read error");
  return data;
}

// The number at r, after spaces and tabs, read as strtod / strtoll read it; r moves past it.
// False when there is none. std::from_chars gives the same correctly rounded value several
// times faster (reading the horse's 48 OBJ frames: most of the time went to strtod); what it
// does not read as strtod would (a '+' sign, hexadecimal, a value out of range) goes to
// strtod / strtoll itself. `r` must point into a null-terminated string.
template <class T>
bool parse_number(const char*& r, const char* e, T& out) {
  while (r < e && (*r == ' ' || *r == '\t')) ++r;
  if (r < e && *r != '+') {
    std::from_chars_result got;
    if constexpr (std::is_floating_point_v<T>)
      got = std::from_chars(r, e, out, std::chars_format::general);
    else
      got = std::from_chars(r, e, out, 10);
    const bool hex = std::is_floating_point_v<T> && got.ptr < e && (*got.ptr == 'x' || *got.ptr == 'X');
    if (got.ec == std::errc() && !hex) {
      r = got.ptr;
      return true;
    }
  }
  char* q;
  if constexpr (std::is_floating_point_v<T>)
    out = std::strtod(r, &q);
  else
    out = std::strtoll(r, &q, 10);
  if (q == r) return false;
  r = q;
  return true;
}

std::string lower_ext(const std::string& path) {
  const auto dot = path.find_last_of('.');
  std::string e = dot == std::string::npos ? "" : path.substr(dot + 1);
  for (auto& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

void add_polygon(const std::string& path, std::vector<long long>& poly, std::size_t line, TriangleMesh& m) {
  if (poly.size() < 3) fail(path, "line " + std::to_string(line) + ": face with fewer than 3 vertices");
  for (std::size_t k = 1; k + 1 < poly.size(); ++k)
    m.F.push_back({static_cast<int>(poly[0]), static_cast<int>(poly[k]), static_cast<int>(poly[k + 1])});
}

void validate(const std::string& path, TriangleMesh& m) {
  if (m.V.empty()) fail(path, "empty mesh: no vertex");
  if (m.F.empty()) fail(path, "empty mesh: no face");
  for (std::size_t k = 0; k < m.V.size(); ++k)
    if (!m.V[k].allFinite()) fail(path, "vertex " + std::to_string(k) + " has a NaN or infinite coordinate");
  const long long n = static_cast<long long>(m.V.size());
  for (std::size_t k = 0; k < m.F.size(); ++k)
    for (int i : m.F[k])
      if (i < 0 || i >= n)
        fail(path, "face " + std::to_string(k) + " has vertex index " + std::to_string(i) + " out of range (" +
                       std::to_string(n) + " vertices)");
}

// ---- OBJ ----------------------------------------------------------------------------
TriangleMesh read_obj(const std::string& path, const std::string& data) {
  TriangleMesh m;
  std::vector<long long> poly;
  std::size_t line = 0, pos = 0;
  while (pos < data.size()) {
    std::size_t end = data.find('\n', pos);
    if (end == std::string::npos) end = data.size();
    ++line;
    const char* s = data.c_str() + pos;
    const char* e = data.c_str() + end;
    pos = end + 1;
    while (s < e && (*s == ' ' || *s == '\t')) ++s;
    if (s + 1 < e && s[0] == 'v' && (s[1] == ' ' || s[1] == '\t')) {
      double c[3];
      const char* r = s + 1;
      for (int k = 0; k < 3; ++k)
        if (!parse_number(r, e, c[k])) fail(path, "line " + std::to_string(line) + ": malformed vertex");
      m.V.emplace_back(c[0], c[1], c[2]);
    } else if (s + 1 < e && s[0] == 'f' && (s[1] == ' ' || s[1] == '\t')) {
      poly.clear();
      const char* r = s + 1;
      while (r < e) {
        while (r < e && (*r == ' ' || *r == '\t' || *r == '\r')) ++r;
        if (r >= e) break;
        long long idx;
        if (!parse_number(r, e, idx)) fail(path, "line " + std::to_string(line) + ": malformed face");
        if (idx < 0) idx = static_cast<long long>(m.V.size()) + idx + 1;  // relative index
        if (idx == 0) fail(path, "line " + std::to_string(line) + ": face index 0 (OBJ indices start at 1)");
        poly.push_back(idx - 1);
        while (r < e && *r != ' ' && *r != '\t' && *r != '\r') ++r;  // skip /vt/vn
      }
      add_polygon(path, poly, line, m);
    }
  }
  return m;
}

// ---- OFF ----------------------------------------------------------------------------
// Whitespace-separated tokens over the file's text; a token that starts with '#' drops the
// rest of its line (a comment).
class OffTokens {
 public:
  explicit OffTokens(const std::string& data) : p_(data.c_str()), e_(data.c_str() + data.size()) {}
  // The next token [b, t), after whitespace and comments; false at the end of the file.
  bool next(const char*& b, const char*& t) {
    if (!skip_blank()) return false;
    b = p_;
    while (p_ < e_ && !std::isspace(static_cast<unsigned char>(*p_))) ++p_;
    t = p_;
    return true;
  }
  // An integer after whitespace and comments, as a stream's >> reads it (it may end where a
  // token does not: "3/4" reads 3).
  bool integer(long long& out) { return skip_blank() && parse_number(p_, e_, out); }
  void skip_line() {
    while (p_ < e_ && *p_ != '\n') ++p_;
    if (p_ < e_) ++p_;
  }

 private:
  // Past whitespace and comment lines; false at the end of the file.
  bool skip_blank() {
    while (true) {
      while (p_ < e_ && std::isspace(static_cast<unsigned char>(*p_))) ++p_;
      if (p_ >= e_) return false;
      if (*p_ != '#') return true;
      skip_line();
    }
  }

  const char* p_;
  const char* e_;
};

TriangleMesh read_off(const std::string& path, const std::string& data) {
  OffTokens in(data);
  const char *b, *t;
  auto token = [&]() { return std::string(b, t); };
  if (!in.next(b, t)) fail(path, "empty file");
  long long nv = 0, nf = 0;
  if (t - b >= 3 && std::string(t - 3, t) == "OFF") {
    if (token() != "OFF") fail(path, "unsupported OFF variant '" + token() + "'");
    if (!in.next(b, t)) fail(path, "missing vertex count");
  }
  try {
    nv = std::stoll(token());
    if (!in.next(b, t)) throw std::invalid_argument("");
    nf = std::stoll(token());
    if (!in.next(b, t)) throw std::invalid_argument("");
    (void)std::stoll(token());  // the edge count, unused
  } catch (const std::exception&) {
    fail(path, "malformed OFF header");
  }
  if (nv < 0 || nf < 0) fail(path, "negative counts in the OFF header");
  TriangleMesh m;
  m.V.reserve(static_cast<std::size_t>(nv));
  for (long long k = 0; k < nv; ++k) {
    double c[3];
    for (double& x : c) {
      if (!in.next(b, t)) fail(path, "file ends after " + std::to_string(k) + " of " + std::to_string(nv) + " vertices");
      const char* r = b;
      if (!parse_number(r, t, x) || r != t)
        fail(path, "vertex " + std::to_string(k) + ": malformed coordinate '" + token() + "'");
    }
    m.V.emplace_back(c[0], c[1], c[2]);
    in.skip_line();  // colour or other trailing values on the line are ignored
  }
  std::vector<long long> poly;
  for (long long k = 0; k < nf; ++k) {
    long long cnt;
    if (!in.integer(cnt)) fail(path, "file ends after " + std::to_string(k) + " of " + std::to_string(nf) + " faces");
    poly.resize(static_cast<std::size_t>(std::max(0LL, cnt)));
    for (auto& i : poly)
      if (!in.integer(i)) fail(path, "face " + std::to_string(k) + ": malformed");
    in.skip_line();
    add_polygon(path, poly, static_cast<std::size_t>(k), m);
  }
  return m;
}

// ---- PLY ----------------------------------------------------------------------------
enum class PlyType { i8, u8, i16, u16, i32, u32, f32, f64 };
PlyType ply_type(const std::string& path, const std::string& t) {
  if (t == "char" || t == "int8") return PlyType::i8;
  if (t == "uchar" || t == "uint8") return PlyType::u8;
  if (t == "short" || t == "int16") return PlyType::i16;
  if (t == "ushort" || t == "uint16") return PlyType::u16;
  if (t == "int" || t == "int32") return PlyType::i32;
  if (t == "uint" || t == "uint32") return PlyType::u32;
  if (t == "float" || t == "float32") return PlyType::f32;
  if (t == "double" || t == "float64") return PlyType::f64;
  fail(path, "unknown PLY type '" + t + "'");
}
std::size_t ply_size(PlyType t) {
  switch (t) {
    case PlyType::i8: case PlyType::u8: return 1;
    case PlyType::i16: case PlyType::u16: return 2;
    case PlyType::i32: case PlyType::u32: case PlyType::f32: return 4;
    case PlyType::f64: return 8;
  }
  return 4;
}
struct PlyProp {
  std::string name;
  bool list = false;
  PlyType count = PlyType::u8, value = PlyType::f32;
};
struct PlyElem {
  std::string name;
  long long n = 0;
  std::vector<PlyProp> props;
};

class PlyBody {
 public:
  PlyBody(const std::string& path, const std::string& data, std::size_t pos, int format)
      : path_(path), d_(data), pos_(pos), format_(format) {}
  double get(PlyType t) {
    if (format_ == 0) {
      while (pos_ < d_.size() && std::isspace(static_cast<unsigned char>(d_[pos_]))) ++pos_;
      if (pos_ >= d_.size()) fail(path_, "file ends early");
      const char* r = d_.c_str() + pos_;
      double v;
      if (!parse_number(r, d_.c_str() + d_.size(), v)) fail(path_, "malformed value in the PLY body");
      pos_ = static_cast<std::size_t>(r - d_.c_str());
      return v;
    }
    const std::size_t sz = ply_size(t);
    if (pos_ + sz > d_.size()) fail(path_, "file ends early");
    unsigned char b[8];
    std::memcpy(b, d_.data() + pos_, sz);
    pos_ += sz;
    if (format_ == 2) std::reverse(b, b + sz);  // big endian on a little-endian host
    switch (t) {
      case PlyType::i8: { std::int8_t v; std::memcpy(&v, b, 1); return v; }
      case PlyType::u8: return b[0];
      case PlyType::i16: { std::int16_t v; std::memcpy(&v, b, 2); return v; }
      case PlyType::u16: { std::uint16_t v; std::memcpy(&v, b, 2); return v; }
      case PlyType::i32: { std::int32_t v; std::memcpy(&v, b, 4); return v; }
      case PlyType::u32: { std::uint32_t v; std::memcpy(&v, b, 4); return v; }
      case PlyType::f32: { float v; std::memcpy(&v, b, 4); return v; }
      case PlyType::f64: { double v; std::memcpy(&v, b, 8); return v; }
    }
    return 0;
  }

 private:
  const std::string& path_;
  const std::string& d_;
  std::size_t pos_;
  int format_;  // 0 ascii, 1 binary little endian, 2 binary big endian
};

TriangleMesh read_ply(const std::string& path, const std::string& data) {
  const std::size_t hend = data.find("end_header");
  if (data.compare(0, 3, "ply") != 0 || hend == std::string::npos) fail(path, "not a PLY file (bad header)");
  std::istringstream hs(data.substr(0, hend));
  std::string line;
  int format = -1;
  std::vector<PlyElem> elems;
  while (std::getline(hs, line)) {
    std::istringstream ls(line);
    std::string w;
    ls >> w;
    if (w == "format") {
      std::string f;
      ls >> f;
      format = f == "ascii" ? 0 : f == "binary_little_endian" ? 1 : f == "binary_big_endian" ? 2 : -1;
      if (format < 0) fail(path, "unknown PLY format '" + f + "'");
    } else if (w == "element") {
      PlyElem e;
      ls >> e.name >> e.n;
      elems.push_back(e);
    } else if (w == "property") {
      if (elems.empty()) fail(path, "PLY property before any element");
      PlyProp p;
      std::string t;
      ls >> t;
      if (t == "list") {
        std::string ct, vt;
        ls >> ct >> vt >> p.name;
        p.list = true;
        p.count = ply_type(path, ct);
        p.value = ply_type(path, vt);
      } else {
        p.value = ply_type(path, t);
        ls >> p.name;
      }
      elems.back().props.push_back(p);
    }
  }
  if (format < 0) fail(path, "PLY header has no format line");
  std::size_t body = data.find('\n', hend);
  body = body == std::string::npos ? data.size() : body + 1;
  PlyBody in(path, data, body, format);
  TriangleMesh m;
  std::vector<long long> poly;
  for (const auto& e : elems) {
    int ix = -1, iy = -1, iz = -1, ifc = -1;
    for (std::size_t k = 0; k < e.props.size(); ++k) {
      const auto& nm = e.props[k].name;
      if (nm == "x") ix = static_cast<int>(k);
      if (nm == "y") iy = static_cast<int>(k);
      if (nm == "z") iz = static_cast<int>(k);
      if (e.props[k].list && (nm == "vertex_indices" || nm == "vertex_index")) ifc = static_cast<int>(k);
    }
    const bool vertex = e.name == "vertex", face = e.name == "face";
    if (vertex && (ix < 0 || iy < 0 || iz < 0)) fail(path, "PLY vertex element lacks x, y or z");
    // Reserve what the header announces (bounded: the body may be shorter than it says).
    if (vertex) m.V.reserve(m.V.size() + static_cast<std::size_t>(std::min<long long>(e.n, data.size() / 3)));
    if (face) m.F.reserve(m.F.size() + static_cast<std::size_t>(std::min<long long>(e.n, data.size() / 4)));
    for (long long r = 0; r < e.n; ++r) {
      double c[3] = {0, 0, 0};
      for (std::size_t k = 0; k < e.props.size(); ++k) {
        const auto& p = e.props[k];
        if (p.list) {
          const double cnt = in.get(p.count);
          if (cnt < 0 || cnt > 1e6) fail(path, "bad list length in PLY element " + e.name);
          poly.resize(static_cast<std::size_t>(cnt));
          for (auto& i : poly) i = static_cast<long long>(in.get(p.value));
          if (face && static_cast<int>(k) == ifc) add_polygon(path, poly, static_cast<std::size_t>(r), m);
        } else {
          const double v = in.get(p.value);
          if (vertex) {
            if (static_cast<int>(k) == ix) c[0] = v;
            if (static_cast<int>(k) == iy) c[1] = v;
            if (static_cast<int>(k) == iz) c[2] = v;
          }
        }
      }
      if (vertex) m.V.emplace_back(c[0], c[1], c[2]);
    }
  }
  return m;
}

void put(std::string& out, const void* p, std::size_t n) { out.append(static_cast<const char*>(p), n); }

}  // namespace

TriangleMesh read_mesh(const std::string& path) {
  const std::string ext = lower_ext(path);
  if (ext != "obj" && ext != "off" && ext != "ply") fail(path, "unknown mesh format (expected .obj, .off or .ply)");
  const std::string data = read_all(path);
  TriangleMesh m = ext == "obj" ? read_obj(path, data) : ext == "off" ? read_off(path, data) : read_ply(path, data);
  validate(path, m);
  return m;
}

std::array<std::uint8_t, 3> cluster_colour(int id) {
  if (id < 0) return {128, 128, 128};
  // Golden-angle hues with alternating lightness: neighbours in id order look apart.
  const double h = std::fmod(0.11 + 0.6180339887498949 * id, 1.0) * 6.0;
  const double v = (id % 3 == 0) ? 0.95 : (id % 3 == 1) ? 0.8 : 0.65;
  const double s = (id % 2 == 0) ? 0.75 : 0.55;
  const int i = static_cast<int>(h);
  const double f = h - i, p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  double r, g, b;
  switch (i % 6) {
    case 0: r = v; g = t; b = p; break;
    case 1: r = q; g = v; b = p; break;
    case 2: r = p; g = v; b = t; break;
    case 3: r = p; g = q; b = v; break;
    case 4: r = t; g = p; b = v; break;
    default: r = v; g = p; b = q; break;
  }
  return {static_cast<std::uint8_t>(255 * r), static_cast<std::uint8_t>(255 * g), static_cast<std::uint8_t>(255 * b)};
}

void write_ply(const std::string& path, const TriangleMesh& mesh, const std::vector<int>& cluster,
               const std::vector<std::array<std::uint8_t, 3>>& colours) {
  const bool has_c = !cluster.empty(), has_rgb = !colours.empty();
  if ((has_c && cluster.size() != mesh.V.size()) || (has_rgb && colours.size() != mesh.V.size()))
    fail(path, "per-vertex data do not match the vertex count");
  std::ostringstream h;
  h << "ply\nformat binary_little_endian 1.0\ncomment written by meshseq\n";
  h << "element vertex " << mesh.V.size() << "\nproperty float x\nproperty float y\nproperty float z\n";
  if (has_rgb) h << "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  if (has_c) h << "property int cluster\n";
  h << "element face " << mesh.F.size() << "\nproperty list uchar int vertex_indices\nend_header\n";
  std::string out = h.str();
  out.reserve(out.size() + mesh.V.size() * 19 + mesh.F.size() * 13);
  for (std::size_t k = 0; k < mesh.V.size(); ++k) {
    const float xyz[3] = {static_cast<float>(mesh.V[k].x()), static_cast<float>(mesh.V[k].y()),
                          static_cast<float>(mesh.V[k].z())};
    put(out, xyz, sizeof xyz);
    if (has_rgb) put(out, colours[k].data(), 3);
    if (has_c) {
      const std::int32_t c = cluster[k];
      put(out, &c, 4);
    }
  }
  for (const auto& f : mesh.F) {
    const std::uint8_t three = 3;
    const std::int32_t idx[3] = {f[0], f[1], f[2]};
    put(out, &three, 1);
    put(out, idx, sizeof idx);
  }
  const std::string tmp = path + ".tmp";
  std::FILE* fp = std::fopen(tmp.c_str(), "wb");
  if (!fp) fail(path, std::string("cannot write (") + std::strerror(errno) + ")");
  const bool ok = std::fwrite(out.data(), 1, out.size(), fp) == out.size();
  const bool closed = std::fclose(fp) == 0;
  if (!ok || !closed || std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    fail(path, "write failed");
  }
}

}  // namespace meshseq
