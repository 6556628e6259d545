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

}  // namespace

Result import_json(const std::string& path, const ImportOptions& options, DiagnosticEngine& diags) {
  Reporter rep(diags, path);
  auto parsed = read_json(path, rep, diags);
  if (!parsed) return std::nullopt;
  json& top = *parsed;
  if (!top.is_object() || !top.contains("sections") || !top["sections"].is_array()) {
    rep.error("expected an object with a \"sections\" list at the top");
    return std::nullopt;
  }
  std::string units;
  if (top.contains("units")) {
    if (!top["units"].is_string()) {
      rep.error("units: expected a string such as \"mm\"");
      return std::nullopt;
    }
    units = top["units"].get<std::string>();
  }
  std::string structure = std::filesystem::path(path).stem().string();
  if (top.contains("name")) {
    if (!top["name"].is_string() || top["name"].get<std::string>().empty()) {
      rep.error("name: expected a non-empty string");
      return std::nullopt;
    }
    structure = top["name"].get<std::string>();
  }

  StackBuilder builder(options.select);
  builder.declare(structure);
  const json& sections = top["sections"];
  std::set<std::string> section_names;
  std::map<double, std::size_t> keys;
  std::size_t skipped_repeats = 0;
  for (std::size_t i = 0; i < sections.size() && !rep.stop(); ++i) {
    std::string where = fmt::format("sections[{}]", i);
    const json& sec = sections[i];
    if (!sec.is_object()) {
      rep.error("{}: expected an object", where);
      continue;
    }
    std::string sec_name;
    if (!name_member(sec, where, sec_name, rep)) continue;
    if (!sec_name.empty() && !section_names.insert(sec_name).second) {
      rep.error("{}.name: '{}' names an earlier section too", where, sec_name);
      continue;
    }
    std::optional<double> sec_z;
    if (sec.contains("z")) {
      sec_z = finite_number(sec["z"]);
      if (!sec_z) {
        rep.error("{}.z: expected a finite number", where);
        continue;
      }
    }
    if (!sec.contains("contours") || !sec["contours"].is_array()) {
      rep.error("{}: expected a \"contours\" list", where);
      continue;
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
      std::vector<ast::Point> pts;
      bool bad = false;
      for (std::size_t k = 0; k < c["points"].size() && !bad; ++k) {
        const json& p = c["points"][k];
        std::optional<double> x, y, z;
        if (p.is_array() && (p.size() == 3 || p.size() == 2)) {
          x = finite_number(p[0]);
          y = finite_number(p[1]);
          z = p.size() == 3 ? finite_number(p[2]) : sec_z;
        }
        if (!x || !y || !z) {
          rep.error("{}.points[{}]: expected [x, y, z] (or [x, y] in a section with a z) of finite numbers", cw, k);
          bad = true;
          break;
        }
        pts.push_back(ast::Point{*x, *y, *z, {}});
        zsum += *z;
        ++zn;
      }
      if (bad) continue;
      skipped_repeats += clean_polygon(pts);
      if (auto why = degenerate(pts); !why.empty()) {
        rep.skipped("{}: a contour with {} is left out", cw, why);
        continue;
      }
      contours.emplace_back(cname, std::move(pts));
    }
    if (contours.empty()) continue;
    // Along the stack: the section's z, else its points' mean z.
    double key = sec_z ? *sec_z : zsum / static_cast<double>(zn);
    if (auto [it, fresh] = keys.emplace(key, i); !fresh) {
      rep.error("{} lies at the same z ({}) as sections[{}]; one plane is one section", where, number(key),
                it->second);
      continue;
    }
    if (sec_name.empty()) sec_name = section_name_z(key);
    for (auto& [cname, pts] : contours) builder.add(structure, key, sec_name, std::move(pts), cname);
  }
  if (rep.failed()) return std::nullopt;
  auto out = builder.build(rep, "structure", units);
  if (rep.failed()) return std::nullopt;
  std::string leaf = std::filesystem::path(path).filename().string();
  for (auto& s : out) {
    s.header.push_back(fmt::format("imported by sdlc from {} (JSON contours)", leaf));
    s.header.push_back(fmt::format("structure '{}'; unnamed contours named {}", s.name, sdl_name(s.name)));
    s.header.push_back(units.empty() ? std::string("units: not stated by the file") : "units: " + units);
    s.header.push_back("sections: in increasing z (a section's z, else its points' mean)");
    if (skipped_repeats) s.header.push_back(fmt::format("{} repeated or closing points dropped", skipped_repeats));
  }
  return out;
}

}  // namespace sdl::import_detail
