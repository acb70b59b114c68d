// meshseq._core: the C++ core seen from Python, numpy arrays in and out.
// The algorithm lives in cpp/meshseq/; this file only converts.
#include <algorithm>
#include <memory>
#include <optional>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "meshseq/fit/horn.h"
#include "meshseq/fit/stretch_fit.h"
#include "meshseq/io/frame_cache.h"
#include "meshseq/io/mesh_io.h"
#include "meshseq/matching/decimate.h"
#include "meshseq/matching/projection.h"
#include "meshseq/matching/surface_patches.h"
#include "meshseq/remapping/remap.h"
#include "meshseq/io/sequence_input.h"
#include "meshseq/output/output_dir.h"
#include "meshseq/output/palette.h"
#include "meshseq/report/json_report.h"
#include "meshseq/segmentation/cluster_poses.h"
#include "meshseq/segmentation/segmenter.h"
#include "meshseq/segmentation/stride.h"
#include "meshseq/segmentation/surface_misfit.h"
#include "meshseq/segmentation/whole_sequence.h"
#include "meshseq/segmentation/thresholds.h"

namespace py = pybind11;
using namespace meshseq;

namespace {

using F64 = py::array_t<double, py::array::c_style | py::array::forcecast>;
using I32 = py::array_t<int, py::array::c_style | py::array::forcecast>;

std::vector<Eigen::Vector3d> to_points(const F64& a, const char* what) {
  if (a.ndim() != 2 || a.shape(1) != 3) throw std::invalid_argument(std::string(what) + " must be an (n, 3) array");
  std::vector<Eigen::Vector3d> out(static_cast<std::size_t>(a.shape(0)));
  auto r = a.unchecked<2>();
  for (py::ssize_t k = 0; k < a.shape(0); ++k) out[k] = {r(k, 0), r(k, 1), r(k, 2)};
  return out;
}

TriangleMesh to_mesh(const F64& V, const I32& F) {
  TriangleMesh m;
  m.V = to_points(V, "vertices");
  if (F.ndim() != 2 || F.shape(1) != 3) throw std::invalid_argument("triangles must be an (m, 3) array");
  auto r = F.unchecked<2>();
  const long long n = static_cast<long long>(m.V.size());
  m.F.resize(static_cast<std::size_t>(F.shape(0)));
  for (py::ssize_t k = 0; k < F.shape(0); ++k)
    for (int j = 0; j < 3; ++j) {
      const int i = r(k, j);
      if (i < 0 || i >= n) throw std::invalid_argument("triangle " + std::to_string(k) + " has vertex index out of range");
      m.F[k][j] = i;
    }
  return m;
}

py::dict palette_dict(const std::map<int, Rgb>& pal) {
  py::dict out;
  for (const auto& [id, rgb] : pal) out[py::int_(id)] = py::make_tuple(rgb[0], rgb[1], rgb[2]);
  return out;
}

py::array_t<double> from_points(const std::vector<Eigen::Vector3d>& P) {
  py::array_t<double> a({static_cast<py::ssize_t>(P.size()), static_cast<py::ssize_t>(3)});
  auto w = a.mutable_unchecked<2>();
  for (std::size_t k = 0; k < P.size(); ++k)
    for (int j = 0; j < 3; ++j) w(k, j) = P[k](j);
  return a;
}

py::array_t<double> from_matrix(const Eigen::Matrix3d& M) {
  py::array_t<double> a({3, 3});
  auto w = a.mutable_unchecked<2>();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) w(i, j) = M(i, j);
  return a;
}
py::array_t<double> from_vector(const Eigen::Vector3d& v) {
  py::array_t<double> a(3);
  auto w = a.mutable_unchecked<1>();
  for (int j = 0; j < 3; ++j) w(j) = v(j);
  return a;
}

FitSums sums_of_arrays(const F64& X, const F64& Y) {
  const auto x = to_points(X, "X"), y = to_points(Y, "Y");
  if (x.size() != y.size()) throw std::invalid_argument("X and Y must have the same length");
  FitSums S;
  for (std::size_t k = 0; k < x.size(); ++k) S.add(x[k], y[k]);
  return S;
}

py::dict motion_dict(const Motion& m) {
  py::dict d;
  d["rotation"] = from_matrix(m.R);
  d["translation"] = from_vector(m.b);
  d["linear"] = from_matrix(m.L);
  d["stretch"] = m.s;
  d["axis"] = from_vector(m.a);
  return d;
}

// A cluster kind as segmentation.json names it ('static', 'stretched', anything else rigid).
ClusterKind kind_named(const std::string& kind) {
  return kind == "static" ? ClusterKind::static_ : kind == "stretched" ? ClusterKind::stretched : ClusterKind::rigid;
}

}  // namespace

PYBIND11_MODULE(_core, mod) {
  mod.doc() = "meshseq C++ core: mesh I/O, Horn fits, segmentation, projection, remapping";
  py::register_exception<MeshError>(mod, "MeshError", PyExc_ValueError);
  mod.attr("MERGE_LIMIT") = kMergeLimit;

  mod.def(
      "read_mesh",
      [](const std::string& path) {
        TriangleMesh m;
        {
          py::gil_scoped_release nogil;
          m = read_mesh(path);
        }
        py::array_t<int> F({static_cast<py::ssize_t>(m.F.size()), static_cast<py::ssize_t>(3)});
        auto w = F.mutable_unchecked<2>();
        for (std::size_t k = 0; k < m.F.size(); ++k)
          for (int j = 0; j < 3; ++j) w(k, j) = m.F[k][j];
        return py::make_tuple(from_points(m.V), F);
      },
      py::arg("path"), "Read an OBJ, OFF or PLY mesh: (V (n,3) float64, F (m,3) int32). Raises MeshError.");

  mod.def("expand_inputs", &expand_inputs, py::arg("args"),
          "Mesh files of a sequence in frame order from files, directories and glob patterns.");

  py::class_<OutputDir>(mod, "OutputDir")
      .def(py::init<const std::string&>(), py::arg("out"))
      .def("path", &OutputDir::path, py::arg("name"))
      .def("commit", &OutputDir::commit)
      .def("discard", &OutputDir::discard);

  mod.def(
      "segmentation_json",
      [](const Segmenter& seg, const std::vector<std::size_t>& vertex_counts, const std::vector<std::string>& inputs,
         double diag, bool t_static_derived, bool t_transf_derived, const py::dict& thresholds,
         const std::string& extra, int stride, const std::string& stride_derived,
         const std::vector<int>& step_frames) {
        Report r;
        r.stride = stride;
        r.stride_derived = stride_derived;
        r.step_frames = step_frames;
        r.vertex_counts = vertex_counts;
        r.inputs = inputs;
        r.diag = diag;
        r.t_static_derived = t_static_derived;
        r.t_transf_derived = t_transf_derived;
        auto get = [&](const char* k) { return thresholds.contains(k) ? thresholds[k].cast<double>() : 0.0; };
        r.thresholds.t_static = get("t_static");
        r.thresholds.t_transf = get("t_transf");
        r.thresholds.noise = get("noise");
        r.thresholds.noise_factor = get("noise_factor");
        r.thresholds.vertex_steps = get("vertex_steps");
        r.thresholds.ring_p90 = get("ring_p90");
        r.thresholds.diag = diag;
        r.thresholds.samples = static_cast<std::size_t>(get("samples"));
        r.thresholds.moving_samples = static_cast<std::size_t>(get("moving_samples"));
        r.thresholds.temporal = get("temporal");
        r.thresholds.temporal_plain = get("temporal_plain");
        r.thresholds.temporal_samples = static_cast<std::size_t>(get("temporal_samples"));
        r.thresholds.registered = get("registered") != 0.0;
        r.extra = extra;
        return segmentation_json(seg, r);
      },
      py::arg("segmenter"), py::arg("vertex_counts"), py::arg("inputs"), py::arg("diag"), py::arg("t_static_derived"),
      py::arg("t_transf_derived"), py::arg("thresholds"), py::arg("extra") = "{}", py::arg("stride") = 1,
      py::arg("stride_derived") = "", py::arg("step_frames") = std::vector<int>{},
      "The segmentation.json document of a finished Segmenter; with a stride, step_frames gives the input "
      "frame each step starts at (steps + 1 entries), and every step index is written as that frame.");

  mod.def(
      "write_ply",
      [](const std::string& path, const F64& V, const I32& F, const I32& cluster,
         const py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>& colours) {
        const TriangleMesh m = to_mesh(V, F);
        std::vector<int> c(cluster.data(), cluster.data() + cluster.size());
        if (c.size() != m.V.size()) throw std::invalid_argument("cluster must have one entry per vertex");
        if (colours.ndim() != 2 || colours.shape(0) != static_cast<py::ssize_t>(m.V.size()) || colours.shape(1) != 3)
          throw std::invalid_argument("colours must be an (n, 3) uint8 array");
        std::vector<std::array<std::uint8_t, 3>> rgb(c.size());
        for (std::size_t k = 0; k < c.size(); ++k)
          for (int j = 0; j < 3; ++j) rgb[k][j] = colours.data()[3 * k + j];
        py::gil_scoped_release nogil;
        write_ply(path, m, c, rgb);
      },
      py::arg("path"), py::arg("vertices"), py::arg("triangles"), py::arg("cluster"), py::arg("colours"),
      "Write a binary PLY with per-vertex colours (n,3 uint8) and an int vertex property 'cluster'.");

  mod.def(
      "cluster_palette",
      [](const I32& F, const I32& labels, const std::optional<F64>& V) {
        std::vector<int> l(labels.data(), labels.data() + labels.size());
        if (F.ndim() != 2 || F.shape(1) != 3) throw std::invalid_argument("triangles must be an (m, 3) array");
        std::vector<std::array<int, 3>> tris;
        auto r = F.unchecked<2>();
        for (py::ssize_t k = 0; k < F.shape(0); ++k) {
          for (int j = 0; j < 3; ++j)
            if (r(k, j) < 0 || r(k, j) >= static_cast<int>(l.size()))
              throw std::invalid_argument("triangle index out of range");
          tris.push_back({r(k, 0), r(k, 1), r(k, 2)});
        }
        if (!V) return palette_dict(cluster_palette(Adjacency(l.size(), tris), l));
        TriangleMesh m{to_points(*V, "vertices"), std::move(tris)};
        if (m.V.size() != l.size()) throw std::invalid_argument("one label per vertex");
        return palette_dict(cluster_palette(Adjacency(m), l));  // vertices at one position as one
      },
      py::arg("triangles"), py::arg("labels"), py::arg("vertices") = py::none(),
      "Colour of each cluster id (dict id -> (r, g, b)), adjacent clusters apart (Kelly's 20 colours).");

  mod.def(
      "fit_rigid", [](const F64& X, const F64& Y) { return motion_dict(fit_rigid(sums_of_arrays(X, Y))); },
      py::arg("X"), py::arg("Y"), "Horn's best rigid motion Y ~ R X + t: dict rotation, translation.");
  mod.def(
      "fit_stretch", [](const F64& X, const F64& Y) { return motion_dict(fit_stretch(sums_of_arrays(X, Y))); },
      py::arg("X"), py::arg("Y"), "Best uniaxial stretch Y ~ R (I + (s-1) a a^T)(X - c) + ...: dict.");

  // Every k-th frame (segmentation/stride.h): Python runs the segmentations, these decide.
  mod.def("stride_frames", &stride_frames, py::arg("n"), py::arg("k"),
          "The frames stride k keeps of a sequence of n: 0, k, 2k, ... and the last.");
  mod.def("strides", &strides, py::arg("n"), "1, 2, 4, ...: every stride leaving at least 4 steps of n frames.");
  {
    // frame_at(k) -> (n, 3) vertices of input frame k, called from C++.
    auto frames_of = [](const py::function& frame_at) -> FrameVertices {
      return [frame_at](std::size_t k) { return to_points(frame_at(k).cast<F64>(), "frame vertices"); };
    };
    auto gate_dict = [](const StrideGate& g) {
      py::dict d;
      d["try_strides"] = g.try_strides;
      d["seen"] = g.seen;
      d["over"] = g.over;
      d["longest"] = g.longest;
      return d;
    };
    // Frame-0 labels of each segmentation, and the kind (as segmentation.json names it) of each
    // of its final clusters.
    auto labels_of = [](const std::vector<I32>& labels) {
      std::vector<std::vector<int>> L;
      for (const auto& l : labels) L.emplace_back(l.data(), l.data() + l.size());
      return L;
    };
    auto kinds_of = [](const std::vector<std::map<int, std::string>>& kinds) {
      std::vector<std::map<int, ClusterKind>> K(kinds.size());
      for (std::size_t j = 0; j < kinds.size(); ++j)
        for (const auto& [id, kind] : kinds[j])
          K[j][id] = kind_named(kind);
      return K;
    };
    auto gate_of = [](const py::dict& d) {
      StrideGate g;
      g.try_strides = d["try_strides"].cast<bool>();
      g.seen = d["seen"].cast<double>();
      g.over = d["over"].cast<double>();
      g.longest = d["longest"].cast<int>();
      return g;
    };
    mod.def(
        "stride_gate",
        [=](const py::function& frame_at, std::size_t n, double t_static) {
          return gate_dict(strides_worth_trying(frames_of(frame_at), n, t_static));
        },
        py::arg("frame_at"), py::arg("n"), py::arg("t_static"),
        "Whether longer steps are worth trying: dict try_strides, seen, over, longest.");
    mod.def(
        "sequence_errors",
        [=](const py::function& frame_at, std::size_t n, const std::vector<I32>& labels,
            const std::vector<std::map<int, std::string>>& kinds) {
          return sequence_errors(frames_of(frame_at), n, labels_of(labels), kinds_of(kinds));
        },
        py::arg("frame_at"), py::arg("n"), py::arg("labels"), py::arg("kinds"),
        "Per segmentation (frame-0 labels, kind of each final cluster): mean squared residual a vertex "
        "of its clusters fitted from frame 0 to frames spread over the sequence.");
    mod.def(
        "pick_stride",
        [=](const py::dict& gate, std::size_t n, const std::vector<int>& ks, const std::vector<double>& errors,
            double diag) {
          const StrideChoice c = gate["try_strides"].cast<bool>() ? pick_stride(gate_of(gate), ks, errors, diag)
                                                                  : stride_without_tries(gate_of(gate), n);
          return py::make_tuple(c.k, c.how);
        },
        py::arg("gate"), py::arg("n"), py::arg("ks"), py::arg("errors"), py::arg("diag"),
        "(k, how): the smallest of ks within 2 x the best error; k = 1 when the gate says no tries.");
    mod.def(
        "pick_registered_stride",
        [](std::size_t n, const std::vector<int>& ks, const std::vector<double>& shares) {
          const StrideChoice c = ks.size() > 1 ? pick_registered_stride(ks, shares) : stride_without_tries({}, n);
          return py::make_tuple(c.k, c.how);
        },
        py::arg("n"), py::arg("ks"), py::arg("shares"),
        "(k, how) for a registered sequence of n frames: the smallest of ks (strides(n)) within 2 x the\n"
        "best SurfaceMisfit share; k = 1 when ks holds one stride only.");
    py::class_<SurfaceMisfit>(mod, "SurfaceMisfit",
                              "The error that chooses a registered sequence's stride "
                              "(meshseq/segmentation/surface_misfit.h).")
        .def(py::init([=](const std::vector<I32>& labels, const std::vector<std::map<int, std::string>>& kinds,
                          const F64& X0, double t_transf, int frames) {
               return new SurfaceMisfit(labels_of(labels), kinds_of(kinds), to_points(X0, "X0"), t_transf, frames);
             }),
             py::arg("labels"), py::arg("kinds"), py::arg("X0"), py::arg("t_transf"), py::arg("frames"),
             "labels: per segmentation, the final cluster of every frame-0 vertex; kinds: per segmentation,\n"
             "cluster id -> 'static' / 'stretched' / 'rigid'; X0 (n,3); t_transf in input units; frames: N - 1.")
        .def_property_readonly("frames", &SurfaceMisfit::frames, "The frames (1 .. N-1) add_frame takes, in order.")
        .def(
            "add_frame",
            [](SurfaceMisfit& m, const F64& X, const F64& V, const I32& F) {
              const auto x = to_points(X, "X");
              const TriangleMesh mesh = to_mesh(V, F);
              py::gil_scoped_release nogil;
              m.add_frame(x, mesh);
            },
            py::arg("X"), py::arg("V"), py::arg("F"),
            "X (n,3): the tracked positions at the frame of the frame-0 vertices; V, F: the frame's own mesh.")
        .def("errors", &SurfaceMisfit::errors, "Per segmentation: the share of vertex-frames left further than t_transf.");
  }

  mod.def(
      "project",
      [](const F64& V, const I32& F, const F64& Q, const std::string& mode) {
        const TriangleMesh m = to_mesh(V, F);
        const auto q = to_points(Q, "points");
        std::vector<Eigen::Vector3d> p;
        {
          py::gil_scoped_release nogil;
          if (mode == "closest") p = project_closest(m, q);
          else if (mode == "tangent") p = project_tangent(m, q);
          else throw std::invalid_argument("projection must be 'closest' or 'tangent'");
        }
        return from_points(p);
      },
      py::arg("vertices"), py::arg("triangles"), py::arg("points"), py::arg("mode") = "closest",
      "Project points onto the mesh: 'closest' point on its triangles (AABB tree) or onto the "
      "'tangent' plane of the nearest vertex (the paper's 3.2).");

  py::class_<SurfaceQueries>(mod, "SurfaceQueries",
                             "One AABB tree over a mesh's triangles, for repeated closest-point queries.")
      .def(py::init([](const F64& V, const I32& F) { return std::make_unique<SurfaceQueries>(to_mesh(V, F)); }),
           py::arg("vertices"), py::arg("triangles"))
      .def(
          "closest",
          [](const SurfaceQueries& s, const F64& Q, const std::optional<I32>& hints, unsigned threads) {
            const auto q = to_points(Q, "points");
            const std::vector<int> h = hints ? std::vector<int>(hints->data(), hints->data() + hints->size())
                                             : std::vector<int>{};
            ClosestPoints c;
            {
              py::gil_scoped_release nogil;
              c = s.closest(q, h, threads);
            }
            return py::make_tuple(from_points(c.points), from_points(c.normals),
                                  py::array_t<int>(c.faces.size(), c.faces.data()));
          },
          py::arg("points"), py::arg("hints") = std::nullopt, py::arg("threads") = 0,
          "(closest points on the triangles, unit normals of their triangles, triangle indices); "
          "hints: a triangle near each answer (a previous answer), where the search starts; the "
          "queries are shared among `threads` threads (0: one a core).")
      .def(
          "phong",
          [](const SurfaceQueries& s, const F64& P, const I32& faces) {
            const auto p = to_points(P, "points");
            const std::vector<int> f(faces.data(), faces.data() + faces.size());
            std::vector<Eigen::Vector3d> out;
            {
              py::gil_scoped_release nogil;
              out = s.phong(p, f);
            }
            return from_points(out);
          },
          py::arg("points"), py::arg("faces"),
          "Points on triangles `faces` (closest()'s answers) moved onto the mesh's Phong "
          "tessellation: the curved surface through its vertices and their tangent planes.");

  mod.def("frame_copy_root", [] { return frame_copy_root().string(); },
          "Where binary copies of frames go: the temporary folder, or ~/.cache when that is in memory.");
  mod.def("default_copy_budget", &default_copy_budget,
          "Bytes the frame copies may take: a quarter of the free space where they go.");

  mod.def(
      "surface_patches",
      [](const F64& V, const I32& F, const I32& centres, std::size_t k) {
        const TriangleMesh m = to_mesh(V, F);
        const std::vector<int> cs(centres.data(), centres.data() + centres.size());
        std::vector<std::vector<int>> rows;
        {
          py::gil_scoped_release nogil;
          rows = surface_patches(m, cs, k);
        }
        py::array_t<int> a({static_cast<py::ssize_t>(rows.size()), static_cast<py::ssize_t>(k)});
        for (std::size_t i = 0; i < rows.size(); ++i) std::copy(rows[i].begin(), rows[i].end(), a.mutable_data() + i * k);
        return a;
      },
      py::arg("vertices"), py::arg("triangles"), py::arg("centres"), py::arg("k"),
      "(#centres, k) int32: the k vertices nearest each centre along the mesh (Dijkstra over "
      "its edges), nearest first; -1 pads a component with fewer than k vertices.");

  mod.def(
      "decimate",
      [](const F64& V, const I32& F, std::size_t target, std::uint64_t seed) {
        const TriangleMesh m = to_mesh(V, F);
        Decimated d;
        {
          py::gil_scoped_release nogil;
          d = decimate(m, target, seed);
        }
        py::array_t<int> Fo({static_cast<py::ssize_t>(d.mesh.F.size()), static_cast<py::ssize_t>(3)});
        auto w = Fo.mutable_unchecked<2>();
        for (std::size_t k = 0; k < d.mesh.F.size(); ++k)
          for (int j = 0; j < 3; ++j) w(k, j) = d.mesh.F[k][j];
        return py::make_tuple(from_points(d.mesh.V), Fo, py::array_t<int>(d.original.size(), d.original.data()));
      },
      py::arg("vertices"), py::arg("triangles"), py::arg("target"), py::arg("seed") = 0,
      "Edge-collapse decimation to about `target` vertices keeping original vertices: (V, F, original index).");

  mod.def(
      "remap_labels",
      [](const F64& V, const I32& F, const I32& tracked, const I32& labels0, std::size_t min_piece) {
        const TriangleMesh m = to_mesh(V, F);
        std::vector<int> t(tracked.data(), tracked.data() + tracked.size());
        std::vector<int> l(labels0.data(), labels0.data() + labels0.size());
        RemapStats st;
        std::vector<int> out;
        {
          py::gil_scoped_release nogil;
          out = remap_labels(m, t, l, &st, min_piece);
        }
        py::dict s;
        s["matched"] = st.matched;
        s["voted"] = st.voted;
        s["nearest"] = st.nearest;
        s["rejoined"] = st.rejoined;
        return py::make_tuple(py::array_t<int>(out.size(), out.data()), s);
      },
      py::arg("vertices"), py::arg("triangles"), py::arg("tracked"), py::arg("labels0"), py::arg("min_piece") = 0,
      "Labels of a frame's vertices from the frame-0 labels and the tracking (paper 4.6): "
      "(labels, {matched, voted, nearest, rejoined}); min_piece > 0: cut-off pieces of a label under it "
      "rejoin their neighbours (meshseq/remapping/remap.h).");

  py::class_<ClusterPoses>(mod, "ClusterPoses",
                           "The final clusters' motions onto a frame's own surface, and where they carry the "
                           "frame-0 vertices (meshseq/segmentation/cluster_poses.h).")
      .def(py::init([](const I32& labels, const std::map<int, std::string>& kinds, const F64& X0) {
             std::map<int, ClusterKind> k;
             for (const auto& [id, kind] : kinds) k[id] = kind_named(kind);
             return std::make_unique<ClusterPoses>(std::vector<int>(labels.data(), labels.data() + labels.size()), k,
                                                   to_points(X0, "X0"));
           }),
           py::arg("labels"), py::arg("kinds"), py::arg("X0"),
           "labels: the final cluster of every frame-0 vertex; kinds: cluster id -> 'static' / 'stretched' / "
           "'rigid'; X0 (n,3): frame 0's vertices.")
      .def(
          "track",
          [](const ClusterPoses& p, const F64& X, const F64& V, const I32& F) {
            const auto x = to_points(X, "X");
            const TriangleMesh mesh = to_mesh(V, F);
            ClusterPoses::Frame f;
            {
              py::gil_scoped_release nogil;
              f = p.at(mesh, x);
            }
            py::dict agreement;
            for (const auto& [id, pose] : f.pose) agreement[py::int_(id)] = pose.agreement;
            return py::make_tuple(py::array_t<int>(f.track.size(), f.track.data()), agreement);
          },
          py::arg("X"), py::arg("V"), py::arg("F"),
          "X (n,3): the tracked positions at a frame of the frame-0 vertices (vertices of V); V, F: that "
          "frame's own mesh. Returns (track, agreement): the vertex of the frame each frame-0 vertex's "
          "cluster carries it to (remap_labels' tracked; the tracked one where the cluster's pose is not "
          "kept), and by cluster id the share of its posed vertices the tracking labels with it.");

  py::class_<Params>(mod, "Params")
      .def(py::init<>())
      .def_readwrite("t_static", &Params::t_static)
      .def_readwrite("t_transf", &Params::t_transf)
      .def_property(
          "error", [](const Params& p) { return to_string(p.error); },
          [](Params& p, const std::string& e) { p.error = parse_error_type(e); })
      .def_readwrite("neighbours", &Params::neighbours)
      .def_readwrite("min_cluster", &Params::min_cluster)
      .def_readwrite("relax_rounds", &Params::relax_rounds)
      .def_readwrite("merge_limit", &Params::merge_limit)
      .def_readwrite("splits", &Params::splits)
      .def("whole_sequence", &Params::whole_sequence,
           "Whether the whole-sequence stage runs: some relaxation, merge or split asked.");

  py::class_<ThresholdEstimator>(mod, "ThresholdEstimator")
      .def(py::init([](const F64& V, const I32& F, bool registered) {
             return new ThresholdEstimator(to_mesh(V, F), registered);
           }),
           py::arg("vertices"), py::arg("triangles"), py::arg("registered") = false,
           "Data-derived thresholds from frame 0 (V, F); registered: the steps come from a matching "
           "(adds the temporal estimate of its error, docs/method.md).")
      .def(
          "add_step",
          [](ThresholdEstimator& t, const F64& X, const F64& D) {
            const auto x = to_points(X, "X"), d = to_points(D, "D");
            py::gil_scoped_release nogil;
            t.add_step(x, d);
          },
          py::arg("X"), py::arg("D"))
      .def("estimate", [](const ThresholdEstimator& t) {
        const Thresholds r = t.estimate();
        py::dict d;
        d["t_static"] = r.t_static;
        d["t_transf"] = r.t_transf;
        d["noise"] = r.noise;
        d["noise_factor"] = r.noise_factor;
        d["sigma"] = r.sigma;
        d["vertex_steps"] = r.vertex_steps;
        d["ring_p90"] = r.ring_p90;
        d["diag"] = r.diag;
        d["samples"] = r.samples;
        d["moving_samples"] = r.moving_samples;
        d["temporal"] = r.temporal;
        d["temporal_plain"] = r.temporal_plain;
        d["temporal_samples"] = r.temporal_samples;
        d["registered"] = r.registered;
        return d;
      });

  mod.def(
      "finish_over_sequence",
      [](Segmenter& seg, const F64& X0, const py::function& positions, const py::function& steps,
         const py::object& progress, bool registered, double point_noise, const py::object& surfaces) {
        const PositionsPass pos = [&](const PointsUse& use) {
          for (const auto& X : positions()) use(to_points(X.cast<F64>(), "X"));
        };
        const StepsPass st = [&](const StepUse& use) {
          for (const auto& XD : steps()) {
            const auto t = XD.cast<py::tuple>();
            use(to_points(t[0].cast<F64>(), "X"), to_points(t[1].cast<F64>(), "D"));
          }
        };
        PassProgress pr;
        if (!progress.is_none()) pr = [&](const std::string& stage, int pass) { progress(stage, pass); };
        SurfacesPass su;
        if (!surfaces.is_none())
          su = [&](const std::vector<int>& frames, const SurfaceUse& use) {
            for (const auto& XVF : surfaces(frames)) {
              const auto t = XVF.cast<py::tuple>();
              use(to_points(t[0].cast<F64>(), "X"), to_mesh(t[1].cast<F64>(), t[2].cast<I32>()));
            }
          };
        return finish_over_sequence(seg, to_points(X0, "X0"), pos, st, pr, registered, point_noise, su).size();
      },
      py::arg("segmenter"), py::arg("X0"), py::arg("positions"), py::arg("steps"), py::arg("progress") = py::none(),
      py::arg("registered") = false, py::arg("point_noise") = 0.0, py::arg("surfaces") = py::none(),
      "After the last step: kinds over the sequence, boundary relaxation, whole-sequence merges and\n"
      "splits of parts, then motions refitted (meshseq/segmentation/whole_sequence.h).\n"
      "positions() iterates the (n,3) positions of the frame-0 vertices at frames 1..N-1; steps()\n"
      "the (X, D) of every step, as\n"
      "add_step took them; progress(stage, pass) is called after each pass; registered: the steps\n"
      "come from a matching (the relaxation then works on the steps); point_noise: sigma of the\n"
      "positions' noise (ThresholdEstimator's 'sigma'; 0: unknown); surfaces(frames) (registered only,\n"
      "may be None) iterates (X, V, F) for each of frames (a list, ascending, of 1..N-1): the\n"
      "positions as positions() gives them and the frame's own mesh, for the kind test on the\n"
      "surfaces. Returns the splits made.");

  py::class_<Segmenter>(mod, "Segmenter")
      .def(py::init([](const F64& V, const I32& F, const Params& p) { return new Segmenter(to_mesh(V, F), p); }),
           py::arg("vertices"), py::arg("triangles"), py::arg("params"))
      .def(
          "add_step",
          [](Segmenter& s, const F64& X, const F64& D) {
            const auto x = to_points(X, "X"), d = to_points(D, "D");
            py::gil_scoped_release nogil;
            s.add_step(x, d);
          },
          py::arg("X"), py::arg("D"),
          "Step i: X (n,3) positions at frame i of the frame-0 vertices, D (n,3) their displacements.")
      .def_property_readonly("steps", &Segmenter::steps)
      .def_property_readonly("params", &Segmenter::params)
      .def("labels", [](const Segmenter& s) { auto l = s.labels(); return py::array_t<int>(l.size(), l.data()); })
      .def("reconstruction_rmse", &Segmenter::reconstruction_rmse)
      .def("clusters", [](const Segmenter& s) {
        py::list out;
        for (const auto& r : s.clusters()) {
          if (r.size == 0) continue;  // made and merged away at the same step
          py::dict d;
          d["id"] = r.id;
          d["kind"] = to_string(r.kind);
          d["first_frame"] = r.first_frame;
          d["last_frame"] = r.last_frame;
          d["parent"] = r.parent < 0 ? py::object(py::none()) : py::object(py::int_(r.parent));
          d["size"] = r.size;
          d["alive"] = r.alive;
          py::list motions;
          for (const auto& sm : r.motions) {
            py::dict m = motion_dict(sm.motion);
            m["frame"] = sm.frame;
            m["kind"] = to_string(sm.kind);
            motions.append(m);
          }
          d["motions"] = motions;
          out.append(d);
        }
        return out;
      })
      .def("events", [](const Segmenter& s) {
        py::list out;
        for (const auto& e : s.events()) {
          py::dict d;
          d["frame"] = e.frame;
          d["cluster"] = e.cluster;
          if (e.type == Event::Type::created) {
            d["type"] = "created";
            d["parent"] = e.parent < 0 ? py::object(py::none()) : py::object(py::int_(e.parent));
            d["kind"] = to_string(e.kind);
          } else {
            d["type"] = "kind_change";
            d["from"] = to_string(e.before);
            d["kind"] = to_string(e.kind);
          }
          out.append(d);
        }
        return out;
      });
}
