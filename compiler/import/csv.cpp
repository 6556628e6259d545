// CSV → SDL: one point a row under a header line naming x, y, z and
// contour_id (any order, other columns ignored). Rows of one contour_id at
// one z form a contour, in row order; each z is a section. `#` lines are
// comments, and `# units: mm` says the units. The file is one structure.
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <map>

#include "compiler/import/detail.hpp"

namespace sdl::import_detail {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t pos = 0;
  for (;;) {
    std::size_t c = line.find(',', pos);
    out.push_back(trim(line.substr(pos, c == std::string_view::npos ? line.npos : c - pos)));
    if (c == std::string_view::npos) return out;
    pos = c + 1;
  }
}

std::string lower(std::string_view s) {
  std::string r(s);
  std::transform(r.begin(), r.end(), r.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return r;
}

}  // namespace

Result import_csv(const std::string& path, const ImportOptions& options, DiagnosticEngine& diags) {
  Reporter rep(diags, path);
  auto text = read_file(path, diags);
  if (!text) return std::nullopt;
  std::string_view all(*text);
  if (all.substr(0, 3) == "\xEF\xBB\xBF") all.remove_prefix(3);

  std::string structure = std::filesystem::path(path).stem().string();
  std::string units;
  // Column of x, y, z, contour_id; found on the header line.
  std::array<std::size_t, 4> col{};
  std::size_t fields = 0;
  bool header = false;
  // (z, id) -> points in row order; ids keep their first-seen order for naming.
  std::map<double, std::vector<std::pair<std::string, std::vector<ast::Point>>>> planes;
  std::size_t line_no = 0, pos = 0;
  while (pos < all.size() && !rep.stop()) {
    std::size_t nl = all.find('\n', pos);
    std::string_view line = trim(all.substr(pos, nl == std::string_view::npos ? all.npos : nl - pos));
    pos = nl == std::string_view::npos ? all.size() : nl + 1;
    ++line_no;
    if (line.empty()) continue;
    if (line.front() == '#') {
      std::string_view c = trim(line.substr(1));
      if (lower(c.substr(0, 6)) == "units:" || lower(c.substr(0, 6)) == "units=") units = trim(c.substr(6));
      continue;
    }
    auto f = split(line);
    if (!header) {
      const char* names[4] = {"x", "y", "z", "contour_id"};
      for (std::size_t k = 0; k < 4; ++k) {
        auto it = std::find_if(f.begin(), f.end(), [&](std::string_view s) { return lower(s) == names[k]; });
        if (it == f.end()) {
          rep.error("line {}: the header line must name the columns x, y, z and contour_id; '{}' is missing",
                    line_no, names[k]);
          return std::nullopt;
        }
        col[k] = static_cast<std::size_t>(it - f.begin());
      }
      fields = f.size();
      header = true;
      continue;
    }
    if (f.size() != fields) {
      rep.error("line {}: expected {} fields, found {}", line_no, fields, f.size());
      continue;
    }
    double v[3];
    bool bad = false;
    for (std::size_t k = 0; k < 3 && !bad; ++k) {
      std::string_view s = f[col[k]];
      if (!s.empty() && s.front() == '+') s.remove_prefix(1);
      auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v[k]);
      if (s.empty() || ec != std::errc() || p != s.data() + s.size() || !std::isfinite(v[k])) {
        rep.error("line {}: {} '{}' is not a finite number", line_no, "xyz"[k], f[col[k]]);
        bad = true;
      }
    }
    if (bad) continue;
    std::string id(f[col[3]]);
    if (id.empty()) {
      rep.error("line {}: contour_id is empty", line_no);
      continue;
    }
    auto& plane = planes[v[2]];
    auto it = std::find_if(plane.begin(), plane.end(), [&](const auto& c) { return c.first == id; });
    if (it == plane.end()) it = plane.insert(plane.end(), {id, {}});
    it->second.push_back(ast::Point{v[0], v[1], v[2], {}});
  }
  if (!header && !rep.failed()) rep.error("no header line (x,y,z,contour_id) and no data");
  if (rep.failed()) return std::nullopt;

  StackBuilder builder(options.select);
  builder.declare(structure);
  std::size_t renamed = 0, repeats = 0;
  for (auto& [z, contours] : planes) {
    for (auto& [id, pts] : contours) {
      repeats += clean_polygon(pts);
      if (auto why = degenerate(pts); !why.empty()) {
        rep.skipped("contour_id '{}' at z = {}: a contour with {} is left out", id, number(z), why);
        continue;
      }
      std::string name = sdl_name(id);
      if (name != id) ++renamed;
      builder.add(structure, z, section_name_z(z), std::move(pts), name);
    }
  }
  if (rep.failed()) return std::nullopt;
  auto out = builder.build(rep, "structure", units);
  if (rep.failed()) return std::nullopt;
  std::string leaf = std::filesystem::path(path).filename().string();
  for (auto& s : out) {
    s.header.push_back(fmt::format("imported by sdlc from {} (CSV x,y,z,contour_id)", leaf));
    s.header.push_back(renamed ? "contours named by contour_id, made SDL names ('1' becomes '_1')"
                               : "contours named by contour_id");
    s.header.push_back(units.empty() ? std::string("units: not stated by the file") : "units: " + units);
    s.header.push_back("sections: one per z, named z<value>, in increasing z");
    if (repeats) s.header.push_back(fmt::format("{} repeated or closing points dropped", repeats));
  }
  return out;
}

}  // namespace sdl::import_detail
