// tpdm._tpdm: the library for Python (pybind11). A thin layer: NumPy arrays
// in and out (one copy of each), tpdm::Error as the exceptions of
// tpdm/_errors.py, options from keyword dictionaries checked by name, the GIL
// released while the library computes. The package tpdm/ wraps it.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <type_traits>

#include "tpdm/tpdm.hpp"

namespace py = pybind11;
using namespace tpdm;

namespace {

// ---- errors ------------------------------------------------------------------

const char* exception_name(ErrorCode code) {
  switch (code) {
    case ErrorCode::usage: return "UsageError";
    case ErrorCode::bad_input: return "InputError";
    case ErrorCode::output: return "OutputError";
    case ErrorCode::insufficient_memory: return "InsufficientMemoryError";
    case ErrorCode::internal: break;
  }
  return "Error";
}

[[noreturn]] void input_error(const std::string& message) { throw Error(ErrorCode::bad_input, message); }

// ---- meshes ------------------------------------------------------------------

// The array with its elements in the machine's byte order, and float16 as
// float64 (both exact; a copy, made only for those).
py::array native(const py::array& a) {
  const py::dtype t = a.dtype();
  if (t.kind() == 'f' && t.itemsize() == 2) return a.attr("astype")("float64");
  const char order = t.attr("byteorder").cast<std::string>().at(0);
  if (order == '=' || order == '|') return a;
  return a.attr("astype")(t.attr("newbyteorder")("="));
}

// f(T{}) for the array's element type T among the real types NumPy has a C
// type for (float64, float32, and the integers of 8 to 64 bits); false for
// any other (complex, bool, float128, object).
template <class F>
bool with_element_type(const py::dtype& t, F&& f) {
  const char kind = t.kind();
  const py::ssize_t size = t.itemsize();
  if (kind == 'f' && size == 8) return f(double{}), true;
  if (kind == 'f' && size == 4) return f(float{}), true;
  if (kind == 'i' && size == 1) return f(std::int8_t{}), true;
  if (kind == 'i' && size == 2) return f(std::int16_t{}), true;
  if (kind == 'i' && size == 4) return f(std::int32_t{}), true;
  if (kind == 'i' && size == 8) return f(std::int64_t{}), true;
  if (kind == 'u' && size == 1) return f(std::uint8_t{}), true;
  if (kind == 'u' && size == 2) return f(std::uint16_t{}), true;
  if (kind == 'u' && size == 4) return f(std::uint32_t{}), true;
  if (kind == 'u' && size == 8) return f(std::uint64_t{}), true;
  return false;
}

std::string shape_of(const py::array& a) {
  return py::str(py::tuple(py::cast(std::vector<py::ssize_t>(a.shape(), a.shape() + a.ndim()))));
}

// A mesh from arrays: V (n, 3) of floats or integers, F (m, 3) of integers,
// in any layout (strides) and byte order; copied once into the library's
// arrays, each value exactly (an integer coordinate beyond 2^53, which
// float64 would round, is an error), and checked.
Mesh mesh_from_arrays(const py::array& vertices, const py::array& faces) {
  if (vertices.ndim() != 2 || vertices.shape(1) != 3)
    input_error("vertices: expected an array of shape (n, 3), got " + shape_of(vertices));
  if (faces.ndim() != 2 || faces.shape(1) != 3) input_error("faces: expected an array of shape (m, 3), got " + shape_of(faces));
  const py::array v = native(vertices), f = native(faces);
  const std::string vt = py::str(vertices.dtype()), ft = py::str(faces.dtype());
  const auto real = [](const py::dtype& t) { return with_element_type(t, [](auto) {}); };
  if (!real(v.dtype()))
    input_error(v.dtype().kind() == 'f'
                    ? "vertices: dtype " + vt + " would be rounded to float64 (vertices.astype(numpy.float64) if that is meant)"
                    : "vertices: expected a float or integer dtype (float64, float32, int, uint), got " + vt);
  if (!real(f.dtype()) || f.dtype().kind() == 'f') input_error("faces: expected an integer dtype (int or uint), got " + ft);
  const std::size_t n = static_cast<std::size_t>(v.shape(0)), m = static_cast<std::size_t>(f.shape(0));
  if (n == 0) input_error("empty mesh: no vertices");
  if (m == 0) input_error("empty mesh: no faces");
  if (n >= (std::size_t{1} << 32)) input_error("vertices: more than 2^32 - 1");
  Mesh mesh;
  mesh.points.resize(n);
  static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 is three packed doubles");
  with_element_type(v.dtype(), [&](auto zero) {
    using T = decltype(zero);
    if constexpr (std::is_same_v<T, double>)
      if (v.flags() & py::array::c_style) {
        std::memcpy(static_cast<void*>(mesh.points.data()), v.data(), n * 3 * sizeof(double));
        return;
      }
    const auto a = v.unchecked<T, 2>();
    for (std::size_t i = 0; i < n; ++i)
      for (int k = 0; k < 3; ++k) {
        const T x = a(static_cast<py::ssize_t>(i), k);
        if constexpr (std::is_integral_v<T> && sizeof(T) == 8) {
          bool exact = x <= T{1} << 53;
          if constexpr (std::is_signed_v<T>) exact = exact && x >= -(T{1} << 53);
          if (!exact)
            input_error("vertices: row " + std::to_string(i) + " has the integer coordinate " + std::to_string(x) +
                        ", which float64 cannot hold exactly");
        }
        mesh.points[i][k] = static_cast<double>(x);
      }
  });
  for (std::size_t i = 0; i < n; ++i)
    if (!mesh.points[i].allFinite()) input_error("vertices: row " + std::to_string(i) + " is not finite");
  mesh.triangles.resize(m);
  with_element_type(f.dtype(), [&](auto zero) {
    using T = decltype(zero);
    if constexpr (std::is_integral_v<T>) {
      const auto a = f.unchecked<T, 2>();
      for (std::size_t t = 0; t < m; ++t)
        for (int k = 0; k < 3; ++k) {
          const T x = a(static_cast<py::ssize_t>(t), k);
          bool negative = false;
          if constexpr (std::is_signed_v<T>) negative = x < 0;
          if (negative || static_cast<std::uint64_t>(x) >= n)
            input_error("faces: row " + std::to_string(t) + " has vertex index " + std::to_string(x) + " out of range [0, " +
                        std::to_string(n) + ")");
          mesh.triangles[t][static_cast<std::size_t>(k)] = static_cast<Index>(x);
        }
    }
  });
  Vec3 lo = mesh.points[0], hi = lo;
  for (const Vec3& p : mesh.points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  if (!(hi - lo).allFinite()) input_error("vertices: coordinates span more than the largest double");
  return mesh;
}

py::array_t<double> vertices_of(const Mesh& m) {
  py::array_t<double> v({static_cast<py::ssize_t>(m.points.size()), py::ssize_t{3}});
  std::memcpy(v.mutable_data(), static_cast<const void*>(m.points.data()), m.points.size() * 3 * sizeof(double));
  return v;
}

py::array_t<std::int32_t> faces_of(const Mesh& m) {
  py::array_t<std::int32_t> f({static_cast<py::ssize_t>(m.triangles.size()), py::ssize_t{3}});
  std::int32_t* out = f.mutable_data();
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) out[3 * t + static_cast<std::size_t>(k)] = static_cast<std::int32_t>(m.triangles[t][static_cast<std::size_t>(k)]);
  return f;
}

py::array_t<double> array_of(const std::vector<double>& x) {
  py::array_t<double> a(static_cast<py::ssize_t>(x.size()));
  std::memcpy(a.mutable_data(), x.data(), x.size() * sizeof(double));
  return a;
}

// A mesh held by Python, with where it came from (for the JSON's "file").
struct PyMesh {
  Mesh mesh;
  std::string file;
  std::vector<std::string> warnings;  // of reading
};

// ---- options -----------------------------------------------------------------

// Keyword options named after the command's long options ("radius_ratio" for
// --radius-ratio); an unknown name is a TypeError that names it.
PairOptions options_from(const py::dict& kw, bool& details_asked) {
  PairOptions o;
  o.compare.details = true;  // the module's results carry the per-vertex weights and distances
  details_asked = false;
  const std::vector<std::string> known = {
      "radius_ratio", "epsilon_ratio", "anisotropy_threshold", "weight_min", "weight_max", "roughness_low",
      "roughness_high", "minkowski_p", "score_a", "score_b", "local_percentile", "axis_aligned_box",
      "no_border_compensation", "no_component_fix", "weld", "metrics", "samples_per_face", "seed", "threads",
      "per_vertex", "format", "stream_limit", "msdm2_scales", "msdm2_radius", "msdm2_radius_step",
      "msdm2_neighbourhood", "msdm2_structure_weight", "msdm2_pooling", "msdm2_barycentric", "msdm2_both_directions", "fmpd_exponent",
      "fmpd_slope", "fmpd_floor", "fmpd_ceiling", "fmpd_ceiling_factor", "fmpd_scale"};
  for (const auto& [key_obj, value] : kw) {
    const std::string key = py::cast<std::string>(key_obj);
    CompareOptions& c = o.compare;
    if (key == "radius_ratio") c.radius_ratio = py::cast<double>(value);
    else if (key == "epsilon_ratio") c.epsilon_ratio = py::cast<double>(value);
    else if (key == "anisotropy_threshold") c.anisotropy_threshold = py::cast<double>(value);
    else if (key == "weight_min") c.weight_min = py::cast<double>(value);
    else if (key == "weight_max") c.weight_max = py::cast<double>(value);
    else if (key == "roughness_low") c.low_percentile = py::cast<double>(value);
    else if (key == "roughness_high") c.high_percentile = py::cast<double>(value);
    else if (key == "minkowski_p") c.minkowski_p = py::cast<double>(value);
    else if (key == "score_a") c.score_a = py::cast<double>(value);
    else if (key == "score_b") c.score_b = py::cast<double>(value);
    else if (key == "local_percentile") c.local_percentile = py::cast<double>(value);
    else if (key == "axis_aligned_box") c.box = py::cast<bool>(value) ? BoxKind::axis_aligned : BoxKind::principal;
    else if (key == "no_border_compensation") c.compensate_borders = !py::cast<bool>(value);
    else if (key == "no_component_fix") c.fix_components = !py::cast<bool>(value);
    else if (key == "weld") c.weld = py::cast<bool>(value);
    else if (key == "per_vertex") details_asked = py::cast<bool>(value);
    else if (key == "msdm2_scales") o.msdm2.scales = py::cast<int>(value);
    else if (key == "msdm2_radius") o.msdm2.radius_first = py::cast<double>(value);
    else if (key == "msdm2_radius_step") o.msdm2.radius_step = py::cast<double>(value);
    else if (key == "msdm2_neighbourhood") o.msdm2.neighbourhood_factor = py::cast<double>(value);
    else if (key == "msdm2_structure_weight") o.msdm2.structure_weight = py::cast<double>(value);
    else if (key == "msdm2_pooling") o.msdm2.pooling_exponent = py::cast<double>(value);
    else if (key == "msdm2_barycentric") o.msdm2.barycentric = py::cast<bool>(value);
    else if (key == "msdm2_both_directions") o.msdm2.both_directions = py::cast<bool>(value);
    else if (key == "fmpd_exponent") o.fmpd.exponent = py::cast<double>(value);
    else if (key == "fmpd_slope") o.fmpd.slope = py::cast<double>(value);
    else if (key == "fmpd_floor") o.fmpd.floor = py::cast<double>(value);
    else if (key == "fmpd_ceiling") o.fmpd.ceiling = py::cast<double>(value);
    else if (key == "fmpd_ceiling_factor") o.fmpd.ceiling_factor = py::cast<double>(value);
    else if (key == "fmpd_scale") o.fmpd.scale = py::cast<double>(value);
    else if (key == "metrics") {
      std::string list;
      if (py::isinstance<py::str>(value)) list = py::cast<std::string>(value);
      else
        for (const auto& m : value) list += (list.empty() ? "" : ",") + py::cast<std::string>(m);
      o.metrics = parse_metrics(list);
    } else if (key == "samples_per_face") {
      const long long k = py::cast<long long>(value);
      if (k < 0 || k > 1000) throw Error(ErrorCode::usage, "samples_per_face must be in [0, 1000]");
      o.sampling.samples_per_face = static_cast<int>(k);
    } else if (key == "seed") o.sampling.seed = py::cast<std::uint64_t>(value);
    else if (key == "threads") {  // applied around the call by the package (tpdm/__init__.py)
      const long long t = py::cast<long long>(value);
      if (t < 0 || t > 1024) throw Error(ErrorCode::usage, "threads must be in [0, 1024]");
    } else if (key == "format") {
      if (!value.is_none()) {
        const auto f = parse_format_name(py::cast<std::string>(value));
        if (!f) throw Error(ErrorCode::usage, "format must be off, obj, ply or stl");
        o.read.format = f;
      }
    } else if (key == "stream_limit") o.read.stream_limit = py::cast<std::size_t>(value);
    else throw py::type_error("unexpected keyword argument '" + key + "'" + did_you_mean(key, known));
  }
  validate(o.compare);
  validate(o.msdm2);
  validate(o.fmpd);
  return o;
}

// ---- results -----------------------------------------------------------------

// One comparison's result, with what its JSON needs.
struct Record {
  PairResult result;
  PairOptions options;
  bool per_vertex = false;  // the JSON's statistics of distances (tpdm compare --per-vertex)
  int threads = 0;

  std::string json(int indent) const {
    PairResult r = result;
    if (!per_vertex) r.distance_summary.reset();
    return compare_json(r, options, threads, indent);
  }
};

Record record_of(PairResult r, const PairOptions& o, bool per_vertex) {
  Record rec{std::move(r), o, per_vertex, thread_count()};
  return rec;
}

py::dict distances_dict(const SurfaceDistance& d) {
  auto one = [](const OneSidedDistance& s) {
    py::dict x;
    x["hausdorff"] = s.hausdorff;
    x["rms"] = s.rms;
    x["mean"] = s.mean;
    x["samples"] = s.samples;
    return x;
  };
  py::dict out;
  out["reference_to_distorted"] = one(d.ab);
  out["distorted_to_reference"] = one(d.ba);
  out["hausdorff"] = d.hausdorff;
  out["hausdorff_relative"] = d.hausdorff / d.diagonal;
  out["rms"] = d.rms;
  out["rms_relative"] = d.rms / d.diagonal;
  out["mrms"] = d.mrms;
  out["mrms_relative"] = d.mrms / d.diagonal;
  out["diagonal"] = d.diagonal;
  return out;
}

// A reference prepared for many comparisons (and its mesh, which it refers to).
struct PyPrepared {
  std::shared_ptr<const PyMesh> mesh;
  PairOptions options;
  bool per_vertex = false;
  std::unique_ptr<PairReference> reference;
};

// `held` (may be null): ref's, made with o.
PairResult compare_meshes(const PyMesh& ref, const PyMesh& dist, const PairOptions& o, const PairReference* held) {
  PairResult r;
  {
    py::gil_scoped_release release;
    r = held ? held->compare(dist.mesh) : compare_pair(ref.mesh, dist.mesh, o);
  }
  r.reference = {ref.file, ref.mesh.vertex_count(), ref.mesh.triangle_count()};
  r.distorted = {dist.file, dist.mesh.vertex_count(), dist.mesh.triangle_count()};
  std::vector<std::string> w = ref.warnings;
  w.insert(w.end(), dist.warnings.begin(), dist.warnings.end());
  for (const std::string& x : r.warnings)
    if (std::find(w.begin(), w.end(), x) == w.end()) w.push_back(x);
  r.warnings = w;
  return r;
}

// ---- batches (Dask workers) --------------------------------------------------

// A reference read and prepared by path, for the rows of a batch on a worker.
struct FileReference {
  std::string path;
  PairOptions options;
  ReadReport report;
  std::unique_ptr<Mesh> mesh;
  std::unique_ptr<PairReference> reference;  // of mesh
  std::string error;  // reading or preparing failed: every row of it says so
  ErrorCode code = ErrorCode::internal;
};

}  // namespace

PYBIND11_MODULE(_tpdm, m) {
  m.doc() = "tpdm's library (the package tpdm wraps it)";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const Error& e) {
      const py::object cls = py::module_::import("tpdm._errors").attr(exception_name(e.code()));
      PyErr_SetString(cls.ptr(), e.what());
    } catch (const std::bad_alloc&) {
      const py::object cls = py::module_::import("tpdm._errors").attr("InsufficientMemoryError");
      PyErr_SetString(cls.ptr(), "out of memory");
    }
  });

  m.def("version", [] { return std::string(version()); });
  m.def("set_thread_count", [](int n) {
    if (n < 0 || n > 1024) throw Error(ErrorCode::usage, "threads must be in [0, 1024]");
    set_thread_count(n);
  });
  m.def("thread_count", [] { return thread_count(); });
  m.def("write_text", [](const std::string& path, const std::string& text) {
    py::gil_scoped_release release;
    write_file_atomic(path, text);
  }, "Writes text to a file atomically (the old file stays on a failure); '-' is standard output.");

  py::class_<PyMesh, std::shared_ptr<PyMesh>>(m, "Mesh")
      .def_static(
          "from_arrays",
          [](const py::array& v, const py::array& f, const std::string& name) {
            auto out = std::make_shared<PyMesh>();
            out->mesh = mesh_from_arrays(v, f);
            out->file = name;
            return out;
          },
          py::arg("vertices"), py::arg("faces"), py::arg("name") = "<arrays>")
      .def_static(
          "read",
          [](const std::string& path, const py::object& format, std::size_t stream_limit) {
            auto out = std::make_shared<PyMesh>();
            ReadOptions o;
            if (!format.is_none()) {
              o.format = parse_format_name(py::cast<std::string>(format));
              if (!o.format) throw Error(ErrorCode::usage, "format must be off, obj, ply or stl");
            }
            o.stream_limit = stream_limit;
            ReadReport report;
            {
              py::gil_scoped_release release;
              out->mesh = read_mesh(path, &report, o);
            }
            out->file = path == "-" ? "standard input" : path;
            out->warnings = report.warnings;
            return out;
          },
          py::arg("path"), py::arg("format") = py::none(), py::arg("stream_limit") = std::size_t{4} << 30)
      .def_property_readonly("vertices", [](const PyMesh& s) { return vertices_of(s.mesh); })
      .def_property_readonly("faces", [](const PyMesh& s) { return faces_of(s.mesh); })
      .def_readonly("file", &PyMesh::file)
      .def_readonly("warnings", &PyMesh::warnings)
      .def(
          "write",
          [](const PyMesh& s, const std::string& path, bool binary, const py::object& format) {
            WriteOptions o{binary, std::nullopt};
            if (!format.is_none()) o.format = parse_format_name(py::cast<std::string>(format));
            py::gil_scoped_release release;
            write_mesh(s.mesh, path, o);
          },
          py::arg("path"), py::arg("binary") = true, py::arg("format") = py::none());

  py::class_<Record>(m, "Record")
      .def_property_readonly("tpdm", [](const Record& r) { return r.result.tpdm ? py::cast(r.result.tpdm->tpdm) : py::none(); })
      .def_property_readonly("score", [](const Record& r) { return r.result.tpdm ? py::cast(r.result.tpdm->score) : py::none(); })
      .def_property_readonly("ltpdm_p95", [](const Record& r) { return r.result.tpdm ? py::cast(r.result.tpdm->ltpdm_p95) : py::none(); })
      .def_property_readonly("ltpdm_max", [](const Record& r) { return r.result.tpdm ? py::cast(r.result.tpdm->ltpdm_max) : py::none(); })
      .def_property_readonly("radius", [](const Record& r) { return r.result.tpdm ? py::cast(r.result.tpdm->radius) : py::none(); })
      .def_property_readonly("epsilon", [](const Record& r) { return r.result.tpdm ? py::cast(r.result.tpdm->epsilon) : py::none(); })
      .def_property_readonly("misprojected", [](const Record& r) { return r.result.tpdm ? r.result.tpdm->misprojected : 0; })
      .def("per_vertex", [](const Record& r, const std::string& what) -> py::object {
        if (!r.result.tpdm) return py::none();
        const CompareResult& c = *r.result.tpdm;
        const std::vector<double>* a = what == "ltpdm" ? &c.ltpdm : what == "ltd" ? &c.ltd : what == "rw_gamma" ? &c.rw_gamma
                                     : what == "rw_kappa" ? &c.rw_kappa : what == "distance" ? &c.distance : nullptr;
        if (!a) throw py::value_error("no per-vertex array '" + what + "'");
        return array_of(*a);
      })
      .def_property_readonly("msdm2", [](const Record& r) { return r.result.msdm2 ? py::cast(r.result.msdm2->msdm2) : py::none(); })
      .def_property_readonly("msdm2_reverse", [](const Record& r) {
        return r.result.msdm2 && !std::isnan(r.result.msdm2->reverse) ? py::cast(r.result.msdm2->reverse) : py::none();
      })
      .def_property_readonly("msdm2_symmetric", [](const Record& r) {
        return r.result.msdm2 && !std::isnan(r.result.msdm2->symmetric) ? py::cast(r.result.msdm2->symmetric) : py::none();
      })
      .def_property_readonly("fmpd", [](const Record& r) { return r.result.fmpd ? py::cast(r.result.fmpd->fmpd) : py::none(); })
      .def_property_readonly("fmpd_unclamped", [](const Record& r) { return r.result.fmpd ? py::cast(r.result.fmpd->unclamped) : py::none(); })
      .def("metric_per_vertex", [](const Record& r, const std::string& what) -> py::object {
        // MSDM2 per distorted vertex (MEPP2's map) and per reference vertex; FMPD's local roughness of each mesh.
        const std::vector<double>* a = nullptr;
        if (r.result.msdm2 && what == "msdm2") a = &r.result.msdm2->local;
        if (r.result.msdm2 && what == "msdm2_reverse" && !std::isnan(r.result.msdm2->reverse))
          a = &r.result.msdm2->local_reverse;
        if (r.result.fmpd && what == "roughness_reference") a = &r.result.fmpd->local_reference;
        if (r.result.fmpd && what == "roughness_distorted") a = &r.result.fmpd->local_distorted;
        return a ? py::object(array_of(*a)) : py::object(py::none());
      })
      .def_property_readonly("warnings", [](const Record& r) { return r.result.warnings; })
      .def_property_readonly("distances", [](const Record& r) { return r.result.distances ? py::object(distances_dict(*r.result.distances)) : py::none(); })
      .def("json", &Record::json, py::arg("indent") = -1);

  m.def(
      "compare",
      [](const std::shared_ptr<const PyMesh>& ref, const std::shared_ptr<const PyMesh>& dist, const py::dict& kw) {
        bool per_vertex = false;
        const PairOptions o = options_from(kw, per_vertex);
        return record_of(compare_meshes(*ref, *dist, o, nullptr), o, per_vertex);
      },
      py::arg("reference"), py::arg("distorted"), py::arg("options"));

  py::class_<PyPrepared>(m, "PreparedReference")
      .def(py::init([](const std::shared_ptr<const PyMesh>& ref, const py::dict& kw) {
             auto p = std::make_unique<PyPrepared>();
             p->mesh = ref;
             p->options = options_from(kw, p->per_vertex);
             {
               py::gil_scoped_release release;
               p->reference = std::make_unique<PairReference>(ref->mesh, p->options);
             }
             return p;
           }),
           py::arg("reference"), py::arg("options"))
      .def("compare", [](const PyPrepared& p, const std::shared_ptr<const PyMesh>& dist) {
        return record_of(compare_meshes(*p.mesh, *dist, p.options, p.reference.get()), p.options, p.per_vertex);
      });

  m.def(
      "curvature",
      [](const std::shared_ptr<const PyMesh>& mesh, double radius_ratio, bool axis_aligned_box, bool border_compensation) {
        CompareOptions o;
        o.radius_ratio = radius_ratio;
        validate(o);
        CurvatureField f;
        {
          py::gil_scoped_release release;
          f = curvature_tensors(mesh->mesh, radius_ratio * box_diagonal(mesh->mesh, axis_aligned_box ? BoxKind::axis_aligned : BoxKind::principal),
                                CurvatureOptions{border_compensation});
        }
        py::array_t<double> dmin({static_cast<py::ssize_t>(f.size()), py::ssize_t{3}}), dmax({static_cast<py::ssize_t>(f.size()), py::ssize_t{3}});
        std::memcpy(dmin.mutable_data(), static_cast<const void*>(f.dmin.data()), f.size() * 3 * sizeof(double));
        std::memcpy(dmax.mutable_data(), static_cast<const void*>(f.dmax.data()), f.size() * 3 * sizeof(double));
        return py::make_tuple(array_of(f.kmin), array_of(f.kmax), dmin, dmax);
      },
      py::arg("mesh"), py::arg("radius_ratio"), py::arg("axis_aligned_box"), py::arg("border_compensation"));

  m.def(
      "surface_distance",
      [](const std::shared_ptr<const PyMesh>& a, const std::shared_ptr<const PyMesh>& b, int samples_per_face, std::uint64_t seed) {
        if (samples_per_face < 0 || samples_per_face > 1000) throw Error(ErrorCode::usage, "samples_per_face must be in [0, 1000]");
        SurfaceDistance d;
        {
          py::gil_scoped_release release;
          d = surface_distance(a->mesh, b->mesh, SamplingOptions{samples_per_face, seed});
        }
        return distances_dict(d);
      },
      py::arg("a"), py::arg("b"), py::arg("samples_per_face"), py::arg("seed"));

  m.def(
      "degrade",
      [](const std::shared_ptr<const PyMesh>& mesh, const std::vector<py::dict>& steps) {
        std::vector<DistortionStep> chain;
        for (const py::dict& s : steps) {
          DistortionStep d{};
          const std::string kind = py::cast<std::string>(s["kind"]);
          auto get = [&](const char* k, auto fallback) { return s.contains(k) ? py::cast<decltype(fallback)>(s[k]) : fallback; };
          const std::string region = get("region", std::string("all")), direction = get("noise_direction", std::string("normal"));
          d.noise.region = d.taubin.region = region == "smooth" ? Region::smooth : region == "rough" ? Region::rough : Region::all;
          if (region != "all" && region != "smooth" && region != "rough") throw Error(ErrorCode::usage, "region must be all, smooth or rough");
          d.noise.direction = direction == "random" ? NoiseDirection::random : direction == "xyz" ? NoiseDirection::xyz : NoiseDirection::normal;
          d.noise.seed = get("seed", std::uint64_t{1});
          if (kind == "noise") {
            d.kind = DistortionStep::Kind::noise;
            d.noise.amplitude = py::cast<double>(s["value"]);
            if (!(d.noise.amplitude >= 0 && d.noise.amplitude <= 1)) throw Error(ErrorCode::usage, "noise must be in [0, 1]");
          } else if (kind == "taubin") {
            d.kind = DistortionStep::Kind::taubin;
            d.taubin.iterations = py::cast<int>(s["value"]);
            d.taubin.lambda = get("taubin_lambda", 0.5);
            d.taubin.mu = get("taubin_mu", -0.53);
            if (d.taubin.iterations < 0 || d.taubin.iterations > 100000) throw Error(ErrorCode::usage, "taubin must be in [0, 100000]");
            if (!(std::abs(d.taubin.lambda) <= 10 && std::abs(d.taubin.mu) <= 10)) throw Error(ErrorCode::usage, "Taubin factors must be in [-10, 10]");
          } else if (kind == "quantize") {
            d.kind = DistortionStep::Kind::quantize;
            d.bits = py::cast<int>(s["value"]);
            d.grid = get("quantize_grid", std::string("axis")) == "cube" ? QuantizeGrid::cube : QuantizeGrid::per_axis;
            if (d.bits < 1 || d.bits > 40) throw Error(ErrorCode::usage, "quantize must be in [1, 40]");
          } else if (kind == "simplify") {
            d.kind = DistortionStep::Kind::simplify;
            d.ratio = py::cast<double>(s["value"]);
            if (!(d.ratio > 0 && d.ratio <= 1)) throw Error(ErrorCode::usage, "simplify must be in (0, 1]");
          } else {
            throw Error(ErrorCode::usage, "unknown distortion '" + kind + "'");
          }
          chain.push_back(d);
        }
        auto out = std::make_shared<PyMesh>();
        {
          py::gil_scoped_release release;
          Mesh m2 = mesh->mesh;
          for (const DistortionStep& d : chain) m2 = apply(m2, d);
          for (const Vec3& p : m2.points)
            if (!p.allFinite()) throw Error(ErrorCode::usage, "the distortion made non-finite coordinates: choose smaller factors");
          out->mesh = std::move(m2);
        }
        out->file = "<degraded>";
        return out;
      },
      py::arg("mesh"), py::arg("steps"));

  m.def("score", [](double x, double a, double b) { return psychometric_score(x, a, b); }, py::arg("x"), py::arg("a"),
        py::arg("b"));

  // Pair tables and their rows, as tpdm batch writes them.
  m.def("read_pair_table", [](const std::string& path) {
    const PairTable t = read_pair_table(path);
    py::list rows;
    for (const PairRow& r : t.rows) rows.append(py::make_tuple(r.reference, r.distorted, r.extra, r.line));
    return py::make_tuple(t.extra_columns, rows);
  });
  m.def("pair_csv_header", [](const std::vector<std::string>& extra, const py::dict& kw) {
    bool pv = false;
    return pair_csv_header(extra, options_from(kw, pv).metrics);
  });
  // The CSV and JSON lines of a row that failed outside the library (a worker's own error).
  m.def("failed_row", [](const std::string& reference, const std::string& distorted, const std::vector<std::string>& extra,
                         const std::vector<std::string>& extra_columns, std::size_t line, const std::string& message,
                         const py::dict& kw) {
    bool pv = false;
    const std::vector<MetricKind> metrics = options_from(kw, pv).metrics;
    const PairRow row{reference, distorted, extra, line};
    PairResult r;
    r.error = message;
    r.reference = {reference, 0, 0};
    r.distorted = {distorted, 0, 0};
    return py::make_tuple(pair_csv_row(row, r, metrics), pair_json_line(row, extra_columns, r, metrics));
  });
  m.def("check_options", [](const py::dict& kw) {
    bool pv = false;
    options_from(kw, pv);
  });

  py::class_<FileReference>(m, "FileReference")
      .def(py::init([](const std::string& path, const py::dict& kw) {
             auto f = std::make_unique<FileReference>();
             bool pv = false;
             f->path = path;
             f->options = options_from(kw, pv);
             f->options.compare.details = false;  // batch rows keep no per-vertex arrays
             py::gil_scoped_release release;
             try {
               f->mesh = std::make_unique<Mesh>(read_mesh(path, &f->report, f->options.read));
               f->reference = std::make_unique<PairReference>(*f->mesh, f->options);
             } catch (const Error& e) {
               f->error = e.what();
               f->code = e.code();
             }
             return f;
           }),
           py::arg("path"), py::arg("options"))
      .def_property_readonly("vertices", [](const FileReference& f) { return f.mesh ? f.mesh->vertex_count() : std::size_t{0}; })
      .def("row", [](const FileReference& f, const std::string& distorted, const std::vector<std::string>& extra,
                     const std::vector<std::string>& extra_columns, std::size_t line) {
        // One row of tpdm batch: (its CSV line, its JSON line), the same text as the command's.
        const PairRow row{f.path, distorted, extra, line};
        PairResult r;
        {
          py::gil_scoped_release release;
          // The reference is already in memory: one row, as run_pairs runs it.
          if (f.error.empty()) {
            r = f.reference->compare_file(distorted, f.report.warnings);
          } else {  // every row of a reference that could not be read or prepared says so
            r.error = f.error;
            r.error_code = f.code;
            r.distorted = {distorted, 0, 0};
          }
          r.reference = {f.path, f.mesh ? f.mesh->vertex_count() : 0, f.mesh ? f.mesh->triangle_count() : 0};
        }
        return py::make_tuple(pair_csv_row(row, r, f.options.metrics), pair_json_line(row, extra_columns, r, f.options.metrics),
                              r.error.empty());
      });
}
