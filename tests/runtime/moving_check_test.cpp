// MovingCheck (runtime/mesh/moving_check.hpp): after points move along
// their segments, the crossings with a moved triangle are found, as the
// full checker finds them, and pairs of unmoved triangles are not re-tested.
#include "runtime/mesh/moving_check.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <set>

#include "runtime/mesh/mesh_check.hpp"

using namespace sdl;

namespace {

// n x n unit squares of a grid in the plane z = 0, two triangles each.
Mesh sheet(int n, double z) {
  Mesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.add_vertex({double(i), double(j), z}, {});
  auto id = [&](int i, int j) { return static_cast<std::uint32_t>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      m.add_triangle({id(i, j), id(i + 1, j), id(i + 1, j + 1)}, {});
      m.add_triangle({id(i, j), id(i + 1, j + 1), id(i, j + 1)}, {});
    }
  return m;
}

// The checker's exact pair search on m's triangles at positions p, every
// crossing pair kept.
MeshReport pair_search(const Mesh& m, const std::vector<Vec3>& p) {
  Mesh now = m;
  now.positions = p;
  MeshCheckOptions o;
  o.require_closed = false;
  o.layered_proof = false;
  o.pairs_kept = std::numeric_limits<std::size_t>::max();
  return check_mesh(now, o);
}

}  // namespace

TEST_CASE("a moving check finds the crossings of moved triangles as the checker does", "[moving_check]") {
  // Two parallel sheets 1 apart; points of the upper one may move down to z = -1.
  Mesh m = sheet(6, 0);
  const Mesh upper = sheet(6, 1);
  const auto base = static_cast<std::uint32_t>(m.positions.size());
  for (const Vec3& p : upper.positions) m.add_vertex(p, {});
  for (Triangle t : upper.triangles) m.add_triangle({t[0] + base, t[1] + base, t[2] + base}, {});
  std::vector<Vec3> low = m.positions;
  for (std::size_t v = base; v < low.size(); ++v) low[v].z = -1;
  const MovingCheck moving(m.triangles, m.positions, low);
  std::vector<std::uint32_t> all(m.triangles.size());
  for (std::uint32_t t = 0; t < all.size(); ++t) all[t] = t;
  CHECK(moving.crossings(m.positions, all).empty());

  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<Vec3> p = m.positions;
    std::vector<std::uint32_t> moved;
    for (std::uint32_t v = base; v < p.size(); ++v)
      if (rng() % 5 == 0) p[v].z = 1 - 2.0 * (rng() % 1000) / 1000.0;  // on its segment
    for (std::uint32_t t = 0; t < m.triangles.size(); ++t)
      for (auto v : m.triangles[t])
        if (!(p[v] == m.positions[v])) {
          moved.push_back(t);
          break;
        }
    const MeshReport full = pair_search(m, p);
    const auto found = moving.crossings(p, moved);
    CHECK(found.size() == full.self_intersections);
    CHECK(found == full.intersecting_pairs);
    // Only the moved triangles are tested: naming none finds nothing.
    CHECK(moving.crossings(p, {}).empty());
  }
}

TEST_CASE("a moving check finds crossings among triangles of every size, small and long", "[moving_check]") {
  // Separate random triangles whose sizes span four orders of magnitude, as
  // a fitted mesh's are where sections are far apart: the long ones sit on
  // the grid's upper levels, and some of them and of the small ones move.
  std::mt19937 rng(11);
  auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * (rng() % 100000) / 100000.0; };
  for (int trial = 0; trial < 12; ++trial) {
    Mesh m;
    for (int t = 0; t < 300; ++t) {
      const double size = std::pow(10.0, uniform(-1.5, 2.5));
      const Vec3 c{uniform(0, 100), uniform(0, 100), uniform(0, 100)};
      for (int k = 0; k < 3; ++k)
        m.add_vertex({c.x + size * uniform(-1, 1), c.y + size * uniform(-1, 1), c.z + size * uniform(-0.2, 0.2)}, {});
      const auto v = static_cast<std::uint32_t>(3 * t);
      m.add_triangle({v, v + 1, v + 2}, {});
    }
    std::vector<Vec3> other = m.positions;
    for (auto& p : other) p = p + Vec3{uniform(-3, 3), uniform(-3, 3), uniform(-3, 3)};
    const MovingCheck moving(m.triangles, m.positions, other);
    std::vector<Vec3> p = m.positions;
    std::vector<std::uint32_t> moved;
    for (std::uint32_t t = 0; t < m.triangles.size(); ++t) {
      if (rng() % 3 != 0) continue;
      moved.push_back(t);
      const double s = uniform(0, 1);
      for (auto v : m.triangles[t]) p[v] = m.positions[v] + s * (other[v] - m.positions[v]);
    }
    const MeshReport full = pair_search(m, p);
    // Pairs of two unmoved triangles are not the moving check's to find.
    std::vector<std::array<std::uint32_t, 2>> expected;
    const std::set<std::uint32_t> is_moved(moved.begin(), moved.end());
    for (const auto& pair : full.intersecting_pairs)
      if (is_moved.count(pair[0]) || is_moved.count(pair[1])) expected.push_back(pair);
    CHECK(full.self_intersections > 0);
    CHECK(moving.crossings(p, moved) == expected);
  }
}
