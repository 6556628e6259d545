#include "runtime/tiling/composite_band.hpp"

#include "runtime/geometry/tri_intersect.hpp"

#include <algorithm>
#include <limits>
#include <map>
#include <set>
#include <utility>
#include <vector>

namespace sdl {
namespace {

double area(Vec3 a, Vec3 b, Vec3 c) { return 0.5 * norm(cross(b - a, c - a)); }

// For each ring position, whether its vertex repeats in the ring, and
// whether this is its first / last visit.
struct Visits {
  std::vector<char> repeated, first, last;
  explicit Visits(std::span<const std::uint32_t> ids) : repeated(ids.size()), first(ids.size()), last(ids.size()) {
    std::map<std::uint32_t, std::vector<std::size_t>> at;
    for (std::size_t i = 0; i < ids.size(); ++i) at[ids[i]].push_back(i);
    for (auto& [v, pos] : at) {
      if (pos.size() < 2) continue;
      for (auto p : pos) repeated[p] = 1;
      first[pos.front()] = 1;
      last[pos.back()] = 1;
    }
  }
  bool any() const { return std::find(repeated.begin(), repeated.end(), 1) != repeated.end(); }
};

// Two triangles of the band cross (other than at shared vertex ids). Pairs
// are screened by bounding boxes; O(T^2) boxes for T triangles.
bool band_self_intersects(std::span<const Vec3> P, std::span<const Vec3> Q, std::span<const std::uint32_t> lower,
                          std::span<const std::uint32_t> upper, const Tiling& t) {
  const auto m = static_cast<std::uint32_t>(P.size());
  auto pos = [&](std::uint32_t l) { return l < m ? P[l] : Q[l - m]; };
  auto id = [&](std::uint32_t l) { return l < m ? lower[l] : upper[l - m]; };
  struct Box {
    Vec3 lo, hi;
  };
  std::vector<detail::TrianglePoints> pts;
  std::vector<Triangle> ids;
  std::vector<Box> boxes;
  for (const auto& tri : t.triangles) {
    detail::TrianglePoints tp{pos(tri[0]), pos(tri[1]), pos(tri[2])};
    if (detail::is_collinear(tp)) continue;
    Box b{tp[0], tp[0]};
    for (auto p : tp) {
      b.lo = {std::min(b.lo.x, p.x), std::min(b.lo.y, p.y), std::min(b.lo.z, p.z)};
      b.hi = {std::max(b.hi.x, p.x), std::max(b.hi.y, p.y), std::max(b.hi.z, p.z)};
    }
    pts.push_back(tp);
    ids.push_back({id(tri[0]), id(tri[1]), id(tri[2])});
    boxes.push_back(b);
  }
  for (std::size_t i = 0; i < pts.size(); ++i)
    for (std::size_t j = i + 1; j < pts.size(); ++j) {
      const Box &a = boxes[i], &b = boxes[j];
      if (a.hi.x < b.lo.x || b.hi.x < a.lo.x || a.hi.y < b.lo.y || b.hi.y < a.lo.y || a.hi.z < b.lo.z ||
          b.hi.z < a.lo.z)
        continue;
      if (detail::triangles_intersect_improperly(pts[i], ids[i], pts[j], ids[j])) return true;
    }
  return false;
}

}  // namespace

bool band_repeats_edge(std::span<const std::uint32_t> lower, std::span<const std::uint32_t> upper, const Tiling& t) {
  const auto m = static_cast<std::uint32_t>(lower.size());
  auto id = [&](std::uint32_t local) { return local < m ? lower[local] : upper[local - m]; };
  std::set<std::pair<std::uint32_t, std::uint32_t>> seen;
  for (const auto& tri : t.triangles)
    for (int e = 0; e < 3; ++e)
      if (!seen.emplace(id(tri[e]), id(tri[(e + 1) % 3])).second) return true;
  return false;
}

std::optional<Tiling> tile_composite_band(std::span<const Vec3> P, std::span<const Vec3> Q,
                                          std::span<const std::uint32_t> lower, std::span<const std::uint32_t> upper) {
  const std::size_t m = P.size(), n = Q.size();
  if (m < 2 || n < 2) return std::nullopt;
  const Visits vp(lower), vq(upper);
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> cost((m + 1) * (n + 1));
  std::vector<char> from((m + 1) * (n + 1));
  auto at = [&](std::size_t i, std::size_t j) { return i * (n + 1) + j; };
  std::vector<Tiling> candidates;  // one per variant and start, without repeated edges

  // Each variant lets a pair of repeated vertices be spanned at one chosen
  // visit of each (first or last), so the pair's edge is used at most once.
  for (int variant = 0; variant < 4; ++variant) {
    const auto& pick_p = variant & 1 ? vp.last : vp.first;
    const auto& pick_q = variant & 2 ? vq.last : vq.first;
    auto allowed = [&](std::size_t p, std::size_t q) {
      return !(vp.repeated[p] && vq.repeated[q]) || (pick_p[p] && pick_q[q]);
    };
    const std::size_t stride = n <= 64 ? 1 : n / 64;
    for (std::size_t t = 0; t < n; t += stride) {
      if (!allowed(0, t)) continue;
      auto q_of = [&](std::size_t j) { return (t + j) % n; };
      std::fill(cost.begin(), cost.end(), inf);
      cost[at(0, 0)] = 0;
      for (std::size_t i = 0; i <= m; ++i)
        for (std::size_t j = 0; j <= n; ++j) {
          if ((i == 0 && j == 0) || !allowed(i % m, q_of(j))) continue;
          double c = inf;
          char how = 0;
          if (i > 0 && cost[at(i - 1, j)] < inf) {
            double v = cost[at(i - 1, j)] + area(P[i - 1], P[i % m], Q[q_of(j)]);
            if (v < c) c = v, how = 1;
          }
          if (j > 0 && cost[at(i, j - 1)] < inf) {
            double v = cost[at(i, j - 1)] + area(P[i % m], Q[q_of(j)], Q[q_of(j - 1)]);
            if (v < c) c = v, how = 2;
          }
          cost[at(i, j)] = c;
          from[at(i, j)] = how;
        }
      double total = cost[at(m, n)];
      if (!(total < inf)) continue;
      Tiling tiling;
      tiling.cost = total;
      const auto M = static_cast<std::uint32_t>(m);
      for (std::size_t i = m, j = n; i > 0 || j > 0;) {
        auto qi = static_cast<std::uint32_t>(q_of(j));
        if (from[at(i, j)] == 1) {
          tiling.triangles.push_back({static_cast<std::uint32_t>(i - 1), static_cast<std::uint32_t>(i % m), M + qi});
          --i;
        } else {
          tiling.triangles.push_back(
              {static_cast<std::uint32_t>(i % m), M + qi, M + static_cast<std::uint32_t>(q_of(j - 1))});
          --j;
        }
      }
      std::reverse(tiling.triangles.begin(), tiling.triangles.end());
      if (!band_repeats_edge(lower, upper, tiling)) candidates.push_back(std::move(tiling));
    }
    if (!vp.any() || !vq.any()) break;  // the variants differ only where both sides repeat
  }
  if (candidates.empty()) return std::nullopt;
  // The cheapest whose triangles do not cross; else the cheapest.
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Tiling& a, const Tiling& b) { return a.cost < b.cost; });
  for (std::size_t i = 0; i < candidates.size(); ++i)
    if (!band_self_intersects(P, Q, lower, upper, candidates[i])) return std::move(candidates[i]);
  return std::move(candidates.front());
}

}  // namespace sdl
