// The parts every importer shares: naming, cleaning, keyhole split,
// Reconstruct's transform and the builder that orders sections and contours.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <numeric>
#include <set>
#include <sstream>

#include "compiler/import/detail.hpp"

namespace sdl::import_detail {

std::string number(double v) { return fmt::format("{}", v); }

std::optional<std::string> read_file(const std::string& path, DiagnosticEngine& diags) {
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    diags.report(DiagKind::IoError, SourceRange{}, "cannot open '{}': {}", path, std::strerror(errno));
    return std::nullopt;
  }
  std::ostringstream ss;
  ss << f.rdbuf();
  if (f.bad()) {
    diags.report(DiagKind::IoError, SourceRange{}, "cannot read '{}': {}", path, std::strerror(errno));
    return std::nullopt;
  }
  return std::move(ss).str();
}

namespace {

bool name_start(char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_'; }
bool name_char(char c) {
  return name_start(c) || (c >= '0' && c <= '9') || c == '.' || c == ':' || c == '-';
}

}  // namespace

std::string sdl_name(std::string_view label) {
  std::string s;
  // A '_' in front when the label cannot start a name (built up front: GCC 12
  // warns falsely about insert(begin(), c) under -O2).
  if (label.empty() || !name_start(label.front())) s += '_';
  for (char c : label) s += name_char(c) ? c : '_';
  if (s == "SECTION" || s == "CONTOUR" || s == "ADJNEXT" || s == "ADJPREV") s += '_';
  return s;
}

std::string section_name_z(double z) {
  double r = std::round(z * 1e6) / 1e6;
  if (r == 0) r = 0;  // no "z-0"
  std::string s = fmt::format("z{}", r);
  // "1e+20": '+' is not a name character; the exponent reads the same without it.
  s.erase(std::remove(s.begin(), s.end(), '+'), s.end());
  return s;
}

std::string section_name_index(long long n) {
  return n < 0 ? fmt::format("s-{:04d}", -n) : fmt::format("s{:04d}", n);
}

std::size_t clean_polygon(std::vector<ast::Point>& points) {
  auto same = [](const ast::Point& p, const ast::Point& q) { return p.x == q.x && p.y == q.y && p.z == q.z; };
  std::size_t before = points.size();
  points.erase(std::unique(points.begin(), points.end(), same), points.end());
  while (points.size() > 1 && same(points.front(), points.back())) points.pop_back();
  // A spike: the trace goes out to a point and straight back (p[i-1] == p[i+1]),
  // as hand tracing does when it overshoots its start. Dropping the tip and
  // the repeat keeps only data points and leaves the ring simple.
  for (bool changed = true; changed && points.size() > 3;) {
    changed = false;
    const std::size_t n = points.size();
    for (std::size_t i = 0; i < n; ++i) {
      if (!same(points[(i + n - 1) % n], points[(i + 1) % n])) continue;
      std::size_t tip = i, repeat = (i + 1) % n;
      points.erase(points.begin() + static_cast<std::ptrdiff_t>(std::max(tip, repeat)));
      points.erase(points.begin() + static_cast<std::ptrdiff_t>(std::min(tip, repeat)));
      changed = true;
      break;
    }
  }
  return before - points.size();
}

double signed_area_xy(const std::vector<ast::Point>& p) {
  double a = 0;
  for (std::size_t i = 0, n = p.size(); i < n; ++i) {
    const auto& q = p[i];
    const auto& r = p[(i + 1) % n];
    a += q.x * r.y - r.x * q.y;
  }
  return a / 2;
}

std::string degenerate(const std::vector<ast::Point>& p) {
  if (p.size() < 3) return fmt::format("{} distinct point{}", p.size(), p.size() == 1 ? "" : "s");
  double lo_x = p[0].x, hi_x = p[0].x, lo_y = p[0].y, hi_y = p[0].y;
  for (const auto& q : p) {
    lo_x = std::min(lo_x, q.x), hi_x = std::max(hi_x, q.x);
    lo_y = std::min(lo_y, q.y), hi_y = std::max(hi_y, q.y);
  }
  double extent = std::max(hi_x - lo_x, hi_y - lo_y);
  // Relative to the extent, so that the test means the same in nm and in m.
  if (std::abs(signed_area_xy(p)) <= 1e-12 * extent * extent) return "no area (its points are collinear)";
  return {};
}

namespace {

bool near(const ast::Point& p, const ast::Point& q, double tol) {
  return std::abs(p.x - q.x) <= tol && std::abs(p.y - q.y) <= tol && std::abs(p.z - q.z) <= tol;
}

// Points i..j-1 of a cyclic sequence (wrapping), i.e. (j - i) mod n of them.
std::vector<ast::Point> cyclic_range(const std::vector<ast::Point>& p, std::size_t i, std::size_t j) {
  std::vector<ast::Point> out;
  std::size_t n = p.size();
  for (std::size_t k = i % n; k != j % n; k = (k + 1) % n) out.push_back(p[k]);
  return out;
}

void split_into(std::vector<ast::Point> loop, double tol, std::vector<std::vector<ast::Point>>& out, int depth) {
  // Near-repeats left by the split itself (a, a') would hide the next channel.
  std::vector<ast::Point> p;
  for (const auto& q : loop)
    if (p.empty() || !near(p.back(), q, tol)) p.push_back(q);
  while (p.size() > 1 && near(p.front(), p.back(), tol)) p.pop_back();
  std::size_t n = p.size();
  if (n < 3) return;
  if (depth < 64) {
    for (std::size_t i = 0; i < n; ++i) {
      const auto& a = p[i];
      const auto& b = p[(i + 1) % n];
      for (std::size_t j = 0; j < n; ++j) {
        if (j == i || !near(p[j], b, tol) || !near(p[(j + 1) % n], a, tol)) continue;
        // Edge a->b at i and b->a at j: the loop is b..(before b') and a'..(before a).
        split_into(cyclic_range(p, i + 1, j), tol, out, depth + 1);
        split_into(cyclic_range(p, j + 1, i), tol, out, depth + 1);
        return;
      }
    }
  }
  out.push_back(std::move(p));
}

}  // namespace

std::vector<std::vector<ast::Point>> split_keyholes(const std::vector<ast::Point>& points, double tol) {
  std::vector<std::vector<ast::Point>> out;
  split_into(points, tol, out, 0);
  return out;
}

std::array<double, 2> PolyTransform::forward(double x, double y) const {
  switch (dim) {
    case 0: return {x, y};
    case 1: return {a[0] + x, b[0] + y};
    case 2: return {a[0] + a[1] * x, b[0] + b[1] * y};
    case 3: return {a[0] + a[1] * x + a[2] * y, b[0] + b[1] * x + b[2] * y};
    default: break;
  }
  auto eval = [&](const std::array<double, 6>& c) {
    double r = c[0] + c[1] * x + c[2] * y + c[3] * x * y;
    if (dim >= 5) r += c[4] * x * x;
    if (dim >= 6) r += c[5] * y * y;
    return r;
  };
  return {eval(a), eval(b)};
}

std::optional<std::array<double, 2>> PolyTransform::inverse(double u, double v) const {
  auto solve2 = [](double m00, double m01, double m10, double m11, double r0,
                   double r1) -> std::optional<std::array<double, 2>> {
    double det = m00 * m11 - m01 * m10;
    if (!(std::abs(det) > 1e-300)) return std::nullopt;
    return std::array<double, 2>{(m11 * r0 - m01 * r1) / det, (m00 * r1 - m10 * r0) / det};
  };
  switch (dim) {
    case 0: return std::array<double, 2>{u, v};
    case 1: return std::array<double, 2>{u - a[0], v - b[0]};
    case 2: return solve2(a[1], 0, 0, b[1], u - a[0], v - b[0]);
    case 3: return solve2(a[1], a[2], b[1], b[2], u - a[0], v - b[0]);
    default: break;
  }
  // Newton from the affine part's inverse; the quadratic terms are small in practice.
  auto start = solve2(a[1], a[2], b[1], b[2], u - a[0], v - b[0]);
  double x = start ? (*start)[0] : 0, y = start ? (*start)[1] : 0;
  double scale = std::max({1.0, std::abs(u), std::abs(v)});
  for (int it = 0; it < 50; ++it) {
    auto f = forward(x, y);
    double ru = f[0] - u, rv = f[1] - v;
    if (std::abs(ru) + std::abs(rv) <= 1e-12 * scale) return std::array<double, 2>{x, y};
    auto jac = [&](const std::array<double, 6>& c) {
      double dx = c[1] + c[3] * y + (dim >= 5 ? 2 * c[4] * x : 0);
      double dy = c[2] + c[3] * x + (dim >= 6 ? 2 * c[5] * y : 0);
      return std::array<double, 2>{dx, dy};
    };
    auto ja = jac(a), jb = jac(b);
    auto step = solve2(ja[0], ja[1], jb[0], jb[1], ru, rv);
    if (!step || !std::isfinite((*step)[0]) || !std::isfinite((*step)[1])) return std::nullopt;
    x -= (*step)[0];
    y -= (*step)[1];
  }
  auto f = forward(x, y);
  if (std::abs(f[0] - u) + std::abs(f[1] - v) <= 1e-9 * scale) return std::array<double, 2>{x, y};
  return std::nullopt;
}

StackBuilder::Structure& StackBuilder::structure(const std::string& name) {
  for (auto& s : structures_)
    if (s.name == name) return s;
  structures_.push_back(Structure{name, {}});
  return structures_.back();
}

void StackBuilder::declare(const std::string& name) { structure(name); }

bool StackBuilder::wanted(const std::string& name) const {
  return select_.empty() || select_ == name || select_ == sdl_name(name);
}

void StackBuilder::add(const std::string& name, double key, const std::string& section_name,
                       std::vector<ast::Point> points, std::string contour_name) {
  auto& sec = structure(name).sections[key];
  if (sec.name.empty()) sec.name = section_name;
  sec.contours.emplace_back(std::move(contour_name), std::move(points));
}

std::vector<ImportedStructure> StackBuilder::build(Reporter& rep, std::string_view kind, const std::string& units) {
  std::vector<ImportedStructure> out;
  std::vector<std::string> empty, all;
  for (auto& s : structures_) {
    all.push_back(s.name);
    if (!wanted(s.name)) continue;
    ImportedStructure r;
    r.name = s.name;
    r.units = units;
    std::string base = sdl_name(s.name);
    for (auto& [key, sec] : s.sections) {
      if (sec.contours.empty()) continue;
      ast::Section as;
      as.name.text = sec.name;
      std::stable_sort(sec.contours.begin(), sec.contours.end(), [](const auto& p, const auto& q) {
        return std::abs(signed_area_xy(p.second)) > std::abs(signed_area_xy(q.second));
      });
      // Given names first (a repeat gets _2, ...), then the rest after the structure.
      std::set<std::string> used;
      auto fresh = [&](const std::string& stem, std::size_t from) {
        for (std::size_t k = from;; ++k) {
          std::string n = k == 1 ? stem : fmt::format("{}_{}", stem, k);
          if (used.insert(n).second) return n;
        }
      };
      for (auto& [given, pts] : sec.contours)
        if (!given.empty()) given = fresh(given, 1);
      for (auto& [given, pts] : sec.contours) {
        ast::Contour c;
        c.name.text = given.empty() ? fresh(base, 1) : given;
        c.points.assign(pts.begin(), pts.end());
        c.count = ast::Count{c.points.size(), {}};
        r.points += c.points.size();
        as.contours.push_back(std::move(c));
      }
      as.count = ast::Count{as.contours.size(), {}};
      r.contours += as.contours.size();
      r.file.sections.push_back(std::move(as));
    }
    r.sections = r.file.sections.size();
    if (r.sections == 0) {
      empty.push_back(s.name);
      continue;
    }
    out.push_back(std::move(r));
  }
  if (!select_.empty() && std::none_of(structures_.begin(), structures_.end(),
                                       [&](const Structure& s) { return wanted(s.name); })) {
    rep.error("no {} named '{}'; the file holds {}", kind, select_,
              all.empty() ? std::string("none") : fmt::format("{}", fmt::join(all, ", ")));
  } else if (!empty.empty()) {
    if (empty.size() == 1)
      rep.skipped("{} '{}' has no usable contour and is left out", kind, empty.front());
    else
      rep.skipped("{} {}s have no usable contour and are left out: {}", empty.size(), kind, fmt::join(empty, ", "));
  }
  if (out.empty() && !rep.failed() && (select_.empty() || !empty.empty()))
    rep.error("no {} with a usable contour", kind);
  return out;
}

}  // namespace sdl::import_detail
