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

namespace {

// Row pairs (a, b), a < b, of consecutive visits of one vertex along rows
// 0..len of a ring read from position `shift` (row r is position
// (shift + r) % len; row len is row 0 again). A run of triangles fanning rows
// a..b to one vertex of the other ring would use that span from both visits.
// limit[r] is the largest a of a pair with b <= r (-1 when none): a run
// ending at row r must start after it.
std::vector<long> run_limits(std::span<const std::uint32_t> ids, std::size_t shift) {
  const std::size_t len = ids.size();
  std::map<std::uint32_t, std::vector<std::size_t>> rows;
  for (std::size_t r = 0; r < len; ++r) rows[ids[(shift + r) % len]].push_back(r);
  std::vector<long> limit(len + 1, -1);
  for (auto& [v, rs] : rows) {
    if (rs.size() < 2) continue;
    if (rs.front() == 0) rs.push_back(len);
    for (std::size_t k = 0; k + 1 < rs.size(); ++k)
      limit[rs[k + 1]] = std::max(limit[rs[k + 1]], static_cast<long>(rs[k]));
  }
  for (std::size_t r = 1; r <= len; ++r) limit[r] = std::max(limit[r], limit[r - 1]);
  return limit;
}

// A monotone queue of run starts (row, value), smallest value in front.
struct RunQueue {
  std::vector<std::pair<long, double>> q;
  std::size_t head = 0;
  void clear() { q.clear(), head = 0; }
  void push(long r, double v) {
    if (!(v < std::numeric_limits<double>::infinity())) return;
    while (q.size() > head && q.back().second >= v) q.pop_back();
    q.emplace_back(r, v);
  }
  void drop_through(long limit) {
    while (head < q.size() && q[head].first <= limit) ++head;
  }
  bool empty() const { return head >= q.size(); }
  const std::pair<long, double>& front() const { return q[head]; }
};

}  // namespace

std::optional<Tiling> tile_composite_band(std::span<const Vec3> P, std::span<const Vec3> Q,
                                          std::span<const std::uint32_t> lower, std::span<const std::uint32_t> upper) {
  const std::size_t m = P.size(), n = Q.size();
  if (m < 2 || n < 2) return std::nullopt;
  const Visits vp(lower), vq(upper);
  const double inf = std::numeric_limits<double>::infinity();
  // The path through the (m + 1) x (n + 1) grid alternates runs of P steps
  // (triangles on P edges fanned to one Q point) and runs of Q steps. hp:
  // the cheapest arrival at a cell by a P run, gq: by a Q run; with where
  // that run started, for the way back.
  const std::size_t cells = (m + 1) * (n + 1);
  std::vector<double> hp(cells), gq(cells);
  std::vector<std::uint32_t> hp_start(cells), gq_start(cells);
  auto at = [&](std::size_t i, std::size_t j) { return i * (n + 1) + j; };
  const std::vector<long> limit_p = run_limits(lower, 0);
  std::vector<RunQueue> column(n + 1);
  RunQueue row;
  std::vector<double> cp(n + 1);  // per column: area of the P triangles of rows 0..i-1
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
      const std::vector<long> limit_q = run_limits(upper, t);
      std::fill(hp.begin(), hp.end(), inf);
      std::fill(gq.begin(), gq.end(), inf);
      std::fill(cp.begin(), cp.end(), 0.0);
      for (auto& c : column) c.clear();
      for (std::size_t i = 0; i <= m; ++i) {
        row.clear();
        double cq = 0;  // area of the Q triangles of this row, columns 0..j-1
        for (std::size_t j = 0; j <= n; ++j) {
          const std::size_t c = at(i, j);
          if (i > 0) cp[j] += area(P[i - 1], P[i % m], Q[q_of(j)]);
          if (j > 0) cq += area(P[i % m], Q[q_of(j)], Q[q_of(j - 1)]);
          if (!allowed(i % m, q_of(j))) {
            column[j].clear();
            row.clear();
            continue;
          }
          if (i == 0 && j == 0) {
            hp[c] = gq[c] = 0;
          } else {
            // A P run into (i, j) starts where a Q run (or the start) left column j.
            column[j].drop_through(limit_p[i]);
            if (!column[j].empty()) {
              hp[c] = cp[j] + column[j].front().second;
              hp_start[c] = static_cast<std::uint32_t>(column[j].front().first);
            }
            row.drop_through(limit_q[j]);
            if (!row.empty()) {
              gq[c] = cq + row.front().second;
              gq_start[c] = static_cast<std::uint32_t>(row.front().first);
            }
          }
          column[j].push(static_cast<long>(i), gq[c] - cp[j]);
          row.push(static_cast<long>(j), hp[c] - cq);
        }
      }
      const double total = std::min(hp[at(m, n)], gq[at(m, n)]);
      if (!(total < inf)) continue;
      Tiling tiling;
      tiling.cost = total;
      const auto M = static_cast<std::uint32_t>(m);
      bool by_p = hp[at(m, n)] <= gq[at(m, n)];
      for (std::size_t i = m, j = n; i > 0 || j > 0; by_p = !by_p) {
        if (by_p) {
          const std::size_t r = hp_start[at(i, j)];
          const auto qi = M + static_cast<std::uint32_t>(q_of(j));
          for (; i > r; --i)
            tiling.triangles.push_back({static_cast<std::uint32_t>(i - 1), static_cast<std::uint32_t>(i % m), qi});
        } else {
          const std::size_t s = gq_start[at(i, j)];
          for (; j > s; --j)
            tiling.triangles.push_back({static_cast<std::uint32_t>(i % m), M + static_cast<std::uint32_t>(q_of(j)),
                                        M + static_cast<std::uint32_t>(q_of(j - 1))});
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
