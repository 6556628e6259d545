// link_moving (correspondence.hpp): runs of far links between open ends.
#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>

#include <fmt/format.h>

#include "runtime/correspondence/correspondence.hpp"

namespace sdl {
namespace {

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
// Open ends compared per section pair at most: the search is all pairs of
// them, and sections holding thousands of unlinked contours are not a
// moving branch.
constexpr std::size_t kMaxOpenPairs = std::size_t{1} << 20;

double distance(const ContourShape& a, const ContourShape& b) { return norm(a.fit.centre - b.fit.centre); }

bool alike(const ContourShape& a, const ContourShape& b) {
  const double lo = std::min(a.fit.size(), b.fit.size()), hi = std::max(a.fit.size(), b.fit.size());
  return a.depth == b.depth && lo > 0 && hi <= kMotionSize * lo;
}

// The nearest of `candidates` in `to` to shape `a` (ties by rank), or kNone.
std::uint32_t nearest(const ContourShape& a, const std::vector<ContourShape>& to,
                      const std::vector<std::uint32_t>& candidates) {
  std::uint32_t best = kNone;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::uint32_t j : candidates) {
    const double d = distance(a, to[j]);
    if (d < best_d || (d == best_d && best != kNone && to[j].rank < to[best].rank)) best = j, best_d = d;
  }
  return best;
}

// next[k][i]: the contour of section k + 1 that open end i of section k
// pairs with, or kNone.
std::vector<std::vector<std::uint32_t>> far_pairs(const std::vector<std::vector<ContourShape>>& shapes,
                                                  const CorrResult& r) {
  const std::size_t nsec = shapes.size();
  std::vector<std::vector<std::uint8_t>> up(nsec), down(nsec);
  for (std::size_t k = 0; k < nsec; ++k) up[k].assign(shapes[k].size(), 0), down[k].assign(shapes[k].size(), 0);
  for (const auto& l : r.links) up[l.section][l.lower] = 1, down[l.section + 1][l.upper] = 1;
  std::vector<std::vector<std::uint32_t>> next(nsec);
  for (std::size_t k = 0; k + 1 < nsec; ++k) {
    next[k].assign(shapes[k].size(), kNone);
    std::vector<std::uint32_t> lo, hi;
    for (std::uint32_t i = 0; i < shapes[k].size(); ++i)
      if (!up[k][i]) lo.push_back(i);
    for (std::uint32_t j = 0; j < shapes[k + 1].size(); ++j)
      if (!down[k + 1][j]) hi.push_back(j);
    if (lo.empty() || hi.empty() || lo.size() * hi.size() > kMaxOpenPairs) continue;
    for (std::uint32_t i : lo) {
      const std::uint32_t j = nearest(shapes[k][i], shapes[k + 1], hi);
      if (j == kNone || nearest(shapes[k + 1][j], shapes[k], lo) != i) continue;
      const auto &a = shapes[k][i], &b = shapes[k + 1][j];
      if (alike(a, b) && distance(a, b) > kMotionStep * std::max(a.fit.size(), b.fit.size())) next[k][i] = j;
    }
  }
  return next;
}

// Consecutive steps agree: the second within half the longer's length of the first.
bool agree(Vec2 s, Vec2 t) { return norm(s - t) <= 0.5 * std::max(norm(s), norm(t)); }

}  // namespace

std::vector<MotionRun> link_moving(const CorrGeometry& geometry, CorrResult& r, bool explain) {
  const auto& shapes = geometry.shapes;
  const std::size_t nsec = shapes.size();
  std::vector<MotionRun> runs;
  if (nsec < kMotionRun + 1) return runs;
  const auto next = far_pairs(shapes, r);
  std::vector<std::vector<std::uint8_t>> reached(nsec);
  for (std::size_t k = 0; k < nsec; ++k) reached[k].assign(shapes[k].size(), 0);
  for (std::size_t k = 0; k + 1 < nsec; ++k)
    for (std::uint32_t j : next[k])
      if (j != kNone) reached[k + 1][j] = 1;
  // Each chain of far pairs from its first contour, cut where a step does
  // not agree with the one before; the pieces of kMotionRun links or more are runs.
  auto centre = [&](std::size_t k, std::uint32_t i) { return shapes[k][i].fit.centre; };
  for (std::uint32_t k0 = 0; k0 + 1 < nsec; ++k0)
    for (std::uint32_t i0 = 0; i0 < shapes[k0].size(); ++i0) {
      if (next[k0][i0] == kNone || reached[k0][i0]) continue;
      std::vector<std::uint32_t> chain{i0};
      for (std::uint32_t k = k0; k + 1 < nsec && next[k][chain.back()] != kNone; ++k)
        chain.push_back(next[k][chain.back()]);
      std::size_t start = 0;  // first contour of the current piece
      auto close = [&](std::size_t end) {  // contours start..end
        if (end - start < kMotionRun) return;
        MotionRun run{k0 + static_cast<std::uint32_t>(start), {chain.begin() + start, chain.begin() + end + 1}, 0};
        for (std::size_t m = start; m < end; ++m)
          run.step += norm(centre(k0 + m + 1, chain[m + 1]) - centre(k0 + m, chain[m]));
        run.step /= static_cast<double>(end - start);
        runs.push_back(std::move(run));
      };
      for (std::size_t m = 1; m + 1 < chain.size(); ++m) {
        const Vec2 s = centre(k0 + m, chain[m]) - centre(k0 + m - 1, chain[m - 1]);
        const Vec2 t = centre(k0 + m + 1, chain[m + 1]) - centre(k0 + m, chain[m]);
        if (!agree(s, t)) close(m), start = m;
      }
      close(chain.size() - 1);
    }
  // In canonical order (section, then rank), whatever order the file lists contours in.
  std::sort(runs.begin(), runs.end(), [&](const MotionRun& a, const MotionRun& b) {
    return std::pair(a.section, shapes[a.section][a.contours[0]].rank) <
           std::pair(b.section, shapes[b.section][b.contours[0]].rank);
  });
  // The new links apart, then merged in: sorting all of them again moved
  // every link's reason string (10 k links on the vessel tree, 3 ms).
  std::vector<CorrLink> added;
  for (const auto& run : runs)
    for (std::size_t m = 0; m + 1 < run.contours.size(); ++m) {
      const auto k = run.section + static_cast<std::uint32_t>(m);
      const auto &a = shapes[k][run.contours[m]], &b = shapes[k + 1][run.contours[m + 1]];
      CorrLink l;
      l.section = k, l.lower = run.contours[m], l.upper = run.contours[m + 1];
      l.cost = distance(a, b) / std::max(a.fit.size(), b.fit.size());
      if (explain)
        l.why = fmt::format("moving: centres {:.2f} diameters apart, in a run of {} links that step alike", l.cost,
                            run.contours.size() - 1);
      added.push_back(std::move(l));
    }
  std::sort(added.begin(), added.end());
  // A refused far link that a run makes is no longer refused.
  r.rejected.erase(std::remove_if(r.rejected.begin(), r.rejected.end(),
                                  [&](const CorrLink& x) { return std::binary_search(added.begin(), added.end(), x); }),
                   r.rejected.end());
  const auto middle = static_cast<std::ptrdiff_t>(r.links.size());
  r.links.insert(r.links.end(), std::make_move_iterator(added.begin()), std::make_move_iterator(added.end()));
  std::inplace_merge(r.links.begin(), r.links.begin() + middle, r.links.end());
  return runs;
}

}  // namespace sdl
