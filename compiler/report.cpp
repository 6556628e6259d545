// The HTML report: page assembly (compiler/report/page.html with the viewer,
// its style and the vendored three.js filled in), the scene data as JSON, and
// the mesh arrays as base64 blocks the viewer decodes (report/viewer.js).
#include "compiler/report.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "compiler/report/assets.hpp"
#include "compiler/report/locate.hpp"

namespace sdl {
namespace {

using nlohmann::json;

// Well-separated hues, one an object in order; markers use black, red and
// white so they never read as an object.
constexpr std::array<const char*, 10> kPalette = {"#3b7dd8", "#e07b39", "#3fa34d", "#c44fa0", "#d9b626",
                                                  "#2bb3b8", "#8a5cd1", "#a0522d", "#7fa33f", "#5f7f9f"};

void base64_append(std::string& out, const unsigned char* data, std::size_t n) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const std::size_t start = out.size();
  out.resize(start + (n + 2) / 3 * 4);
  char* o = out.data() + start;
  std::size_t i = 0;
  for (; i + 3 <= n; i += 3, o += 4) {
    const std::uint32_t v = (data[i] << 16) | (data[i + 1] << 8) | data[i + 2];
    o[0] = kAlphabet[v >> 18], o[1] = kAlphabet[(v >> 12) & 63], o[2] = kAlphabet[(v >> 6) & 63];
    o[3] = kAlphabet[v & 63];
  }
  if (i < n) {
    const std::uint32_t v = (data[i] << 16) | (i + 1 < n ? data[i + 1] << 8 : 0);
    o[0] = kAlphabet[v >> 18], o[1] = kAlphabet[(v >> 12) & 63];
    o[2] = i + 1 < n ? kAlphabet[(v >> 6) & 63] : '=';
    o[3] = '=';
  }
}

// The binary arrays of the page, each a <script type="application/octet-stream"> block.
struct Blobs {
  std::vector<std::string> base64;
  template <typename T>
  std::size_t add(const std::vector<T>& values) {
    std::string s;
    base64_append(s, reinterpret_cast<const unsigned char*>(values.data()), values.size() * sizeof(T));
    base64.push_back(std::move(s));
    return base64.size() - 1;
  }
};

// Indices as LEB128 varints of the zigzagged difference from the previous
// index: neighbouring triangles share vertices, so most take one or two bytes
// instead of four (the 2000 x 400 tube's 19 MB become 7 MB).
std::vector<std::uint8_t> delta_varints(const std::vector<std::uint32_t>& indices) {
  std::vector<std::uint8_t> out;
  out.reserve(indices.size() * 2);
  std::uint32_t prev = 0;
  for (std::uint32_t i : indices) {
    const auto d = static_cast<std::int32_t>(i - prev);
    auto z = (static_cast<std::uint32_t>(d) << 1) ^ static_cast<std::uint32_t>(d >> 31);
    prev = i;
    while (z >= 0x80) {
      out.push_back(static_cast<std::uint8_t>(z | 0x80));
      z >>= 7;
    }
    out.push_back(static_cast<std::uint8_t>(z));
  }
  return out;
}

struct Box {
  Vec3 lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
  void add(Vec3 p) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  bool empty() const { return !(lo.x <= hi.x); }
};

json vec_json(Vec3 p, Vec3 center) { return json::array({p.x - center.x, p.y - center.y, p.z - center.z}); }

std::string diagnostic_text(const Diagnostic& d) {
  std::ostringstream ss;
  print_text(ss, d, TextPrinterOptions{});
  return ss.str();
}

// Every object of the report: one a tube of each unit, numbered in order.
struct ObjectIds {
  std::vector<std::uint32_t> first;  // per unit, the id of its tube 0
  std::uint32_t id(std::size_t unit, std::uint32_t tube, std::size_t tubes) const {
    return tube < tubes ? first[unit] + tube : kNone;
  }
  static constexpr std::uint32_t kNone = 0xFFFFFFFFu;
};

json object_json(std::uint32_t object) { return object == ObjectIds::kNone ? json(-1) : json(object); }

// The data points of the syntax tree: what the page draws when the front end
// stopped before the IR (an input with errors), and which contour each ends.
std::vector<Vec3> ast_points(const ast::File& file, std::vector<std::size_t>* contour_sizes = nullptr) {
  std::vector<Vec3> points;
  for (const auto& sec : file.sections)
    for (const auto& c : sec.contours) {
      for (const auto& p : c.points) points.push_back({p.x, p.y, p.z});
      if (contour_sizes) contour_sizes->push_back(c.points.size());
    }
  return points;
}

// Positions (float32, centred), triangles grouped by tube (uint32), and the
// contours, canyons, bridges, links and added points that refer to them.
json unit_geometry(const Unit& unit, std::size_t u, const ObjectIds& ids, Vec3 center, Blobs& blobs) {
  const Mesh& mesh = unit.stack.mesh;
  const std::size_t tubes = mesh.tube_names.size();
  std::vector<std::size_t> ast_sizes;
  const std::vector<Vec3> ast = mesh.positions.empty() ? ast_points(unit.ast, &ast_sizes) : std::vector<Vec3>{};
  const std::vector<Vec3>& vertices = mesh.positions.empty() ? ast : mesh.positions;
  std::vector<float> positions;
  positions.reserve(vertices.size() * 3);
  for (Vec3 p : vertices)
    for (double c : {p.x - center.x, p.y - center.y, p.z - center.z}) positions.push_back(static_cast<float>(c));
  // Counting sort by tube (the last bucket: triangles of no known tube).
  std::vector<std::size_t> start(tubes + 2, 0);
  auto bucket = [&](std::size_t t) {
    const auto tube = t < mesh.triangle_origins.size() ? mesh.triangle_origins[t].tube : tubes;
    return std::min<std::size_t>(tube, tubes);
  };
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) ++start[bucket(t) + 1];
  for (std::size_t b = 1; b < start.size(); ++b) start[b] += start[b - 1];
  std::vector<std::uint32_t> indices(mesh.triangles.size() * 3);
  std::vector<std::size_t> next(start.begin(), start.end() - 1);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    std::size_t at = next[bucket(t)]++;
    std::memcpy(&indices[at * 3], mesh.triangles[t].data(), 3 * sizeof(std::uint32_t));
  }
  json groups = json::array();
  for (std::size_t b = 0; b <= tubes; ++b)
    if (start[b + 1] > start[b])
      groups.push_back({{"object", object_json(ids.id(u, static_cast<std::uint32_t>(b), tubes))},
                        {"start", start[b]},
                        {"count", start[b + 1] - start[b]}});

  json contours = json::array();
  for (const auto& sec : unit.stack.sections)
    for (const auto& c : sec.contours)
      if (c.first_vertex + c.points.size() <= mesh.positions.size())
        contours.push_back({c.first_vertex, c.points.size(), object_json(ids.id(u, c.tube, tubes))});
  for (std::size_t i = 0, first = 0; i < ast_sizes.size(); first += ast_sizes[i++])
    if (ast_sizes[i] >= 2) contours.push_back({first, ast_sizes[i], -1});
  json added = json::array();
  for (std::size_t v = 0; v < mesh.added.size(); ++v)
    if (mesh.added[v]) added.push_back(v);
  json canyons = json::array();
  for (const auto& cy : unit.stack.canyons) canyons.push_back(cy.ring);
  json bridges = json::array();
  for (const auto& sec : unit.stack.sections)
    for (const auto& b : sec.bridges) {
      const std::size_t va = sec.contours[b.a].first_vertex + b.a_point, vb = sec.contours[b.b].first_vertex + b.b_point;
      if (!b.has_points || std::max(va, vb) >= mesh.positions.size()) continue;  // no vertices yet
      bridges.push_back({{"a", va}, {"b", vb}, {"automatic", b.automatic}});
    }
  json links = json::array();
  for (const auto& l : unit.stack.links) {
    auto centroid = [&](std::uint32_t s, const std::vector<std::uint32_t>& group) {
      Vec3 sum{0, 0, 0};
      std::size_t n = 0;
      for (auto c : group)
        for (Vec3 p : unit.stack.sections[s].contours[c].points) sum = sum + p, ++n;
      return n ? (1.0 / static_cast<double>(n)) * sum : sum;
    };
    json seg = vec_json(centroid(l.lower_section, l.lower), center);
    for (auto& c : vec_json(centroid(l.lower_section + 1, l.upper), center)) seg.push_back(c);
    links.push_back(std::move(seg));
  }
  return {{"vertexCount", vertices.size()}, {"positions", blobs.add(positions)},
          {"indices", blobs.add(delta_varints(indices))}, {"indexCount", indices.size()},
          {"groups", groups},
          {"contours", contours},                 {"added", added},
          {"canyons", canyons},                   {"bridges", bridges},
          {"links", links}};
}

// Genus per tube: the sum over the components whose first triangle is in it.
std::vector<long> genus_per_tube(const Unit& unit) {
  const Mesh& mesh = unit.stack.mesh;
  std::vector<long> genus(mesh.tube_names.size(), 0);
  for (const auto& c : unit.mesh_report.component_stats) {
    if (c.first_triangle >= mesh.triangle_origins.size()) continue;
    auto t = mesh.triangle_origins[c.first_triangle].tube;
    if (t >= genus.size()) continue;
    genus[t] = genus[t] < 0 || c.genus < 0 ? -1 : genus[t] + c.genus;
  }
  return genus;
}

// The measurements table, one row an object, and the object's colour.
json unit_objects(const ReportUnit& ru, std::size_t u, const std::vector<Located>& located, json& objects) {
  const Unit& unit = *ru.unit;
  const Mesh& mesh = unit.stack.mesh;
  const MeshReport& report = unit.mesh_report;
  const auto genus = genus_per_tube(unit);
  for (std::uint32_t t = 0; t < mesh.tube_names.size(); ++t) {
    std::size_t sections = 0, warnings = 0;
    for (const auto& sec : unit.stack.sections)
      sections += std::any_of(sec.contours.begin(), sec.contours.end(), [&](const auto& c) { return c.tube == t; });
    for (std::size_t i = 0; i < located.size(); ++i)
      if (located[i].tube == t && ru.diagnostics[i].severity >= Severity::Warning) ++warnings;
    json row = {{"name", mesh.tube_names[t]}, {"unit", u}, {"label", ru.label},
                {"color", kPalette[objects.size() % kPalette.size()]}, {"sections", sections}};
    if (t < report.tubes.size() && report.tubes[t].name == mesh.tube_names[t]) {
      row["triangles"] = report.tubes[t].triangles;
      row["area"] = report.tubes[t].area;
      row["volume"] = report.tubes[t].volume;
    }
    if (genus[t] >= 0 && report.ok()) row["genus"] = genus[t];
    std::string status = !report.problems.empty() ? "mesh check failed" : report.triangles ? "ok" : "not checked";
    if (warnings) status += fmt::format(", {} warning{}", warnings, warnings == 1 ? "" : "s");
    row["status"] = status;
    objects.push_back(std::move(row));
  }
  // The checker ran when verify-mesh did: it leaves triangles counted, or a problem.
  const bool checked = report.triangles > 0 || !report.problems.empty();
  const std::size_t errors = static_cast<std::size_t>(std::count_if(
      ru.diagnostics.begin(), ru.diagnostics.end(), [](const Diagnostic& d) { return d.severity == Severity::Error; }));
  return {{"label", ru.label}, {"vertices", report.vertices}, {"triangles", report.triangles},
          {"area", report.area}, {"volume", report.volume}, {"genus", report.genus}, {"errors", errors},
          {"check", !checked ? "not run" : report.problems.empty() ? "ok" : "FAILED"}, {"problems", report.problems},
          // Closed and outward: the viewer may cull back faces (half the raster work).
          {"closed", checked && report.problems.empty() && report.boundary_edges == 0}};
}

// Diagnostics (located or not) and the choices worth a marker of their own.
void unit_markers(const ReportUnit& ru, std::size_t u, const std::vector<Located>& located, Vec3 center,
                  json& markers) {
  for (std::size_t i = 0; i < ru.diagnostics.size(); ++i) {
    const Diagnostic& d = ru.diagnostics[i];
    json m = {{"unit", u}, {"kind", "diagnostic"}, {"severity", severity_name(d.severity)},
              {"code", diag_info(d.kind).code}, {"text", diagnostic_text(d)}, {"position", nullptr}};
    if (located[i].found) m["position"] = vec_json(located[i].position, center);
    markers.push_back(std::move(m));
  }
  const auto& st = ru.unit->stack;
  for (const auto& sec : st.sections)
    for (const auto& b : sec.bridges) {
      if (!b.automatic || !b.has_points) continue;
      const auto& ca = sec.contours[b.a];
      const auto& cb = sec.contours[b.b];
      Vec3 mid = 0.5 * (ca.points[b.a_point] + cb.points[b.b_point]);
      std::string text = fmt::format("section {}: bridge {} {}:{} -- {}:{}, chosen by the compiler{}{}\n", sec.name,
                                     b.direction == ir::Direction::Next ? "ADJNEXT" : "ADJPREV", ca.name,
                                     b.a_point, cb.name, b.b_point, b.why.empty() ? "" : ": ", b.why);
      markers.push_back({{"unit", u}, {"kind", "choice"}, {"severity", "choice"}, {"code", "bridge"},
                         {"text", text}, {"position", vec_json(mid, center)}});
    }
  for (const auto& cy : st.canyons) {
    if (cy.ring.empty()) continue;
    Vec3 sum{0, 0, 0};
    for (auto v : cy.ring) sum = sum + st.mesh.positions[v];
    std::string text = fmt::format("section {}: canyon of {} points between bridged contours, triangulated in the "
                                   "section's plane\n",
                                   st.sections[cy.section].name, cy.ring.size());
    markers.push_back({{"unit", u}, {"kind", "choice"}, {"severity", "choice"}, {"code", "canyon"}, {"text", text},
                       {"position", vec_json((1.0 / static_cast<double>(cy.ring.size())) * sum, center)}});
  }
}

std::string html_escape(std::string_view s) {
  std::string r;
  for (char c : s) {
    switch (c) {
      case '<': r += "&lt;"; break;
      case '>': r += "&gt;"; break;
      case '&': r += "&amp;"; break;
      case '"': r += "&quot;"; break;
      default: r += c;
    }
  }
  return r;
}

// JSON that may stand inside <script>: '<' occurs only in strings, where
// \u003c means the same.
std::string script_safe_json(const json& j) {
  std::string s = j.dump(-1, ' ', true, json::error_handler_t::replace);
  std::string r;
  r.reserve(s.size());
  for (char c : s) {
    if (c == '<')
      r += "\\u003c";
    else
      r += c;
  }
  return r;
}

json scene_json(const ReportInput& input, Blobs& blobs) {
  Box box;
  for (const auto& ru : input.units) {
    for (Vec3 p : ru.unit->stack.mesh.positions) box.add(p);
    if (ru.unit->stack.mesh.positions.empty())
      for (Vec3 p : ast_points(ru.unit->ast)) box.add(p);
  }
  const Vec3 center = box.empty() ? Vec3{0, 0, 0} : 0.5 * (box.lo + box.hi);
  const double radius = box.empty() ? 1 : std::max(0.5 * norm(box.hi - box.lo), 1e-9);
  ObjectIds ids;
  json units = json::array(), objects = json::array(), markers = json::array(), checks = json::array();
  for (std::size_t u = 0; u < input.units.size(); ++u) {
    const ReportUnit& ru = input.units[u];
    ids.first.push_back(static_cast<std::uint32_t>(objects.size()));
    std::vector<Located> located;
    for (const auto& d : ru.diagnostics) located.push_back(locate(*ru.unit, d));
    checks.push_back(unit_objects(ru, u, located, objects));
    units.push_back(unit_geometry(*ru.unit, u, ids, center, blobs));
    unit_markers(ru, u, located, center, markers);
  }
  return {{"title", input.title},   {"command", input.command_line}, {"center", {center.x, center.y, center.z}},
          {"radius", radius},       {"units", units},                {"objects", objects},
          {"markers", markers},     {"checks", checks}};
}

}  // namespace

void write_report(const ReportInput& input, ByteSink& sink) {
  Blobs blobs;
  const json scene = scene_json(input, blobs);
  // The template's @@NAME@@ slots, filled in order; assets are never rescanned.
  const std::string_view page = report_assets::page_html();
  std::size_t at = 0;
  while (at < page.size()) {
    std::size_t open = page.find("@@", at);
    if (open == std::string_view::npos) break;
    std::size_t close = page.find("@@", open + 2);
    if (close == std::string_view::npos) break;
    sink.append(page.substr(at, open - at));
    const std::string_view slot = page.substr(open + 2, close - open - 2);
    if (slot == "TITLE") sink.append(html_escape(input.title));
    else if (slot == "STYLE") sink.append(report_assets::viewer_css());
    else if (slot == "THREE") sink.append(report_assets::three_js());
    else if (slot == "VIEWER") sink.append(report_assets::viewer_js());
    else if (slot == "DATA") sink.append(script_safe_json(scene));
    else if (slot == "BLOBS")
      for (std::size_t i = 0; i < blobs.base64.size(); ++i) {
        sink.append(fmt::format("<script type=\"application/octet-stream\" id=\"sdlc-blob-{}\">", i));
        sink.append(blobs.base64[i]);
        sink.append("</script>\n");
      }
    at = close + 2;
  }
  sink.append(page.substr(at));
}

std::string shell_command_line(const std::string& program, const std::vector<std::string>& args) {
  std::string r = program;
  for (const auto& a : args) {
    const bool plain = !a.empty() && std::all_of(a.begin(), a.end(), [](unsigned char c) {
      return std::isalnum(c) || std::strchr("-_./=:,+%@", c);
    });
    r += ' ';
    if (plain) {
      r += a;
      continue;
    }
    r += '\'';
    for (char c : a) r += c == '\'' ? std::string("'\\''") : std::string(1, c);
    r += '\'';
  }
  return r;
}

}  // namespace sdl
