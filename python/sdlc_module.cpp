// The Python module `sdlc`: the compiler on NumPy arrays. Every input becomes
// SDL text first (a Stack: name, text), which is parsed and compiled exactly
// as the command line does, so the module's meshes are the command line's,
// byte for byte. The GIL is released while parsing, compiling and writing.
#include <pybind11/eval.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <filesystem>
#include <memory>
#include <sstream>

#include "compiler/files.hpp"
#include "compiler/import/import.hpp"
#include "compiler/pipeline.hpp"
#include "grammar/parser.hpp"
#include "grammar/printer.hpp"
#include "runtime/mesh/mesh_io.hpp"

namespace py = pybind11;
using namespace sdl;

namespace {

// What the module compiles: SDL text and the name diagnostics give it, as
// `sdlc FILE` (FILE) or `sdlc SERIES --roi NAME` (SERIES#NAME) would.
struct Stack {
  Stack(std::string name_, std::string text_) : name(std::move(name_)), text(std::move(text_)) {}
  std::string name, text, units;
  double section_thickness = 0;  // from an importer, 0 when unknown
  py::list warnings;             // the importer's, as dictionaries
};

struct CompiledMesh {
  Mesh mesh;  // compacted: what the back ends write
  MeshReport report;
  py::list diagnostics;  // warnings and remarks of the compile
};

// ---------------------------------------------------------------- diagnostics

py::object location(const SourceRange& r) {
  if (!r.file) return py::none();
  LineCol b = r.file->line_col(r.span.begin), e = r.file->line_col(std::max(r.span.begin, r.span.end));
  py::dict d;
  d["file"] = r.file->name();
  d["line"] = b.line, d["column"] = b.column, d["end_line"] = e.line, d["end_column"] = e.column;
  return d;
}

py::list diagnostic_list(const std::vector<Diagnostic>& ds) {
  py::list out;
  for (const auto& d : ds) {
    py::dict x;
    x["code"] = std::string(diag_info(d.kind).code);
    x["severity"] = std::string(severity_name(d.severity));
    x["message"] = d.message;
    x["location"] = location(d.range);
    py::list notes;
    for (const auto& n : d.notes) {
      py::dict nd;
      nd["message"] = n.message;
      nd["location"] = location(n.range);
      notes.append(nd);
    }
    x["notes"] = notes;
    out.append(x);
  }
  return out;
}

// Raises sdlc.CompileError: the message is the diagnostics as the command
// line prints them, `.diagnostics` the structured list.
[[noreturn]] void raise_errors(const DiagnosticEngine& diags) {
  std::ostringstream text;
  print_text(text, diags.diagnostics());
  auto summary = summary_line(diags);
  std::string message = text.str() + summary;
  py::object cls = py::module_::import("sdlc").attr("CompileError");
  py::object e = cls(message, diagnostic_list(diags.diagnostics()));
  PyErr_SetObject(cls.ptr(), e.ptr());
  throw py::error_already_set();
}

// ---------------------------------------------------------------- inputs

std::string check_name(const std::string& name, const std::string& what) {
  // The parser would reject it too, but with a location in generated text.
  if (name.empty()) throw py::value_error(what + ": an empty name");
  return name;
}

ast::Contour contour_from_array(const py::handle& obj, const std::string& name, const std::string& where) {
  auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obj);
  if (!a || a.ndim() != 2 || a.shape(1) != 3) {
    std::string shape =
        a ? std::string(py::str(py::tuple(py::cast(std::vector<py::ssize_t>(a.shape(), a.shape() + a.ndim())))))
          : std::string("not an array");
    throw py::value_error(where + ": expected an (n, 3) array of points, got " + shape);
  }
  ast::Contour c;
  c.name.text = check_name(name, where);
  auto v = a.unchecked<2>();
  for (py::ssize_t i = 0; i < v.shape(0); ++i) c.points.push_back({v(i, 0), v(i, 1), v(i, 2), {}});
  return c;
}

// Sections as Python gives them: per section a list of (n, 3) arrays (named
// c0, c1, ...) or a dict name -> array; sections are s0, s1, ...
Stack stack_from_sections(const py::sequence& sections) {
  ast::File f;
  for (std::size_t k = 0; k < sections.size(); ++k) {
    ast::Section s;
    s.name.text = "s" + std::to_string(k);
    py::object sec = sections[k];
    std::string where = "section " + std::to_string(k);
    if (py::isinstance<py::dict>(sec)) {
      for (auto [name, arr] : sec.cast<py::dict>()) {
        auto n = py::str(name).cast<std::string>();
        s.contours.push_back(contour_from_array(arr, n, where + ", contour '" + n + "'"));
      }
    } else if (py::isinstance<py::sequence>(sec) && !py::isinstance<py::str>(sec)) {
      auto list = sec.cast<py::sequence>();
      for (std::size_t i = 0; i < list.size(); ++i)
        s.contours.push_back(
            contour_from_array(list[i], "c" + std::to_string(i), where + ", contour " + std::to_string(i)));
    } else {
      throw py::type_error(where + ": expected a list of (n, 3) arrays or a dict of them");
    }
    f.sections.push_back(std::move(s));
  }
  return Stack("<arrays>", print_sdl(f));
}

Stack to_stack(const py::object& x) {
  if (py::isinstance<Stack>(x)) return x.cast<Stack>();
  if (py::isinstance<py::str>(x)) return Stack("<string>", x.cast<std::string>());
  if (py::isinstance<py::sequence>(x)) return stack_from_sections(x.cast<py::sequence>());
  throw py::type_error("expected an sdlc.Stack, SDL text, or a list of sections of (n, 3) arrays");
}

// ---------------------------------------------------------------- parse, format, read

struct Parsed {
  std::unique_ptr<SourceFile> source;
  ast::File file;
};

// Parses with the GIL released; raises CompileError on a syntax error.
Parsed parse_stack(const Stack& s, DiagnosticEngine& diags) {
  Parsed p;
  {
    py::gil_scoped_release release;
    p.source = std::make_unique<SourceFile>(s.name, s.text);
    p.file = parse_sdl(*p.source, diags);
  }
  if (diags.has_errors()) raise_errors(diags);
  return p;
}

Stack py_parse(const std::string& text, const std::string& name) {
  Stack s(name, text);
  DiagnosticEngine diags;
  parse_stack(s, diags);
  return s;
}

std::string py_format(const py::object& x) {
  DiagnosticEngine diags;
  return print_sdl(parse_stack(to_stack(x), diags).file);
}

// The sections of a stack as NumPy arrays: a list per section of
// (name, (n, 3) array) pairs, in file order.
py::list stack_sections(const Stack& s) {
  DiagnosticEngine diags;
  auto p = parse_stack(s, diags);
  py::list out;
  for (const auto& sec : p.file.sections) {
    py::list contours;
    for (const auto& c : sec.contours) {
      py::array_t<double> a({static_cast<py::ssize_t>(c.points.size()), py::ssize_t{3}});
      auto w = a.mutable_unchecked<2>();
      for (std::size_t i = 0; i < c.points.size(); ++i)
        w(i, 0) = c.points[i].x, w(i, 1) = c.points[i].y, w(i, 2) = c.points[i].z;
      contours.append(py::make_tuple(c.name.text, a));
    }
    out.append(py::make_tuple(sec.name.text, contours));
  }
  return out;
}

py::object py_read(const std::string& path, const std::optional<std::string>& roi, const std::string& format_name) {
  if (!is_import_path(path) && format_name == "auto") {
    if (roi) throw py::value_error("roi: '" + path + "' is SDL, one object; read it without roi");
    std::string error, text;
    std::istringstream none;
    {
      py::gil_scoped_release release;
      auto t = read_input(path, none, error);
      if (t) text = std::move(*t);
    }
    if (!error.empty()) {
      PyErr_SetString(PyExc_OSError, error.c_str());
      throw py::error_already_set();
    }
    py::list one;
    one.append(py_parse(text, path));
    return one;
  }
  auto fmt_kind = import_format_from_name(format_name);
  if (!fmt_kind) throw py::value_error("format: unknown format '" + format_name + "'");
  DiagnosticEngine diags;
  ImportOptions options;
  options.select = roi.value_or("");
  std::optional<std::vector<ImportedStructure>> structures;
  {
    py::gil_scoped_release release;
    structures = import_contours(path, *fmt_kind, options, diags);
  }
  if (!structures || diags.has_errors()) raise_errors(diags);
  py::list out;
  for (const auto& s : *structures) {
    Stack st(path + "#" + s.name, render_imported(s, [](const ast::File& f) { return print_sdl(f); }));
    st.units = s.units;
    st.section_thickness = s.section_thickness.value_or(0);
    st.warnings = diagnostic_list(diags.diagnostics());
    out.append(std::move(st));
  }
  if (roi) return out[0];
  return out;
}

// ---------------------------------------------------------------- compile and write

// As PLY, or as OBJ when the path ends in .obj and `by_extension`.
void write_mesh_file(const Mesh& mesh, const std::string& path, const std::string& encoding, bool float32,
                     bool by_extension = true) {
  std::string error;
  std::ostringstream unused;
  bool ok;
  {
    py::gil_scoped_release release;
    auto ext = std::filesystem::path(path).extension().string();
    if (by_extension && ext == ".obj") {
      ok = write_output(path, write_obj(mesh), unused, error);
    } else if (ext == ".ply" || !by_extension) {
      PlyOptions o;
      o.encoding = encoding == "ascii" ? PlyEncoding::Ascii : PlyEncoding::BinaryLittleEndian;
      o.double_precision = !float32;
      ok = write_output(path, [&](ByteSink& sink) { write_ply(mesh, o, sink); }, unused, error);
    } else {
      ok = false;
      error = "cannot tell the output format of '" + path + "'; use a .ply or .obj name";
    }
  }
  if (!ok) throw py::value_error(error);
}

template <typename T>
T choice(const std::string& what, const std::string& value, std::initializer_list<std::pair<const char*, T>> table) {
  std::string names;
  for (const auto& [n, v] : table) {
    if (value == n) return v;
    names += (names.empty() ? "" : ", ") + std::string(n);
  }
  throw py::value_error(what + ": '" + value + "' is not one of " + names);
}

CompiledMesh py_compile(const py::object& input, const std::string& infer, const std::string& metric,
                     const std::string& search, const std::string& caps, const std::string& canyon_score,
                     const std::string& lone, double slab_thickness, bool auto_bridges, bool warnings_as_errors,
                     unsigned threads, const std::optional<std::string>& output, const std::string& ply_encoding,
                     bool ply_float) {
  Stack stack = to_stack(input);
  CompileOptions copt;
  copt.infer = choice<InferMethod>("infer", infer,
                                   {{"name", InferMethod::Name},
                                    {"mst", InferMethod::Mst},
                                    {"cylinders", InferMethod::Cylinders},
                                    {"overlap", InferMethod::Overlap},
                                    {"auto", InferMethod::Auto}});
  copt.tiling.metric = choice<TilingMetric>(
      "metric", metric, {{"area", TilingMetric::Area}, {"span", TilingMetric::SpanLength}, {"volume", TilingMetric::Volume}});
  copt.tiling.search =
      choice<TilingSearch>("search", search, {{"exact", TilingSearch::Exact}, {"fixed-start", TilingSearch::FixedStart}});
  copt.caps = choice<CapMode>("caps", caps, {{"flat", CapMode::Flat}, {"none", CapMode::None}});
  copt.canyon_score = choice<CanyonScore>(
      "canyon_score", canyon_score, {{"delaunay", CanyonScore::Delaunay}, {"cross-canyon", CanyonScore::CrossCanyon}});
  copt.lone = choice<LoneMode>("lone", lone, {{"skip", LoneMode::Skip}, {"slab", LoneMode::Slab}, {"auto", LoneMode::Auto}});
  choice<int>("ply_encoding", ply_encoding, {{"binary", 0}, {"ascii", 1}});
  if (slab_thickness < 0) throw py::value_error("slab_thickness: must be positive (0: the default)");
  copt.slab_thickness = slab_thickness;
  copt.auto_bridges = auto_bridges;
  copt.threads = threads;
  copt.import_thickness = stack.section_thickness;
  DiagnosticOptions dopt;
  dopt.warnings_as_errors = warnings_as_errors;
  DiagnosticEngine diags(dopt);

  auto parsed = parse_stack(stack, diags);
  CompiledMesh result;
  {
    py::gil_scoped_release release;
    Unit unit;
    unit.source = parsed.source.get();
    unit.ast = std::move(parsed.file);
    std::ostringstream dump;
    run_pipeline(unit, copt, mesh_pipeline(), diags, dump);
    if (!diags.has_errors()) {
      Mesh storage;
      const Mesh& m = compacted(unit.stack.mesh, storage);
      result.mesh = &m == &storage ? std::move(storage) : std::move(unit.stack.mesh);
      result.report = std::move(unit.mesh_report);
    }
  }
  if (diags.has_errors()) raise_errors(diags);
  result.diagnostics = diagnostic_list(diags.diagnostics());
  if (output) write_mesh_file(result.mesh, *output, ply_encoding, ply_float);
  return result;
}

py::dict report_dict(const MeshReport& r) {
  py::dict d;
  d["ok"] = r.ok();
  d["vertices"] = r.vertices, d["added_vertices"] = r.added_vertices, d["triangles"] = r.triangles;
  d["edges"] = r.edges, d["boundary_edges"] = r.boundary_edges;
  d["area"] = r.area, d["volume"] = r.volume;
  d["components"] = r.components, d["euler"] = r.euler, d["genus"] = r.genus;
  py::list comps, tubes;
  for (const auto& c : r.component_stats) {
    py::dict x;
    x["first_triangle"] = c.first_triangle, x["triangles"] = c.triangles, x["area"] = c.area;
    x["volume"] = c.volume, x["euler"] = c.euler, x["genus"] = c.genus;
    comps.append(x);
  }
  for (const auto& t : r.tubes) {
    py::dict x;
    x["name"] = t.name, x["triangles"] = t.triangles, x["area"] = t.area, x["volume"] = t.volume;
    tubes.append(x);
  }
  d["component_stats"] = comps;
  d["tubes"] = tubes;
  d["problems"] = r.problems;
  return d;
}

py::array_t<double> vertices(const CompiledMesh& m) {
  py::array_t<double> a({static_cast<py::ssize_t>(m.mesh.positions.size()), py::ssize_t{3}});
  auto w = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < m.mesh.positions.size(); ++i) {
    const auto& p = m.mesh.positions[i];
    w(i, 0) = p.x, w(i, 1) = p.y, w(i, 2) = p.z;
  }
  return a;
}

py::array_t<std::int64_t> triangles(const CompiledMesh& m) {
  py::array_t<std::int64_t> a({static_cast<py::ssize_t>(m.mesh.triangles.size()), py::ssize_t{3}});
  auto w = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < m.mesh.triangles.size(); ++i)
    for (int k = 0; k < 3; ++k) w(i, k) = m.mesh.triangles[i][k];
  return a;
}

py::array_t<std::int32_t> triangle_tubes(const CompiledMesh& m) {
  py::array_t<std::int32_t> a(static_cast<py::ssize_t>(m.mesh.triangle_origins.size()));
  auto w = a.mutable_unchecked<1>();
  for (std::size_t i = 0; i < m.mesh.triangle_origins.size(); ++i)
    w(i) = static_cast<std::int32_t>(m.mesh.triangle_origins[i].tube);
  return a;
}

constexpr const char* kCompileErrorClass = R"(
class CompileError(Exception):
    """The input has errors. str() is the diagnostics as the command line
    prints them; .diagnostics is the list of them as dicts with code,
    severity, message, location (file, line, column, end_line, end_column;
    or None) and notes."""

    def __init__(self, message, diagnostics):
        super().__init__(message)
        self.diagnostics = diagnostics
)";

}  // namespace

PYBIND11_MODULE(sdlc, m) {
  m.doc() = "sdlc: closed, verified triangle meshes from stacks of planar contours";
  py::exec(kCompileErrorClass, m.attr("__dict__"));

  py::class_<Stack>(m, "Stack", "Contours to compile: SDL text and the name its diagnostics use")
      .def_readonly("name", &Stack::name)
      .def_readonly("text", &Stack::text, "the SDL text")
      .def_readonly("units", &Stack::units, "the importer's units ('' when unknown)")
      .def_readonly("section_thickness", &Stack::section_thickness, "the importer's section thickness (0: unknown)")
      .def_readonly("warnings", &Stack::warnings, "the importer's warnings, as diagnostics")
      .def_property_readonly("sections", &stack_sections,
                             "per section (name, [(contour name, (n, 3) float64 array), ...])")
      .def("__repr__", [](const Stack& s) { return "<sdlc.Stack " + s.name + ">"; })
      // Picklable, so that process pools and cluster schedulers can ship stacks to workers.
      .def(py::pickle(
          [](const Stack& s) { return py::make_tuple(s.name, s.text, s.units, s.section_thickness, s.warnings); },
          [](const py::tuple& t) {
            if (t.size() != 5) throw std::runtime_error("sdlc.Stack: bad pickle");
            Stack s(t[0].cast<std::string>(), t[1].cast<std::string>());
            s.units = t[2].cast<std::string>();
            s.section_thickness = t[3].cast<double>();
            s.warnings = t[4].cast<py::list>();
            return s;
          }));

  py::class_<CompiledMesh>(m, "Mesh", "A compiled, checked mesh")
      .def_property_readonly("vertices", &vertices, "(V, 3) float64 positions")
      .def_property_readonly("triangles", &triangles, "(T, 3) int64 vertex indices, counter-clockwise from outside")
      .def_property_readonly("triangle_tubes", &triangle_tubes, "(T,) int32: index into tube_names per triangle")
      .def_property_readonly("tube_names", [](const CompiledMesh& c) { return c.mesh.tube_names; })
      .def_property_readonly("report", [](const CompiledMesh& c) { return report_dict(c.report); },
                             "the mesh checker's report: area, volume, components, genus, per tube and component")
      .def_readonly("diagnostics", &CompiledMesh::diagnostics, "warnings and remarks of the compile")
      .def(
          "write", [](const CompiledMesh& c, const std::string& path, const std::string& encoding, bool float32) {
            write_mesh_file(c.mesh, path, encoding, float32);
          },
          py::arg("path"), py::arg("ply_encoding") = "binary", py::arg("ply_float") = false,
          "write as PLY or OBJ (by the extension), atomically, as the command line does");

  m.def("parse", &py_parse, py::arg("text"), py::arg("name") = "<string>",
        "parse SDL text into a Stack; raises CompileError on a syntax error");
  m.def("format", &py_format, py::arg("stack"), "canonical SDL of a Stack, SDL text or a list of sections");
  m.def("read", &py_read, py::arg("path"), py::arg("roi") = py::none(), py::arg("format") = "auto",
        "read an SDL file or import a series (DICOM RTSTRUCT, Reconstruct, PyReconstruct, JSON, CSV): a list of "
        "Stacks, one per structure; with roi=NAME that structure's Stack");
  m.def("compile", &py_compile, py::arg("input"), py::arg("infer") = "auto", py::arg("metric") = "area",
        py::arg("search") = "exact", py::arg("caps") = "flat", py::arg("canyon_score") = "delaunay",
        py::arg("lone") = "skip", py::arg("slab_thickness") = 0.0, py::arg("auto_bridges") = false,
        py::arg("warnings_as_errors") = false, py::arg("threads") = 0u, py::arg("output") = py::none(),
        py::arg("ply_encoding") = "binary", py::arg("ply_float") = false,
        "compile a Stack, SDL text, or sections (per section a list of (n, 3) arrays, or a dict name -> array) "
        "into a checked Mesh; options as the command line's; output=PATH also writes it (.ply or .obj). "
        "Raises CompileError when the input has errors. The GIL is released while compiling.");
  m.def(
      "write_ply", [](const std::string& path, const CompiledMesh& c, const std::string& encoding, bool float32) {
        write_mesh_file(c.mesh, path, encoding, float32, false);
      },
      py::arg("path"), py::arg("mesh"), py::arg("encoding") = "binary", py::arg("float32") = false,
      "write a Mesh as PLY, the command line's bytes");
}
