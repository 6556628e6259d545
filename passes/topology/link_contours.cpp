// link-contours: the linking rule of the language reference. Between
// sections k and k+1, contours of k are grouped by their ADJNEXT bridges and
// contours of k+1 by their ADJPREV bridges (connected components; a contour
// without bridges is its own group). A group of k is linked to a group of
// k+1 when they share a contour name; each linked pair is tiled composite to
// composite. A group linked to several groups that no bridge joins is an
// error naming the contours and the bridge to add; with --auto-bridges the
// pass adds that bridge itself (between the closest contours of the two
// groups, points left to lower-branches) and says so in a remark. Linked
// contours form tubes, numbered here.
#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <numeric>
#include <string>

#include "passes/pass.hpp"
#include "runtime/union_find.hpp"

namespace sdl {
namespace {

// Groups of one section's contours under the bridges of one direction, each
// group sorted, groups ordered by their first contour.
std::vector<std::vector<std::uint32_t>> groups_of(const ir::Section& s, ir::Direction dir) {
  UnionFind uf(s.contours.size());
  for (const auto& b : s.bridges)
    if (b.direction == dir) uf.unite(b.a, b.b);
  // A set's root is its first member, so groups open in order of it.
  std::vector<std::vector<std::uint32_t>> out;
  std::vector<std::uint32_t> group_of_root(s.contours.size());
  for (std::uint32_t i = 0; i < s.contours.size(); ++i) {
    const std::uint32_t root = uf.find(i);
    if (root == i) {
      group_of_root[i] = static_cast<std::uint32_t>(out.size());
      out.push_back({i});
    } else {
      out[group_of_root[root]].push_back(i);
    }
  }
  return out;
}

std::string names(const ir::Section& s, const std::vector<std::uint32_t>& group) {
  std::string out;
  for (std::size_t i = 0; i < group.size(); ++i) {
    if (i) out += i + 1 == group.size() ? " and " : ", ";
    out += s.name + "/" + s.contours[group[i]].name;
  }
  return out;
}

double closest_distance(const ir::Contour& a, const ir::Contour& b) {
  double best = INFINITY;
  for (auto p : a.points)
    for (auto q : b.points) best = std::min(best, norm(p - q));
  return best;
}

// --auto-bridges: joins groups x and y of section s (both linked to `via`
// in section `other`) by a bridge between their closest contours.
void add_auto_bridge(ir::Section& s, ir::Direction dir, const std::vector<std::uint32_t>& x,
                     const std::vector<std::uint32_t>& y, const std::string& via, const ir::Section& other,
                     DiagnosticEngine& diags) {
  std::uint32_t a = x.front(), b = y.front();
  double best = INFINITY;
  for (auto cx : x)
    for (auto cy : y)
      if (double d = closest_distance(s.contours[cx], s.contours[cy]); d < best) best = d, a = cx, b = cy;
  ir::Bridge br;
  br.direction = dir;
  br.a = a;
  br.b = b;
  br.has_points = false;
  br.automatic = true;
  br.range = s.contours[a].name_range;
  const char* kw = dir == ir::Direction::Next ? "ADJNEXT" : "ADJPREV";
  br.why = fmt::format("added by --auto-bridges: {}/{} and {}/{} both link to {} in {}", s.name, s.contours[a].name,
                       s.name, s.contours[b].name, via, other.name);
  s.bridges.push_back(br);
  diags.report(DiagKind::AutoBridge, s.contours[a].name_range,
               "added {{ {} {{ {} }} }} to {}/{}: {}/{} and {}/{} both link to {} in {}", kw, s.contours[b].name, s.name,
               s.contours[a].name, s.name, s.contours[a].name, s.name, s.contours[b].name, via, other.name)
      .note(s.contours[b].name_range, "the other end of the bridge; --emit=sdl writes the points chosen");
}

bool is_hole(const ir::Contour& c) { return c.depth % 2 == 1; }

// A hole is tiled only to a hole: one named like a contour that is not a
// hole would open to the outside between the sections.
bool parity_matches(const ir::Section& lo, std::uint32_t c, const ir::Section& hi,
                    const std::vector<std::uint32_t>& group, DiagnosticEngine& diags) {
  const auto& a = lo.contours[c];
  for (auto d : group) {
    const auto& b = hi.contours[d];
    if (b.name != a.name || is_hole(a) == is_hole(b)) continue;
    const auto& h = is_hole(a) ? a : b;
    const auto& hs = is_hole(a) ? lo : hi;
    const auto& o = is_hole(a) ? b : a;
    const auto& os = is_hole(a) ? hi : lo;
    diags.report(DiagKind::NotImplemented, o.name_range,
                 "{}/{} is a hole but {}/{} is not: a hole that opens to the outside between sections cannot be "
                 "compiled yet",
                 hs.name, h.name, os.name, o.name)
        .note(h.name_range, "{}/{} declared here; with another name it is capped in {}", hs.name, h.name, hs.name);
    return false;
  }
  return true;
}

// The contour that encloses contour c of section s, or -1.
int parent_of(const ir::Section& s, std::uint32_t c) { return s.contours[c].parent; }

// A tiled hole must stay inside the material it is a hole of: the contours
// around its two ends are tiled to each other. (An island may leave its hole:
// it lies in empty space either way.) Where they are not but both go on
// through the section pair (a hole that moves from one branch to another),
// no tiling gives the surface: the link is left to mend-bands, which
// rebuilds it with the bands around it from the regions the contours bound.
// Where one of them ends there, it is not compiled yet.
void check_hole_links(Unit& unit, DiagnosticEngine& diags) {
  const ir::Stack& stack = unit.stack;
  auto goes_on = [&](std::uint32_t k, int c, bool up) {
    for (const auto& o : stack.links)
      if (o.lower_section + (up ? 0 : 1) == k) {
        const auto& side = up ? o.lower : o.upper;
        if (std::find(side.begin(), side.end(), static_cast<std::uint32_t>(c)) != side.end()) return true;
      }
    return false;
  };
  for (std::size_t li = 0; li < stack.links.size(); ++li) {
    const auto& link = stack.links[li];
    const auto& lo = stack.sections[link.lower_section];
    const auto& hi = stack.sections[link.lower_section + 1];
    if (link.lower.empty() || link.upper.empty() || !is_hole(lo.contours[link.lower.front()])) continue;
    const int pl = parent_of(lo, link.lower.front()), ph = parent_of(hi, link.upper.front());
    bool ok = pl >= 0 && ph >= 0;
    if (ok) {
      ok = false;
      for (const auto& o : stack.links)
        if (o.lower_section == link.lower_section &&
            std::find(o.lower.begin(), o.lower.end(), static_cast<std::uint32_t>(pl)) != o.lower.end() &&
            std::find(o.upper.begin(), o.upper.end(), static_cast<std::uint32_t>(ph)) != o.upper.end())
          ok = true;
    }
    if (ok) continue;
    if (pl >= 0 && ph >= 0 && goes_on(link.lower_section, pl, true) && goes_on(link.lower_section + 1, ph, false)) {
      unit.crossing_links.push_back(static_cast<std::uint32_t>(li));
      continue;
    }
    const auto& a = lo.contours[link.lower.front()];
    const auto& b = hi.contours[link.upper.front()];
    diags.report(DiagKind::NotImplemented, b.name_range,
                 "{}/{} and {}/{} are tiled to each other, but the contours around them are not: a hole that "
                 "changes the contour it lies in cannot be compiled yet",
                 lo.name, a.name, hi.name, b.name)
        .note(a.name_range, "{}/{} declared here", lo.name, a.name);
  }
}

// A bridge between a hole and a contour that is not one: not compiled yet.
// True when there is one (each reported).
bool report_mixed_bridges(const ir::Stack& stack, DiagnosticEngine& diags) {
  const auto nsec = stack.sections.size();
  bool mixed = false;
  for (std::size_t k = 0; k < nsec; ++k) {
    const auto& sec = stack.sections[k];
    for (const auto& b : sec.bridges)
      if ((b.direction == ir::Direction::Next ? k + 1 < nsec : k > 0) && b.a < sec.contours.size() && b.b < sec.contours.size() &&
          is_hole(sec.contours[b.a]) != is_hole(sec.contours[b.b])) {
        const auto& h = is_hole(sec.contours[b.a]) ? sec.contours[b.a] : sec.contours[b.b];
        const auto& o = is_hole(sec.contours[b.a]) ? sec.contours[b.b] : sec.contours[b.a];
        diags.report(DiagKind::NotImplemented, b.range,
                     "a bridge from hole {}/{} to {}/{}, which is not a hole: a hole that opens to the outside "
                     "cannot be compiled yet",
                     sec.name, h.name, sec.name, o.name);
        mixed = true;
      }
  }
  return mixed;
}

// The groups of sections k (by ADJNEXT) and k+1 (by ADJPREV) and the
// bipartite edges between them: up[g] the groups of k+1 that group g of k
// shares a name with, down[h] likewise.
struct GroupLinks {
  std::vector<std::vector<std::uint32_t>> gl, gh;
  std::vector<std::vector<std::size_t>> up, down;
};

GroupLinks link_groups(ir::Section& lo, ir::Section& hi, const CompileOptions& options, DiagnosticEngine& diags) {
  GroupLinks out;
  auto& [gl, gh, up, down] = out;
  // With --auto-bridges, join the groups of one ambiguity and look again;
  // each round removes a group, so this ends.
  for (bool again = true; again;) {
    again = false;
    gl = groups_of(lo, ir::Direction::Next);
    gh = groups_of(hi, ir::Direction::Prev);
    std::unordered_map<std::string_view, std::size_t> hi_group_of_name;
    hi_group_of_name.reserve(hi.contours.size());
    for (std::size_t h = 0; h < gh.size(); ++h)
      for (auto c : gh[h]) hi_group_of_name.emplace(hi.contours[c].name, h);
    // Bipartite edges between groups.
    up.assign(gl.size(), {});
    down.assign(gh.size(), {});
    for (std::size_t g = 0; g < gl.size(); ++g) {
      for (auto c : gl[g]) {
        auto it = hi_group_of_name.find(lo.contours[c].name);
        if (it == hi_group_of_name.end()) continue;
        if (!parity_matches(lo, c, hi, gh[it->second], diags)) continue;
        if (std::find(up[g].begin(), up[g].end(), it->second) == up[g].end()) {
          up[g].push_back(it->second);
          down[it->second].push_back(g);
        }
      }
    }
    if (!options.auto_bridges) break;
    for (std::size_t g = 0; g < gl.size() && !again; ++g)
      if (up[g].size() >= 2) {
        add_auto_bridge(hi, ir::Direction::Prev, gh[up[g][0]], gh[up[g][1]], names(lo, gl[g]), lo, diags);
        again = true;
      }
    for (std::size_t h = 0; h < gh.size() && !again; ++h)
      if (down[h].size() >= 2) {
        add_auto_bridge(lo, ir::Direction::Next, gl[down[h][0]], gl[down[h][1]], names(hi, gh[h]), hi, diags);
        again = true;
      }
  }
  return out;
}

// A group linked to two or more groups that no bridge joins: an error each,
// with the bridge to add. True when there is one.
bool report_ambiguous(const GroupLinks& links, const ir::Section& lo, const ir::Section& hi, DiagnosticEngine& diags) {
  const auto& [gl, gh, up, down] = links;
  bool bad = false;
  for (std::size_t g = 0; g < gl.size(); ++g) {
    if (up[g].size() < 2) continue;
    bad = true;
    std::vector<std::uint32_t> others;
    for (auto h : up[g]) others.insert(others.end(), gh[h].begin(), gh[h].end());
    std::sort(others.begin(), others.end());
    const auto& first = hi.contours[gh[up[g][0]].front()];
    const auto& second = hi.contours[gh[up[g][1]].front()];
    diags.report(DiagKind::AmbiguousLink, lo.contours[gl[g].front()].name_range,
                 "{} (joined by ADJNEXT) link to {} in {}, which no ADJPREV bridge joins", names(lo, gl[g]),
                 names(hi, others), hi.name)
        .note(first.name_range, "add {{ ADJPREV {{ {} }} }} to {}/{} to join them (or compile with --auto-bridges)",
              second.name, hi.name, first.name);
  }
  for (std::size_t h = 0; h < gh.size(); ++h) {
    if (down[h].size() < 2) continue;
    bad = true;
    std::vector<std::uint32_t> others;
    for (auto g : down[h]) others.insert(others.end(), gl[g].begin(), gl[g].end());
    std::sort(others.begin(), others.end());
    const auto& first = lo.contours[gl[down[h][0]].front()];
    const auto& second = lo.contours[gl[down[h][1]].front()];
    diags.report(DiagKind::AmbiguousLink, hi.contours[gh[h].front()].name_range,
                 "{} (joined by ADJPREV) link to {} in {}, which no ADJNEXT bridge joins", names(hi, gh[h]),
                 names(lo, others), lo.name)
        .note(first.name_range, "add {{ ADJNEXT {{ {} }} }} to {}/{} to join them (or compile with --auto-bridges)",
              second.name, lo.name, first.name);
  }
  return bad;
}

// Number tubes in order of first appearance; a name used by two tubes
// (a tube that ends and a later one that starts) gets a suffix. A contour
// linked to nothing is in no tube.
void number_tubes(ir::Stack& stack, const std::vector<std::uint32_t>& base, const std::vector<std::uint8_t>& linked,
                  UnionFind& tubes, const CompileOptions& options, DiagnosticEngine& diags) {
  const auto nsec = stack.sections.size();
  constexpr std::uint32_t kNone = ~0u;
  std::vector<std::uint32_t> tube_of_root(base[nsec], kNone);
  std::unordered_map<std::string_view, int> uses;
  auto& tube_names = stack.mesh.tube_names;
  tube_names.clear();
  for (std::uint32_t k = 0; k < nsec; ++k) {
    auto& sec = stack.sections[k];
    for (std::uint32_t i = 0; i < sec.contours.size(); ++i) {
      auto& c = sec.contours[i];
      std::uint32_t id = base[k] + i;
      if (!linked[id]) {
        // Under --lone=slab extrude-lone says what becomes of it instead.
        if (!slabs_lone(stack, options))
          diags.report(DiagKind::IsolatedContour, c.name_range,
                       "{}/{} {}; it makes no surface (--lone=slab would extrude it)", sec.name, c.name,
                       unlinked_reason(options));
        c.tube = ir::kNoTube;
        continue;
      }
      std::uint32_t& tube = tube_of_root[tubes.find(id)];
      if (tube == kNone) {
        tube = static_cast<std::uint32_t>(tube_names.size());
        int n = ++uses[c.name];
        tube_names.push_back(n == 1 ? c.name : fmt::format("{}#{}", c.name, n));
      }
      c.tube = tube;
    }
  }
  for (auto& l : stack.links) l.tube = stack.sections[l.lower_section].contours[l.lower.front()].tube;
}

}  // namespace

std::string unlinked_reason(const CompileOptions& options) {
  if (options.infer == InferMethod::Name) return "has no same-named contour in a neighbouring section";
  return fmt::format("is linked to no contour of a neighbouring section by --infer={}",
                     infer_method_name(options.infer));
}

void run_link_contours(Unit& unit, const CompileOptions& options, DiagnosticEngine& diags) {
  ir::Stack& stack = unit.stack;
  stack.links.clear();
  const auto nsec = stack.sections.size();
  // Global contour numbering for tube assignment.
  std::vector<std::uint32_t> base(nsec + 1, 0);
  for (std::size_t k = 0; k < nsec; ++k)
    base[k + 1] = base[k] + static_cast<std::uint32_t>(stack.sections[k].contours.size());
  UnionFind tubes(base[nsec]);
  std::vector<std::uint8_t> linked(base[nsec], 0);
  if (report_mixed_bridges(stack, diags)) return;

  for (std::uint32_t k = 0; k + 1 < nsec; ++k) {
    auto& lo = stack.sections[k];
    auto& hi = stack.sections[k + 1];
    const GroupLinks links = link_groups(lo, hi, options, diags);
    const auto& [gl, gh, up, down] = links;
    if (report_ambiguous(links, lo, hi, diags)) {
      // Reported above; these contours are not isolated, only badly joined.
      for (std::size_t g = 0; g < gl.size(); ++g)
        if (!up[g].empty())
          for (auto c : gl[g]) linked[base[k] + c] = 1;
      for (std::size_t h = 0; h < gh.size(); ++h)
        if (!down[h].empty())
          for (auto c : gh[h]) linked[base[k + 1] + c] = 1;
      continue;
    }
    for (std::size_t g = 0; g < gl.size(); ++g) {
      if (up[g].empty()) continue;
      ir::Link link;
      link.lower_section = k;
      link.lower = gl[g];
      link.upper = gh[up[g][0]];
      for (auto c : link.lower) linked[base[k] + c] = 1;
      for (auto c : link.upper) linked[base[k + 1] + c] = 1;
      for (auto c : link.lower) tubes.unite(base[k] + c, base[k + 1] + link.upper[0]);
      for (auto c : link.upper) tubes.unite(base[k + 1] + c, base[k + 1] + link.upper[0]);
      stack.links.push_back(std::move(link));
    }
  }

  unit.crossing_links.clear();
  check_hole_links(unit, diags);
  if (diags.has_errors()) return;  // an ambiguous link leaves no tubes to number
  number_tubes(stack, base, linked, tubes, options, diags);
}

}  // namespace sdl
