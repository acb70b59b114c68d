// Readers and writer on small hand-written files; each problem named with the file.
#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "meshseq/io/frame_cache.h"
#include "meshseq/io/mesh_io.h"
#include "meshseq/io/sequence_input.h"

using namespace meshseq;
namespace fs = std::filesystem;

namespace {
fs::path tmpdir() {
  static const fs::path d = [] {
    fs::path p = fs::temp_directory_path() / ("meshseq_io_test_" + std::to_string(::getpid()));
    fs::create_directories(p);
    return p;
  }();
  return d;
}
std::string write(const std::string& name, const std::string& text) {
  const fs::path p = tmpdir() / name;
  std::ofstream(p) << text;
  return p.string();
}
std::string error_of(const std::string& path) {
  try {
    read_mesh(path);
  } catch (const MeshError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("OBJ with a quad and slashes is read and triangulated", "[io]") {
  const auto p = write("quad.obj", "# quad\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1 4//1\n");
  const TriangleMesh m = read_mesh(p);
  REQUIRE(m.V.size() == 4);
  REQUIRE(m.F.size() == 2);
  CHECK(m.F[0] == std::array<int, 3>{0, 1, 2});
  CHECK(m.F[1] == std::array<int, 3>{0, 2, 3});
}

TEST_CASE("OFF and ASCII PLY give the same mesh; binary PLY round-trips", "[io]") {
  const auto off = write("t.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n3 0 1 3\n");
  const TriangleMesh a = read_mesh(off);
  CHECK(a.V.size() == 4);
  CHECK(a.F.size() == 3);
  const auto ply = write("t.ply",
                         "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float "
                         "z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 "
                         "0\n3 0 1 2\n");
  const TriangleMesh b = read_mesh(ply);
  CHECK(b.V.size() == 3);
  CHECK(b.F.size() == 1);
  const std::string out = (tmpdir() / "rt.ply").string();
  write_ply(out, a, {0, 1, 1, 2}, {});
  const TriangleMesh c = read_mesh(out);
  REQUIRE(c.V.size() == a.V.size());
  REQUIRE(c.F.size() == a.F.size());
  for (std::size_t k = 0; k < a.V.size(); ++k) CHECK((c.V[k] - a.V[k]).norm() < 1e-6);
  CHECK(!fs::exists(out + ".tmp"));
}

TEST_CASE("Numbers in every form strtod reads; OFF comments anywhere", "[io]") {
  // A '+' sign, exponents, hexadecimal, an underflow to zero, CRLF line ends, tabs, relative
  // face indices, and trailing values (w, colours) that are ignored.
  const auto obj = write("forms.obj",
                         "v +1.5e-3\t-2E+2 0x1p-2\r\nv .5 5. 1e-400 1.0\nv  -0.0  3 +7\nf 1/1/1 -2//2 3\n");
  const TriangleMesh a = read_mesh(obj);
  REQUIRE(a.V.size() == 3);
  CHECK(a.V[0] == Eigen::Vector3d(1.5e-3, -200.0, 0.25));
  CHECK(a.V[1] == Eigen::Vector3d(0.5, 5.0, 0.0));
  CHECK(a.V[2] == Eigen::Vector3d(-0.0, 3.0, 7.0));
  CHECK(a.V[0].x() == std::strtod("1.5e-3", nullptr));  // the same value, to the last bit
  REQUIRE(a.F.size() == 1);
  CHECK(a.F[0] == std::array<int, 3>{0, 1, 2});
  const auto off = write("comments.off",
                         "# made by hand\nOFF # the header\n3 1 0\n0.1 0 0 255 0 0\n# the second vertex\n"
                         "1 0 0\n0 1 +1e0\n# faces\n3 0 1 2 # one\n");
  const TriangleMesh b = read_mesh(off);
  REQUIRE(b.V.size() == 3);
  CHECK(b.V[0].x() == 0.1);
  CHECK(b.V[2].z() == 1.0);
  REQUIRE(b.F.size() == 1);
  CHECK(b.F[0] == std::array<int, 3>{0, 1, 2});
  CHECK(error_of(write("badnum.off", "OFF\n3 1 0\n0 0 0\n1 0x 0\n0 1 0\n3 0 1 2\n"))
            .find("vertex 1: malformed coordinate '0x'") != std::string::npos);
  CHECK(error_of(write("badface.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n")).find("line 4: malformed face") !=
        std::string::npos);
}

TEST_CASE("Bad files are refused with the file named", "[io]") {
  CHECK(error_of((tmpdir() / "missing.obj").string()).find("missing.obj: cannot open") != std::string::npos);
  CHECK(error_of(write("empty.obj", "# nothing\n")).find("empty mesh") != std::string::npos);
  CHECK(error_of(write("noface.obj", "v 0 0 0\nv 1 0 0\n")).find("no face") != std::string::npos);
  CHECK(error_of(write("nan.obj", "v 0 0 nan\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")).find("NaN") != std::string::npos);
  CHECK(error_of(write("range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n")).find("out of range") != std::string::npos);
  CHECK(error_of(write("short.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n")).find("short.off: file ends") != std::string::npos);
  CHECK(error_of(write("bad.ply", "ply\nformat weird 1.0\nend_header\n")).find("unknown PLY format") !=
        std::string::npos);
  CHECK(error_of(write("x.stl", "solid\n")).find("unknown mesh format") != std::string::npos);
}

TEST_CASE("Directories are listed in natural order", "[io]") {
  const fs::path d = tmpdir() / "seq";
  fs::create_directories(d);
  for (const char* n : {"f10.obj", "f2.obj", "f1.obj", "notes.txt"}) std::ofstream(d / n) << "v 0 0 0\n";
  const auto files = expand_inputs({d.string()});
  REQUIRE(files.size() == 3);
  CHECK(fs::path(files[0]).filename() == "f1.obj");
  CHECK(fs::path(files[1]).filename() == "f2.obj");
  CHECK(fs::path(files[2]).filename() == "f10.obj");
  CHECK(natural_less("a9", "a10"));
  CHECK(!natural_less("a10", "a9"));
  CHECK_THROWS_AS(expand_inputs({(d / "*.ply").string()}), MeshError);
}

TEST_CASE("FrameCache parses a file once and reads its binary copy after", "[io]") {
  const auto a = write("cache_a.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  const auto b = write("cache_b.obj", "v 0 0 1\nv 1 0 1\nv 0 1 1\nf 1 2 3\n");
  const std::size_t one = 16 + 3 * sizeof(Eigen::Vector3d) + sizeof(std::array<int, 3>);
  fs::path folder;
  {
    FrameCache cache({a, b}, one);  // room for one copy
    CHECK(cache.get(0).V[1].x() == 1.0);
    CHECK(cache.copied_bytes() == one);
    CHECK(cache.get(1).V[0].z() == 1.0);
    CHECK(cache.copied_bytes() == one);  // over budget: not copied
    // Change both files: the copied frame is read from its copy, the other parsed again.
    std::ofstream(a) << "v 5 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    std::ofstream(b) << "v 0 0 2\nv 1 0 2\nv 0 1 2\nf 1 2 3\n";
    const TriangleMesh m = cache.get(0);
    CHECK(m.V[0].x() == 0.0);
    CHECK(m.F.size() == 1);
    CHECK(m.F[0][2] == 2);
    CHECK(cache.get(1).V[0].z() == 2.0);
    folder = cache.folder();
    CHECK(fs::exists(folder));
  }
  CHECK_FALSE(fs::exists(folder));  // the copies go with the cache
  FrameCache none({a}, 0);
  CHECK(none.get(0).V[0].x() == 5.0);
  CHECK(none.copied_bytes() == 0);
}
