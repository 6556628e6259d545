// Plain JSON → SDL, for tools that can write JSON but nothing better:
//   {"name": "liver", "units": "mm",
//    "sections": [{"name": "s1", "z": 0, "contours": [{"name": "c", "points": [[x, y, z], ...]}]}]}
// Every name is optional; the file is one structure. docs/import.md has the details.
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include "compiler/import/detail.hpp"
#include "compiler/import/json_util.hpp"

namespace sdl::import_detail {
namespace {

// An optional string member that, when present, must already be an SDL name.
bool name_member(const json& obj, const std::string& where, std::string& out, Reporter& rep) {
  if (!obj.contains("name")) return true;
  if (!obj["name"].is_string()) {
    rep.error("{}.name: expected a string", where);
    return false;
  }
  out = obj["name"].get<std::string>();
  if (out.empty() || sdl_name(out) != out) {
    rep.error("{}.name: '{}' is not an SDL name (letters, digits, _ . : -, not starting with a digit)", where, out);
    return false;
  }
  return true;
}

// Read: the top level's units and structure name (default: the file's stem).
struct Top {
  std::string units, structure;
};

std::optional<Top> read_top(json& top, const std::string& path, Reporter& rep) {
  if (!top.is_object() || !top.contains("sections") || !top["sections"].is_array()) {
    rep.error("expected an object with a \"sections\" list at the top");
    return std::nullopt;
  }
  Top out;
  if (top.contains("units")) {
    if (!top["units"].is_string()) {
      rep.error("units: expected a string such as \"mm\"");
      return std::nullopt;
    }
    out.units = top["units"].get<std::string>();
  }
  out.structure = std::filesystem::path(path).stem().string();
  if (top.contains("name")) {
    if (!top["name"].is_string() || top["name"].get<std::string>().empty()) {
      rep.error("name: expected a non-empty string");
      return std::nullopt;
    }
    out.structure = top["name"].get<std::string>();
  }
  return out;
}

// Read: one contour's points, [x, y, z] or [x, y] at the section's z; their
// z summed into zsum, counted in zn. Nullopt after an error.
std::optional<std::vector<ast::Point>> read_points(const json& c, const std::string& cw, std::optional<double> sec_z,
                                                   double& zsum, std::size_t& zn, Reporter& rep) {
  std::vector<ast::Point> pts;
  for (std::size_t k = 0; k < c["points"].size(); ++k) {
    const json& p = c["points"][k];
    std::optional<double> x, y, z;
    if (p.is_array() && (p.size() == 3 || p.size() == 2)) {
      x = finite_number(p[0]);
      y = finite_number(p[1]);
      z = p.size() == 3 ? finite_number(p[2]) : sec_z;
    }
    if (!x || !y || !z) {
      rep.error("{}.points[{}]: expected [x, y, z] (or [x, y] in a section with a z) of finite numbers", cw, k);
      return std::nullopt;
    }
    pts.push_back(ast::Point{*x, *y, *z, {}});
    zsum += *z;
    ++zn;
  }
  return pts;
}

// What the sections hold, gathered section by section.
struct Sections {
  explicit Sections(std::string select) : builder(std::move(select)) {}
  StackBuilder builder;
  std::set<std::string> section_names;
  std::map<double, std::size_t> keys;  // z of each section added, and its index
  std::size_t skipped_repeats = 0;
};

// Validate: a section's name, z and contours (each a polygon with a unique
// name), then place it along the stack at its z, else its points' mean z.
void read_section(Sections& S, const std::string& structure, const json& sec, std::size_t i, Reporter& rep) {
  std::string where = fmt::format("sections[{}]", i);
  if (!sec.is_object()) {
    rep.error("{}: expected an object", where);
    return;
  }
  std::string sec_name;
  if (!name_member(sec, where, sec_name, rep)) return;
  if (!sec_name.empty() && !S.section_names.insert(sec_name).second) {
    rep.error("{}.name: '{}' names an earlier section too", where, sec_name);
    return;
  }
  std::optional<double> sec_z;
  if (sec.contains("z")) {
    sec_z = finite_number(sec["z"]);
    if (!sec_z) {
      rep.error("{}.z: expected a finite number", where);
      return;
    }
  }
  if (!sec.contains("contours") || !sec["contours"].is_array()) {
    rep.error("{}: expected a \"contours\" list", where);
    return;
  }
  std::vector<std::pair<std::string, std::vector<ast::Point>>> contours;
  std::set<std::string> contour_names;
  double zsum = 0;
  std::size_t zn = 0;
  for (std::size_t j = 0; j < sec["contours"].size(); ++j) {
    std::string cw = fmt::format("{}.contours[{}]", where, j);
    const json& c = sec["contours"][j];
    if (!c.is_object() || !c.contains("points") || !c["points"].is_array()) {
      rep.error("{}: expected an object with a \"points\" list", cw);
      continue;
    }
    std::string cname;
    if (!name_member(c, cw, cname, rep)) continue;
    if (!cname.empty() && !contour_names.insert(cname).second) {
      rep.error("{}.name: '{}' names an earlier contour of this section too", cw, cname);
      continue;
    }
    auto pts = read_points(c, cw, sec_z, zsum, zn, rep);
    if (!pts) continue;
    S.skipped_repeats += clean_polygon(*pts);
    if (auto why = degenerate(*pts); !why.empty()) {
      rep.skipped("{}: a contour with {} is left out", cw, why);
      continue;
    }
    contours.emplace_back(cname, std::move(*pts));
  }
  if (contours.empty()) return;
  // Along the stack: the section's z, else its points' mean z.
  double key = sec_z ? *sec_z : zsum / static_cast<double>(zn);
  if (auto [it, fresh] = S.keys.emplace(key, i); !fresh) {
    rep.error("{} lies at the same z ({}) as sections[{}]; one plane is one section", where, number(key),
              it->second);
    return;
  }
  if (sec_name.empty()) sec_name = section_name_z(key);
  for (auto& [cname, pts] : contours) S.builder.add(structure, key, sec_name, std::move(pts), cname);
}

// Emit: each structure's header lines say where it came from.
void describe_origin(std::vector<ImportedStructure>& out, const std::string& path, const std::string& units,
                     std::size_t skipped_repeats) {
  std::string leaf = std::filesystem::path(path).filename().string();
  for (auto& s : out) {
    s.header.push_back(fmt::format("imported by sdlc from {} (JSON contours)", leaf));
    s.header.push_back(fmt::format("structure '{}'; unnamed contours named {}", s.name, sdl_name(s.name)));
    s.header.push_back(units.empty() ? std::string("units: not stated by the file") : "units: " + units);
    s.header.push_back("sections: in increasing z (a section's z, else its points' mean)");
    if (skipped_repeats) s.header.push_back(fmt::format("{} repeated or closing points dropped", skipped_repeats));
  }
}

}  // namespace

Result import_json(const std::string& path, const ImportOptions& options, DiagnosticEngine& diags) {
  Reporter rep(diags, path);
  auto parsed = read_json(path, rep, diags);
  if (!parsed) return std::nullopt;
  json& top = *parsed;
  auto head = read_top(top, path, rep);
  if (!head) return std::nullopt;

  Sections S(options.select);
  S.builder.declare(head->structure);
  const json& sections = top["sections"];
  for (std::size_t i = 0; i < sections.size() && !rep.stop(); ++i)
    read_section(S, head->structure, sections[i], i, rep);
  if (rep.failed()) return std::nullopt;
  auto out = S.builder.build(rep, "structure", head->units);
  if (rep.failed()) return std::nullopt;
  describe_origin(out, path, head->units, S.skipped_repeats);
  return out;
}

}  // namespace sdl::import_detail
