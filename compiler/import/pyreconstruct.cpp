// PyReconstruct series (.jser) → SDL, one structure per object. A .jser is
// one JSON object: "<name>.ser" holds the series (its section list and the
// name of the active alignment), "<name>.<n>" each section (thickness, the
// alignments' 6-number affine transforms, traces by object name). Trace
// points are in the section's own frame; the active transform places them.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <map>

#include "compiler/import/detail.hpp"
#include "compiler/import/json_util.hpp"

namespace sdl::import_detail {
namespace {

struct ObjectStats {
  std::size_t open = 0;
};

// Read: which top-level object is the series, and the alignment it names.
struct Series {
  std::string key, stem;
  std::string alignment = "default";
};

std::optional<Series> find_series(json& top, Reporter& rep) {
  if (!top.is_object()) {
    rep.error("not a PyReconstruct series: expected a JSON object at the top");
    return std::nullopt;
  }
  std::string series_key;
  for (const auto& [key, value] : top.items()) {
    if (key.size() > 4 && key.compare(key.size() - 4, 4, ".ser") == 0) {
      if (!series_key.empty()) {
        rep.error("two series objects, '{}' and '{}'", series_key, key);
        return std::nullopt;
      }
      series_key = key;
    }
  }
  if (series_key.empty() || !top[series_key].is_object()) {
    rep.error("not a PyReconstruct series: no \"<name>.ser\" object at the top");
    return std::nullopt;
  }
  const json& series = top[series_key];
  Series out;
  out.key = series_key;
  out.stem = series_key.substr(0, series_key.size() - 4);
  if (series.contains("alignment")) {
    if (!series["alignment"].is_string()) {
      rep.error("'{}'.alignment: expected the name of an alignment", series_key);
      return std::nullopt;
    }
    out.alignment = series["alignment"].get<std::string>();
  }
  return out;
}

// Section numbers and their keys: from the series' list, else every "<name>.<n>".
std::map<long long, std::string> list_sections(json& top, const Series& ser, Reporter& rep) {
  const json& series = top[ser.key];
  const std::string& series_key = ser.key;
  const std::string& stem = ser.stem;
  std::map<long long, std::string> sections;
  if (series.contains("sections") && series["sections"].is_object()) {
    for (const auto& [num, key] : series["sections"].items()) {
      char* end = nullptr;
      long long n = std::strtoll(num.c_str(), &end, 10);
      if (num.empty() || *end != '\0' || !key.is_string()) {
        rep.error("'{}'.sections: entry '{}' is not a section number and name", series_key, num);
        continue;
      }
      sections.emplace(n, key.get<std::string>());
    }
  } else {
    for (const auto& [key, value] : top.items()) {
      if (key.size() <= stem.size() + 1 || key.compare(0, stem.size() + 1, stem + ".") != 0) continue;
      std::string num = key.substr(stem.size() + 1);
      if (num.size() > 12 || !std::all_of(num.begin(), num.end(), [](unsigned char c) { return std::isdigit(c); }))
        continue;
      sections.emplace(std::stoll(num), key);
    }
  }
  return sections;
}

// Place: the section's transform of the series' alignment, 6 affine
// coefficients; nullopt after an error.
std::optional<std::array<double, 6>> read_alignment(const json& sec, const std::string& alignment,
                                                    const std::string& where, Reporter& rep) {
  std::array<double, 6> t{1, 0, 0, 0, 1, 0};
  const json* tf = nullptr;
  if (sec.contains("tforms") && sec["tforms"].is_object() && sec["tforms"].contains(alignment))
    tf = &sec["tforms"][alignment];
  if (!tf) {
    rep.error("{}: tforms has no '{}' transform (the series' alignment)", where, alignment);
    return std::nullopt;
  }
  if (!tf->is_array() || tf->size() != 6 ||
      !std::all_of(tf->begin(), tf->end(), [](const json& v) { return finite_number(v).has_value(); })) {
    rep.error("{}: tforms.{}: expected 6 numbers", where, alignment);
    return std::nullopt;
  }
  for (std::size_t k = 0; k < 6; ++k) t[k] = (*tf)[k].get<double>();
  return t;
}

// What the sections hold, gathered section by section.
struct Traces {
  explicit Traces(std::string select) : builder(std::move(select)) {}
  StackBuilder builder;
  std::map<std::string, ObjectStats> stats;
  std::map<double, std::size_t> thicknesses;
  bool any_transform = false;
  double z = 0;  // of the section before
  long long prev = 0;
  bool first = true;
};

// Validate: one object's traces in one section; closed ones that make
// polygons, placed by t at height z, go to the builder.
void read_traces(Traces& T, const std::string& name, const json& traces, const std::array<double, 6>& t, double z,
                 long long n, const std::string& where, Reporter& rep) {
  for (std::size_t i = 0; i < traces.size(); ++i) {
    const json& tr = traces[i];
    std::string at = fmt::format("{}: trace {} of '{}'", where, i + 1, name);
    if (!tr.is_object() || !tr.contains("x") || !tr.contains("y") || !tr["x"].is_array() ||
        !tr["y"].is_array()) {
      rep.error("{}: expected an object with lists x and y", at);
      continue;
    }
    const json& xs = tr["x"];
    const json& ys = tr["y"];
    if (xs.size() != ys.size()) {
      rep.error("{}: x has {} values but y has {}", at, xs.size(), ys.size());
      continue;
    }
    if (tr.contains("closed") && !tr["closed"].is_boolean()) {
      rep.error("{}: closed: expected true or false", at);
      continue;
    }
    if (tr.contains("closed") && !tr["closed"].get<bool>()) {
      ++T.stats[name].open;
      continue;
    }
    std::vector<ast::Point> pts;
    bool bad = false;
    for (std::size_t k = 0; k < xs.size() && !bad; ++k) {
      auto x = finite_number(xs[k]), y = finite_number(ys[k]);
      if (!x || !y) {
        rep.error("{}: point {} is not a pair of finite numbers", at, k + 1);
        bad = true;
        break;
      }
      pts.push_back(ast::Point{t[0] * *x + t[1] * *y + t[2], t[3] * *x + t[4] * *y + t[5], z, {}});
    }
    if (bad) continue;
    clean_polygon(pts);
    if (auto why = degenerate(pts); !why.empty()) {
      rep.skipped("{}: a closed trace with {} cannot be a contour", at, why);
      continue;
    }
    T.builder.add(name, static_cast<double>(n), section_name_index(n), std::move(pts));
  }
}

// One section: its thickness and height, its transform, then its traces by object.
void read_section(Traces& T, json& top, long long n, const std::string& key, const std::string& alignment,
                  Reporter& rep) {
  std::string where = fmt::format("section {} ('{}')", n, key);
  if (!top.contains(key) || !top[key].is_object()) {
    rep.error("{}: listed by the series but not in the file", where);
    return;
  }
  const json& sec = top[key];
  auto thickness = sec.contains("thickness") ? finite_number(sec["thickness"]) : std::nullopt;
  if (!thickness || *thickness < 0) {
    rep.error("{}: thickness: expected a non-negative number", where);
    return;
  }
  ++T.thicknesses[*thickness];
  T.z = T.first ? static_cast<double>(n) * *thickness : T.z + static_cast<double>(n - T.prev) * *thickness;
  T.first = false;
  T.prev = n;

  auto t = read_alignment(sec, alignment, where, rep);
  if (!t) return;
  if (*t != std::array<double, 6>{1, 0, 0, 0, 1, 0}) T.any_transform = true;

  if (!sec.contains("contours")) return;
  if (!sec["contours"].is_object()) {
    rep.error("{}: contours: expected an object of traces by name", where);
    return;
  }
  for (const auto& [name, traces] : sec["contours"].items()) {
    T.builder.declare(name);
    if (!T.builder.wanted(name)) continue;
    if (!traces.is_array()) {
      rep.error("{}: contours.{}: expected a list of traces", where, name);
      continue;
    }
    read_traces(T, name, traces, *t, T.z, n, where, rep);
  }
}

// Emit: each structure's header lines say where it came from and how it was placed.
void describe_origin(std::vector<ImportedStructure>& out, const Traces& T, const std::string& path,
                     const Series& ser, std::size_t sections) {
  std::string leaf = path.substr(path.find_last_of('/') + 1);
  for (auto& s : out) {
    s.header.push_back(fmt::format("imported by sdlc from {} (PyReconstruct series '{}', {} sections)", leaf,
                                   ser.stem, sections));
    s.header.push_back(fmt::format("object '{}': contours named {}", s.name, sdl_name(s.name)));
    s.header.push_back("units: um (PyReconstruct works in micrometres)");
    if (T.thicknesses.size() == 1) {
      s.header.push_back(fmt::format("sections: named s<number>; z = number x thickness {} um",
                                     number(T.thicknesses.begin()->first)));
      s.section_thickness = T.thicknesses.begin()->first;
    }
    else
      s.header.push_back("sections: named s<number>; z adds each section's thickness");
    if (T.any_transform)
      s.header.push_back(fmt::format("trace points placed by each section's '{}' transform", ser.alignment));
  }
}

}  // namespace

Result import_pyreconstruct(const std::string& path, const ImportOptions& options, DiagnosticEngine& diags) {
  Reporter rep(diags, path);
  auto parsed = read_json(path, rep, diags);
  if (!parsed) return std::nullopt;
  json& top = *parsed;
  auto ser = find_series(top, rep);
  if (!ser) return std::nullopt;
  const auto sections = list_sections(top, *ser, rep);
  if (rep.failed()) return std::nullopt;
  if (sections.empty()) {
    rep.error("the series lists no sections");
    return std::nullopt;
  }

  Traces T(options.select);
  for (const auto& [n, key] : sections) {
    if (rep.stop()) break;
    read_section(T, top, n, key, ser->alignment, rep);
  }
  if (rep.failed()) return std::nullopt;
  for (const auto& [name, st] : T.stats)
    if (st.open)
      rep.skipped("object '{}': {} open trace{} skipped; only closed traces make surfaces", name, st.open,
                  st.open == 1 ? "" : "s");

  auto out = T.builder.build(rep, "object", "um");
  if (rep.failed()) return std::nullopt;
  describe_origin(out, T, path, *ser, sections.size());
  return out;
}

}  // namespace sdl::import_detail
