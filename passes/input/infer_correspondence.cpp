// infer-correspondence: for stacks written without correspondence (every
// contour its own name, or all one name), decide which contours of
// consecutive sections belong together and write the decision back into the
// syntax tree: contour names (a contour continues the name of the one it is
// linked to), ADJNEXT/ADJPREV bridges without points where several contours
// meet one (lower-branches chooses the points), and a `%` comment at each
// contour saying why. Everything after it works from names and bridges as
// written, and `sdlc infer` prints the tree as annotated SDL.
// The methods are in runtime/correspondence/correspondence.hpp; --infer=name (the default)
// leaves the tree alone.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
#include <set>

#include "passes/input/contour_points.hpp"
#include "passes/pass.hpp"
#include "runtime/union_find.hpp"
#include "runtime/correspondence/correspondence.hpp"
#include "runtime/geometry/box_pairs.hpp"
#include "runtime/geometry/polygon.hpp"
#include "runtime/parallel.hpp"

namespace sdl {

std::optional<InferMethod> infer_method_from_name(std::string_view name) {
  if (name == "name") return InferMethod::Name;
  if (name == "mst") return InferMethod::Mst;
  if (name == "cylinders") return InferMethod::Cylinders;
  if (name == "overlap") return InferMethod::Overlap;
  if (name == "auto") return InferMethod::Auto;
  return std::nullopt;
}

std::string_view infer_method_name(InferMethod m) {
  switch (m) {
    case InferMethod::Name: return "name";
    case InferMethod::Mst: return "mst";
    case InferMethod::Cylinders: return "cylinders";
    case InferMethod::Overlap: return "overlap";
    case InferMethod::Auto: return "auto";
  }
  return "?";
}

namespace {


// The points of a section's contours as effective_points() gives them, one
// contour after another, into `all` (cleared first); contour c ends at
// ends[c]. One buffer for the section, not a vector per contour.
void section_points(const ast::Section& sec, std::vector<Vec3>& all, std::vector<std::size_t>& ends) {
  all.clear(), ends.clear();
  for (const auto& c : sec.contours) {
    append_effective_points(c, all);
    ends.push_back(all.size());
  }
}

// Every contour projected into one plane perpendicular to the mean section
// normal, heights along that normal. Sections on up to `threads` workers,
// each with its own buffer of points.
CorrStack project_stack(const ast::File& file, unsigned threads, const std::vector<std::optional<ir::Plane>>& known) {
  const std::size_t nsec = file.sections.size();
  const unsigned workers = resolve_threads(threads_for(nsec, 32, threads));
  // Worker w takes sections w, w + workers, ... (sections up a tree hold
  // more contours than those below), with one buffer for all of them.
  struct Buffer {
    std::vector<Vec3> all;
    std::vector<std::size_t> ends;
  };
  auto per_section = [&](auto&& f) {
    parallel_for(workers, workers, [&](std::size_t w) {
      Buffer b;
      for (std::size_t k = w; k < nsec; k += workers) {
        section_points(file.sections[k], b.all, b.ends);
        f(k, b);
      }
    });
  };
  // Each section's plane, where it has three points or more: check's, when
  // it fitted these points.
  std::vector<std::optional<ir::Plane>> planes(nsec);
  if (known.size() == nsec && std::all_of(known.begin(), known.end(), [](const auto& p) { return p.has_value(); }))
    planes = known;
  else
    per_section([&](std::size_t k, const Buffer& b) {
      if (b.all.size() >= 3) planes[k] = fit_plane(b.all).plane;
    });
  std::vector<Vec3> normals, centres;
  for (const auto& p : planes)
    if (p) normals.push_back(p->normal), centres.push_back(p->origin);
  Vec3 n{0, 0, 0};
  for (auto v : normals) n += dot(v, normals.front()) < 0 ? -v : v;
  n = norm(n) > 0 ? normalized(n) : Vec3{0, 0, 1};
  if (centres.size() >= 2 && dot(centres.back() - centres.front(), n) < 0) n = -n;
  const Vec3 e = std::abs(n.x) < 0.6 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  const Vec3 u = normalized(cross(n, e)), v = cross(n, u);
  CorrStack s;
  s.rings.resize(nsec);
  // A section's mean height along n; one without points takes its lower neighbour's.
  std::vector<double> mean(nsec, 0);
  std::vector<char> has_points(nsec, 0);
  per_section([&](std::size_t k, const Buffer& b) {
    double h = 0;
    auto& rings = s.rings[k];
    rings.resize(b.ends.size());
    for (std::size_t c = 0, first = 0; c < b.ends.size(); first = b.ends[c++]) {
      rings[c].reserve(b.ends[c] - first);
      for (std::size_t i = first; i < b.ends[c]; ++i) {
        const Vec3 p = b.all[i];
        rings[c].push_back({dot(p, u), dot(p, v)}), h += dot(p, n);
      }
    }
    if (!b.all.empty()) mean[k] = h / static_cast<double>(b.all.size()), has_points[k] = 1;
  });
  s.heights.resize(nsec, 0);
  for (std::size_t k = 0; k < nsec; ++k) s.heights[k] = has_points[k] ? mean[k] : (k ? s.heights[k - 1] : 0);
  return s;
}

double ring_gap(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  double best = std::numeric_limits<double>::infinity();
  for (auto p : a)
    for (auto q : b) best = std::min(best, norm(p - q));
  return best;
}

std::string label(const ast::Section& s, const std::string& name) { return s.name.text + "/" + name; }

// Components of each section pair: contours that tile together.
struct Pair {
  std::vector<std::vector<std::uint32_t>> lower, upper;  // per component
  std::vector<const CorrLink*> best;                     // per component: the link that carries the name
};

// The pass's phases and what they hand on, in the order they run: choose
// and run the method, report what it left out and the gaps it sees, group
// each section pair's links into components, name the contours, say why,
// choose the bridges, and write it all back into the tree.
struct Inference {
  Inference(ast::File& f, const SourceFile* s, DiagnosticEngine& d, unsigned threads, bool with_notes,
            const std::vector<std::optional<ir::Plane>>& planes)
      : file(f),
        src(s),
        diags(d),
        notes(with_notes),
        nsec(f.sections.size()),
        stack(project_stack(f, threads, planes)),
        geometry(analyse(stack, threads)),
        shapes(geometry.shapes) {}

  // The method (auto decides here) and its links.
  void run_method(InferMethod wanted);
  // Runs of open ends that move too far for the method (link_moving): linked, one remark.
  void link_moving_contours();
  // Hole-to-hole links where the contours around the holes are not linked
  // across the same pair: left out, a warning each.
  void drop_stranded_holes();
  // The links the method left out for being too long: one warning, at the nearest.
  void report_rejected();
  // Contours two sections apart that overlap with nothing linking them.
  void report_gaps();
  void group_pairs();
  void name_contours();
  void explain_links();
  void choose_bridges();
  void bridge_side(std::uint32_t k, const std::vector<std::uint32_t>& group, ast::AdjacencyKind kind,
                   std::size_t other_count);
  void write_back();

  ast::File& file;
  const SourceFile* src;
  DiagnosticEngine& diags;
  const bool notes;  // the comments saying why, and the links' reasons they quote
  const std::size_t nsec;
  const CorrStack stack;
  const CorrGeometry geometry;
  const std::vector<std::vector<ContourShape>>& shapes;
  CorrResult result;
  std::vector<CorrLink> stranded;  // left out by drop_stranded_holes
  std::string_view mname;
  std::vector<Pair> pairs;
  std::vector<std::vector<std::string>> names;                 // per section and contour
  std::vector<std::vector<std::vector<std::string>>> why;      // per section and contour
  std::vector<std::vector<std::vector<std::pair<ast::AdjacencyKind, std::string>>>> bridges;  // likewise
};

// --infer replaces whatever bridges the input wrote: say so once.
void report_written_bridges(const ast::File& file, const SourceFile* src, InferMethod infer,
                            DiagnosticEngine& diags) {
  std::size_t written_bridges = 0;
  const ast::Adjacency* first_adj = nullptr;
  for (const auto& s : file.sections)
    for (const auto& c : s.contours)
      for (const auto& a : c.adjacencies) {
        written_bridges += a.bridges.size();
        if (!first_adj) first_adj = &a;
      }
  if (first_adj)
    diags.report(DiagKind::InferReplacesBridges, {src, first_adj->keyword},
                 "--infer={} replaces the {} bridge{} written in the input with its own", infer_method_name(infer),
                 written_bridges, written_bridges == 1 ? "" : "s");
}

// One contour a section, all of one name: the names already say all there
// is to say, however far the contours move (small markers do). True when
// --infer=auto stops there.
bool auto_keeps_names(const ast::File& file, const SourceFile* src, DiagnosticEngine& diags) {
  const auto nsec = file.sections.size();
  if (nsec == 0) return false;
  bool single = true;
  for (const auto& s : file.sections)
    single = single && s.contours.size() == 1 && s.contours[0].name.text == file.sections[0].contours[0].name.text;
  if (single) {
    diags.report(DiagKind::InferMethodChosen, SourceRange{src, file.sections[0].name.span},
                 "--infer=auto chose name: every section holds one contour and all are named {}",
                 file.sections[0].contours[0].name.text);
    return true;
  }
  return false;
}

void Inference::run_method(InferMethod wanted) {
  InferMethod method = wanted;
  std::optional<CorrResult> mst;
  if (method == InferMethod::Auto) {
    auto choice = choose_method(stack, geometry, notes);
    method = choice.overlap ? InferMethod::Overlap : InferMethod::Mst;
    if (!choice.overlap) mst = std::move(choice.mst);
    diags.report(DiagKind::InferMethodChosen, nsec ? SourceRange{src, file.sections[0].name.span} : SourceRange{},
                 "--infer=auto chose {}: {:.0f}% of the {} links of a spanning tree join overlapping contours "
                 "(overlap needs {:.0f}%)",
                 infer_method_name(method), 100 * choice.share, choice.mst_links, 100 * kAutoOverlapShare);
  }
  result = mst                               ? std::move(*mst)
           : method == InferMethod::Mst       ? infer_mst(stack, geometry, notes)
           : method == InferMethod::Cylinders ? infer_cylinders(stack)
                                              : infer_overlap(stack, geometry, notes);
  mname = infer_method_name(method);
}

void Inference::link_moving_contours() {
  const auto runs = link_moving(geometry, result, notes);
  if (runs.empty()) return;
  std::size_t links = 0;
  for (const auto& run : runs) links += run.contours.size() - 1;
  // A run's contour m: its label, and where a run starts.
  auto where = [&](const MotionRun& run, std::size_t m) {
    const auto& sec = file.sections[run.section + m];
    return label(sec, sec.contours[run.contours[m]].name.text);
  };
  auto start = [&](const MotionRun& run) {
    return SourceRange{src, file.sections[run.section].contours[run.contours[0]].name.span};
  };
  const auto& first = runs.front();
  auto d = diags.report(DiagKind::InferMotion, start(first),
                        "{} link{} between contours moving clear of themselves from section to section, made by "
                        "their motion: {} run{} of alike steps, the first from {} to {} ({:.3g} a section)",
                        links, links == 1 ? "" : "s", runs.size(), runs.size() == 1 ? "" : "s",
                        where(first, 0), where(first, first.contours.size() - 1), first.step);
  constexpr std::size_t kShown = 8;
  for (std::size_t i = 1; i < runs.size() && i < kShown; ++i)
    d.note(start(runs[i]), "from {} to {} ({:.3g} a section)", where(runs[i], 0),
           where(runs[i], runs[i].contours.size() - 1), runs[i].step);
  if (runs.size() > kShown) d.note(SourceRange{}, "and {} more runs", runs.size() - kShown);
}

// A hole is a tube of empty space inside the material of the contour around
// it. Where a method links hole i of section k to hole j of k+1 but the
// contours around them are not tiled to each other (one of them ends there:
// its blob dies or merges into another), the band between the holes would
// bound no material on either side, and link-contours refuses it. Both
// holes end instead: each is closed by its section's cap (open where the
// contour around it ends too, a cavity's lid where that goes on). Where both
// contours around the holes go on through the pair, the link stays:
// mend-bands rebuilds it with the bands around it (a hole moving from one
// branch to another).
void Inference::drop_stranded_holes() {
  // Per section pair, the components of the links between contours that are
  // not holes, and which of those contours go on through the pair.
  struct Outer {
    UnionFind uf;
    std::vector<std::uint8_t> goes_on;  // lower contours, then upper
  };
  std::vector<Outer> outer;
  for (std::uint32_t k = 0; k + 1 < nsec; ++k) {
    const auto n = static_cast<std::uint32_t>(shapes[k].size() + shapes[k + 1].size());
    outer.push_back({UnionFind(n), std::vector<std::uint8_t>(n, 0)});
  }
  for (const auto& l : result.links)
    if (shapes[l.section][l.lower].depth % 2 == 0) {
      auto& o = outer[l.section];
      const auto hi = static_cast<std::uint32_t>(shapes[l.section].size()) + l.upper;
      o.uf.unite(l.lower, hi);
      o.goes_on[l.lower] = o.goes_on[hi] = 1;
    }
  auto keeps = [&](const CorrLink& l) {
    if (shapes[l.section][l.lower].depth % 2 == 0) return true;
    const int pa = shapes[l.section][l.lower].parent, pb = shapes[l.section + 1][l.upper].parent;
    if (pa < 0 || pb < 0) return false;
    auto& o = outer[l.section];
    const auto a = static_cast<std::uint32_t>(pa);
    const auto b = static_cast<std::uint32_t>(shapes[l.section].size()) + static_cast<std::uint32_t>(pb);
    return o.uf.find(a) == o.uf.find(b) || (o.goes_on[a] && o.goes_on[b]);
  };
  std::vector<CorrLink> kept;
  for (auto& l : result.links) {
    if (keeps(l)) {
      kept.push_back(std::move(l));
      continue;
    }
    const auto& ls = file.sections[l.section];
    const auto& hs = file.sections[l.section + 1];
    const auto& a = ls.contours[l.lower];
    const auto& b = hs.contours[l.upper];
    const int pa = shapes[l.section][l.lower].parent, pb = shapes[l.section + 1][l.upper].parent;
    auto around = [](const ast::Section& s, int p) {
      return p < 0 ? std::string("nothing") : label(s, s.contours[static_cast<std::size_t>(p)].name.text);
    };
    diags
        .report(DiagKind::InferHoleLink, {src, b.name.span},
                "{} left out the link from hole {} to hole {}: the contours around them ({} and {}) are not linked "
                "to each other, so the holes would meet outside the material; each hole ends in its own section",
                mname, label(ls, a.name.text), label(hs, b.name.text), around(ls, pa), around(hs, pb))
        .note({src, a.name.span}, "the hole below");
    stranded.push_back(std::move(l));
  }
  result.links = std::move(kept);
}

void Inference::report_rejected() {
  if (!result.rejected.empty()) {
    auto rej = result.rejected;
    std::stable_sort(rej.begin(), rej.end(), [](const CorrLink& a, const CorrLink& b) { return a.cost < b.cost; });
    const auto& f = rej.front();
    const auto& lo = file.sections[f.section].contours[f.lower];
    auto d = diags.report(DiagKind::InferFarLink, {src, lo.name.span},
                          "{} left out {} link{} between contours more than {} diameters apart; the nearest: {} to {} "
                          "({})",
                          mname, rej.size(), rej.size() == 1 ? "" : "s", kMaxLinkSpan,
                          label(file.sections[f.section], lo.name.text),
                          label(file.sections[f.section + 1], file.sections[f.section + 1].contours[f.upper].name.text),
                          f.why);
    d.note({src, file.sections[f.section + 1].contours[f.upper].name.span}, "the contour it would have joined");
  }
}

// Gaps: a contour with nothing linked above it and one two sections up
// lying over it (or the same downward). In serial sections that is most
// often a trace missing from the section between; the surface closes the
// end flat there, so say so.
void Inference::report_gaps() {
  std::vector<std::vector<std::uint8_t>> up(nsec), down(nsec);
  for (std::uint32_t k = 0; k < nsec; ++k) up[k].assign(shapes[k].size(), 0), down[k].assign(shapes[k].size(), 0);
  for (const auto& l : result.links) up[l.section][l.lower] = 1, down[l.section + 1][l.upper] = 1;
  // A hole whose link drop_stranded_holes left out ends for a reason said there.
  for (const auto& l : stranded) up[l.section][l.lower] = 1, down[l.section + 1][l.upper] = 1;
  // The overlaps on the workers, the reports in order.
  struct Gap {
    std::uint32_t i, j;
    double r;
  };
  std::vector<std::vector<Gap>> gaps(nsec > 2 ? nsec - 2 : 0);
  parallel_for(gaps.size(), threads_for(gaps.size(), 16, geometry.threads), [&](std::size_t k) {
    for (auto [i, j] : overlapping_boxes(boxes_of(shapes[k]), boxes_of(shapes[k + 2]))) {
      if (up[k][i] && down[k + 2][j]) continue;
      const double r = overlap_ratio(stack.rings[k][i], shapes[k][i], stack.rings[k + 2][j], shapes[k + 2][j]);
      if (!(r < kMinOverlap)) gaps[k].push_back({i, j, r});
    }
  });
  for (std::uint32_t k = 0; k < gaps.size(); ++k)
    for (const auto& [i, j, r] : gaps[k]) {
      const auto& lo = file.sections[k].contours[i];
      const auto& hi = file.sections[k + 2].contours[j];
      diags
          .report(DiagKind::InferGap, {src, lo.name.span},
                  "{} and {} overlap ({:.0f}%) two sections apart, but {} has nothing linking them: a missing "
                  "trace? {} closed flat there",
                  label(file.sections[k], lo.name.text), label(file.sections[k + 2], hi.name.text), 100 * r,
                  file.sections[k + 1].name.text,
                  up[k][i] ? "The upper one is" : down[k + 2][j] ? "The lower one is" : "Both are")
          .note({src, hi.name.span}, "the contour two sections up");
    }
}

// Components of each section pair, and the link that carries each one's name.
void Inference::group_pairs() {
  pairs.resize(nsec ? nsec - 1 : 0);
  std::vector<std::vector<const CorrLink*>> links_of(pairs.size());
  for (const auto& l : result.links) links_of[l.section].push_back(&l);
  for (std::uint32_t k = 0; k + 1 < nsec; ++k) {
    const auto nlo = static_cast<std::uint32_t>(shapes[k].size()), nhi = static_cast<std::uint32_t>(shapes[k + 1].size());
    UnionFind uf(nlo + nhi);
    const auto& links = links_of[k];
    for (const auto* l : links) uf.unite(l->lower, nlo + l->upper);
    // Each root's component, numbered in the order the links first reach them.
    constexpr std::size_t none = std::numeric_limits<std::size_t>::max();
    std::vector<std::size_t> comp(nlo + nhi, none);
    auto& p = pairs[k];
    for (const auto* l : links) {
      auto& c = comp[uf.find(l->lower)];
      if (c == none) c = p.best.size(), p.lower.emplace_back(), p.upper.emplace_back(), p.best.push_back(l);
      auto& b = p.best[c];
      auto key = [&](const CorrLink* x) {
        return std::tuple(x->cost, shapes[k][x->lower].rank, shapes[k + 1][x->upper].rank);
      };
      if (key(l) < key(b)) b = l;
    }
    for (std::uint32_t i = 0; i < nlo + nhi; ++i) {
      const std::size_t c = comp[uf.find(i)];
      if (c == none) continue;
      (i < nlo ? p.lower : p.upper)[c].push_back(i < nlo ? i : i - nlo);
    }
  }
}

// Names: a contour continues the name of the contour it is best linked to
// below; others start a new name. Original names are kept where they are
// unique in the whole file; otherwise names are numbered in canonical order.
void Inference::name_contours() {
  std::set<std::string> originals;
  std::size_t total = 0;
  for (const auto& s : file.sections)
    for (const auto& c : s.contours) originals.insert(c.name.text), ++total;
  const bool keep = originals.size() == total;
  const std::string prefix = originals.size() == 1 ? *originals.begin() + "." : "c";
  names.resize(nsec);
  std::size_t counter = 0;
  for (std::uint32_t k = 0; k < nsec; ++k) {
    names[k].assign(shapes[k].size(), {});
    if (k > 0)
      for (const auto* b : pairs[k - 1].best) names[k][b->upper] = names[k - 1][b->lower];
    std::vector<std::uint32_t> order(shapes[k].size());
    for (std::uint32_t i = 0; i < order.size(); ++i) order[shapes[k][i].rank] = i;
    for (auto i : order)
      if (names[k][i].empty())
        names[k][i] = keep ? file.sections[k].contours[i].name.text : fmt::format("{}{}", prefix, ++counter);
  }
}

// Why, per contour: the links into it from below.
void Inference::explain_links() {
  why.resize(nsec);
  for (std::uint32_t k = 0; k < nsec; ++k) why[k].resize(shapes[k].size());
  for (const auto& l : result.links)
    why[l.section + 1][l.upper].push_back(
        fmt::format("from {} ({})", label(file.sections[l.section], names[l.section][l.lower]), l.why));
  for (const auto& l : stranded)
    why[l.section + 1][l.upper].push_back(
        fmt::format("not from hole {} ({}): the contours around the two holes are not linked",
                    label(file.sections[l.section], names[l.section][l.lower]), l.why));
}

// Bridges: within each component side of two or more contours, a
// spanning tree by closest approach, so bridges stay short.
void Inference::choose_bridges() {
  bridges.resize(nsec);
  for (std::uint32_t k = 0; k < nsec; ++k) bridges[k].resize(shapes[k].size());
  for (std::uint32_t k = 0; k + 1 < nsec; ++k)
    for (std::size_t c = 0; c < pairs[k].best.size(); ++c) {
      bridge_side(k, pairs[k].lower[c], ast::AdjacencyKind::Next, pairs[k].upper[c].size());
      bridge_side(k + 1, pairs[k].upper[c], ast::AdjacencyKind::Prev, pairs[k].lower[c].size());
    }
}

// A spanning tree by closest approach over one component side's contours.
void Inference::bridge_side(std::uint32_t k, const std::vector<std::uint32_t>& group, ast::AdjacencyKind kind,
                            std::size_t other_count) {
  if (group.size() < 2) return;
  struct E {
    double d;
    std::uint32_t ra, rb, a, b;
  };
  std::vector<E> edges;
  for (std::size_t x = 0; x < group.size(); ++x)
    for (std::size_t y = x + 1; y < group.size(); ++y) {
      auto a = group[x], b = group[y];
      if (shapes[k][a].rank > shapes[k][b].rank) std::swap(a, b);
      edges.push_back({ring_gap(stack.rings[k][a], stack.rings[k][b]), shapes[k][a].rank, shapes[k][b].rank, a, b});
    }
  std::sort(edges.begin(), edges.end(),
            [](const E& p, const E& q) { return std::tie(p.d, p.ra, p.rb) < std::tie(q.d, q.ra, q.rb); });
  UnionFind uf(shapes[k].size());
  for (const auto& e : edges) {
    if (uf.find(e.a) == uf.find(e.b)) continue;
    uf.unite(e.a, e.b);
    bridges[k][e.a].push_back({kind, names[k][e.b]});
    if (!notes) continue;
    const bool next = kind == ast::AdjacencyKind::Next;
    why[k][e.a].push_back(fmt::format("{} bridge to {}: {} contours here meet {} {}", next ? "ADJNEXT" : "ADJPREV",
                                      names[k][e.b], group.size(), other_count, next ? "above" : "below"));
  }
}

// Names, bridges and why into the tree; the notes as one comment before the first section.
void Inference::write_back() {
  std::vector<ast::Comment> comments;
  if (notes) comments.reserve(std::accumulate(shapes.begin(), shapes.end(), std::size_t{1},
                                              [](std::size_t n, const auto& sec) { return n + sec.size(); }));
  for (std::uint32_t k = 0; k < nsec; ++k) {
    auto& sec = file.sections[k];
    for (std::uint32_t i = 0; i < sec.contours.size(); ++i) {
      auto& c = sec.contours[i];
      c.name.text = names[k][i];
      c.adjacencies.clear();
      const Span at{c.span.begin + 2, c.span.begin + 3};
      for (auto kind : {ast::AdjacencyKind::Prev, ast::AdjacencyKind::Next}) {
        ast::Adjacency adj;
        adj.kind = kind;
        adj.position = 0;
        adj.keyword = adj.span = at;
        for (const auto& [bk, to] : bridges[k][i])
          if (bk == kind) {
            ast::Bridge b;
            b.contour.text = to;
            b.contour.span = b.span = at;
            adj.bridges.push_back(std::move(b));
          }
        if (!adj.bridges.empty()) c.adjacencies.push_back(std::move(adj));
      }
      if (!notes) continue;
      std::string text = fmt::format(" infer {}: ", mname);
      if (why[k][i].empty()) text += "starts here, nothing below links to it";
      for (std::size_t w = 0; w < why[k][i].size(); ++w) text += (w ? "; " : "") + why[k][i][w];
      comments.push_back({std::move(text), {c.span.begin + 1, c.span.begin + 1}, true});
    }
  }
  if (!notes) return;
  if (!result.notes.empty() && nsec) {
    std::string text = fmt::format(" infer {}:", mname);
    for (const auto& n : result.notes) text += " " + n + ";";
    text.pop_back();
    const std::uint32_t at = file.sections[0].span.begin ? file.sections[0].span.begin - 1 : 0;
    comments.push_back({std::move(text), {at, at}, true});
  }
  auto& all = file.comments;
  all.insert(all.end(), comments.begin(), comments.end());
  std::stable_sort(all.begin(), all.end(), [](const ast::Comment& a, const ast::Comment& b) { return a.span.begin < b.span.begin; });
}

}  // namespace

void run_infer_correspondence(Unit& unit, const CompileOptions& options, DiagnosticEngine& diags) {
  if (options.infer == InferMethod::Name) return;
  report_written_bridges(unit.ast, unit.source, options.infer, diags);
  if (options.infer == InferMethod::Auto && auto_keeps_names(unit.ast, unit.source, diags)) return;
  const bool notes = !unit.tree_dropped_after_lowering;
  Inference inf(unit.ast, unit.source, diags, options.threads, notes, unit.section_planes);
  inf.run_method(options.infer);
  inf.link_moving_contours();
  inf.drop_stranded_holes();
  inf.report_rejected();
  inf.report_gaps();
  inf.group_pairs();
  inf.name_contours();
  if (notes) inf.explain_links();
  inf.choose_bridges();
  inf.write_back();
}

}  // namespace sdl
