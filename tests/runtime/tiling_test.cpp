// tile_contours against an independent brute force, plus the band's
// invariants: size, edge use, orientation, invariance, degenerate input.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <map>
#include <numbers>
#include <random>
#include <utility>

#include "bench/dissimilar_pairs.hpp"
#include "bench/wavy_tube.hpp"
#include "runtime/tiling/tiling.hpp"

using namespace sdl;

namespace {

constexpr TilingMetric kMetrics[] = {TilingMetric::Area, TilingMetric::SpanLength, TilingMetric::Volume};

// A random planar ring, counter-clockwise seen from +z: star-shaped (random
// radii) or convex (an ellipse), random centre, size and height.
std::vector<Vec3> random_ring(std::mt19937& rng, int n, bool convex, Vec3 centre, double size) {
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<double> angles(static_cast<std::size_t>(n));
  for (double& a : angles) a = 2 * std::numbers::pi * u(rng);
  std::sort(angles.begin(), angles.end());
  const double ex = 0.5 + u(rng), ey = 0.5 + u(rng), rot = 2 * std::numbers::pi * u(rng);
  std::vector<Vec3> ring;
  for (double a : angles) {
    const double r = convex ? 1.0 : 0.4 + u(rng);
    const double x = ex * r * std::cos(a), y = ey * r * std::sin(a);
    ring.push_back({centre.x + size * (x * std::cos(rot) - y * std::sin(rot)),
                    centre.y + size * (x * std::sin(rot) + y * std::cos(rot)), centre.z});
  }
  return ring;
}

// A smooth lobed outline r(t) = 1 + sum a_k sin((k + 1) t), turned by `turn`,
// sampled at n sorted random angles.
std::vector<Vec3> smooth_ring(std::mt19937& rng, int n, const std::array<double, 4>& a, double turn, Vec3 centre,
                              double size) {
  std::uniform_real_distribution<double> u(0, 2 * std::numbers::pi);
  std::vector<double> angles(static_cast<std::size_t>(n));
  for (double& t : angles) t = u(rng);
  std::sort(angles.begin(), angles.end());
  std::vector<Vec3> ring;
  for (double t : angles) {
    double r = 1;
    for (std::size_t k = 0; k < a.size(); ++k) r += a[k] * std::sin(static_cast<double>(k + 1) * t);
    ring.push_back({centre.x + size * r * std::cos(t + turn), centre.y + size * r * std::sin(t + turn), centre.z});
  }
  return ring;
}

std::vector<Vec3> circle(int n, double radius, double z, double phase = 0) {
  std::vector<Vec3> ring;
  for (int i = 0; i < n; ++i) {
    const double a = phase + 2 * std::numbers::pi * i / n;
    ring.push_back({radius * std::cos(a), radius * std::sin(a), z});
  }
  return ring;
}

// The costing frame, written again from the header's contract.
struct Frame {
  std::vector<Vec3> p, q;
  Vec3 ref;
};

Frame frame(const std::vector<Vec3>& P, const std::vector<Vec3>& Q, bool normalize) {
  Frame f{P, Q, {}};
  if (normalize) {
    auto mean = [](const std::vector<Vec3>& v) {
      Vec3 c;
      for (auto p : v) c += p;
      return (1.0 / static_cast<double>(v.size())) * c;
    };
    auto radius = [](const std::vector<Vec3>& v, Vec3 c) {
      double s = 0;
      for (auto p : v) s += norm(p - c);
      s /= static_cast<double>(v.size());
      return s > 0 ? s : 1.0;
    };
    auto newell = [](const std::vector<Vec3>& v) {
      Vec3 a;
      for (std::size_t i = 0; i < v.size(); ++i) a += cross(v[i], v[(i + 1) % v.size()]);
      return a;
    };
    const Vec3 cp = mean(P), cq = mean(Q);
    const double sp = radius(P, cp), sq = radius(Q, cq);
    Vec3 axis = normalized(newell(P) + newell(Q));
    if (norm(axis) == 0) axis = normalized(cq - cp);
    if (norm(axis) == 0) axis = {0, 0, 1};
    const double h = dot(cq - cp, axis) / ((sp + sq) / 2);
    for (auto& p : f.p) p = (1 / sp) * (p - cp);
    for (auto& q : f.q) q = (1 / sq) * (q - cq) + h * axis;
  }
  Vec3 c;
  for (auto p : f.p) c += p;
  for (auto q : f.q) c += q;
  f.ref = (1.0 / static_cast<double>(f.p.size() + f.q.size())) * c;
  return f;
}

// Cost of one tile: H is (P_i, P_i+1, Q_j), adding span P_i+1-Q_j; V is
// (P_i, Q_j+1, Q_j), adding span P_i-Q_j+1.
double tile_cost(const Frame& f, TilingMetric metric, bool h, std::size_t i, std::size_t j) {
  const std::size_t m = f.p.size(), n = f.q.size();
  const Vec3 a = f.p[i % m];
  const Vec3 b = h ? f.p[(i + 1) % m] : f.q[(j + 1) % n];
  const Vec3 c = f.q[j % n];
  switch (metric) {
    case TilingMetric::Area: return 0.5 * norm(cross(b - a, c - a));
    case TilingMetric::SpanLength: return h ? norm(b - c) : norm(a - b);
    case TilingMetric::Volume: return -dot(a - f.ref, cross(b - f.ref, c - f.ref)) / 6;
  }
  return 0;
}

// Every tiling is a monotone lattice path from some (s, t) to (s + m, t + n);
// try every start with a plain DP over the whole (m + 1) x (n + 1) grid.
double brute_force(const Frame& f, TilingMetric metric) {
  const std::size_t m = f.p.size(), n = f.q.size();
  double best = INFINITY;
  for (std::size_t s = 0; s < m; ++s)
    for (std::size_t t = 0; t < n; ++t) {
      std::vector<double> D((m + 1) * (n + 1), INFINITY);
      D[0] = 0;
      for (std::size_t i = 0; i <= m; ++i)
        for (std::size_t j = 0; j <= n; ++j) {
          double& d = D[i * (n + 1) + j];
          if (i > 0) d = std::min(d, D[(i - 1) * (n + 1) + j] + tile_cost(f, metric, true, s + i - 1, t + j));
          if (j > 0) d = std::min(d, D[i * (n + 1) + j - 1] + tile_cost(f, metric, false, s + i, t + j - 1));
        }
      best = std::min(best, D.back());
    }
  return best;
}

// The cost of the triangles as given, recomputed from their vertices.
double cost_of(const Frame& f, TilingMetric metric, const std::vector<Triangle>& tris) {
  const std::uint32_t m = static_cast<std::uint32_t>(f.p.size());
  double c = 0;
  for (const auto& t : tris) {
    if (t[1] < m) c += tile_cost(f, metric, true, t[0], t[2] - m);  // (P_i, P_i+1, Q_j)
    else c += tile_cost(f, metric, false, t[0], t[2] - m);          // (P_i, Q_j+1, Q_j)
  }
  return c;
}

// Band structure: m + n triangles; each is (P_i, P_i+1, Q_j) or (P_i, Q_j+1, Q_j);
// each contour edge once; each span used as often in one direction as in the
// other (twice each way when the cycle fans one point to a whole contour).
void check_band(const std::vector<Triangle>& tris, std::uint32_t m, std::uint32_t n) {
  REQUIRE(tris.size() == m + n);
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  std::vector<int> p_edges(m), q_edges(n);
  for (const auto& t : tris) {
    REQUIRE(t[0] < m);
    REQUIRE(t[2] >= m);
    REQUIRE(t[2] < m + n);
    if (t[1] < m) {
      REQUIRE(t[1] == (t[0] + 1) % m);
      ++p_edges[t[0]];
    } else {
      REQUIRE(t[1] < m + n);
      REQUIRE(t[1] - m == (t[2] - m + 1) % n);
      ++q_edges[t[2] - m];
    }
    for (int e = 0; e < 3; ++e) ++directed[{t[e], t[(e + 1) % 3]}];
  }
  for (int c : p_edges) REQUIRE(c == 1);
  for (int c : q_edges) REQUIRE(c == 1);
  for (auto [e, c] : directed) {
    const bool p_edge = e.first < m && e.second < m;
    const bool q_edge = e.first >= m && e.second >= m;
    if (p_edge || q_edge) REQUIRE(c == 1);
    else REQUIRE(directed[{e.second, e.first}] == c);
  }
}

double tolerance(double reference) { return 1e-9 * (1 + std::abs(reference)); }

}  // namespace

TEST_CASE("exact tiling equals the brute-force optimum on random small pairs", "[tiling]") {
  std::mt19937 rng(12345);
  std::uniform_int_distribution<int> size(3, 7);
  std::uniform_real_distribution<double> u(-1, 1);
  int cases = 0;
  for (int trial = 0; trial < 1500; ++trial) {
    const int m = size(rng), n = size(rng);
    const double s = std::exp2(4 * u(rng));
    const Vec3 c{5 * u(rng), 5 * u(rng), 3 * u(rng)};
    const auto P = random_ring(rng, m, trial % 3 == 0, c, s);
    const auto Q = random_ring(rng, n, trial % 5 == 0, c + Vec3{u(rng) * s, u(rng) * s, s * (0.2 + u(rng) + 1)},
                               s * std::exp2(u(rng)));
    const bool normalize = trial % 4 != 3;
    const Frame f = frame(P, Q, normalize);
    for (TilingMetric metric : kMetrics) {
      INFO("trial " << trial << " m " << m << " n " << n << " metric " << metric_name(metric)
                    << " normalize " << normalize);
      const double brute = brute_force(f, metric);
      TilingOptions opt{metric, TilingSearch::Exact, normalize};
      const Tiling exact = tile_contours(P, Q, opt);
      check_band(exact.triangles, static_cast<std::uint32_t>(m), static_cast<std::uint32_t>(n));
      REQUIRE(exact.cost == Approx(brute).margin(tolerance(brute)));
      REQUIRE(cost_of(f, metric, exact.triangles) == Approx(exact.cost).margin(tolerance(brute)));

      opt.search = TilingSearch::FixedStart;
      const Tiling fixed = tile_contours(P, Q, opt);
      check_band(fixed.triangles, static_cast<std::uint32_t>(m), static_cast<std::uint32_t>(n));
      REQUIRE(fixed.cost >= brute - tolerance(brute));
      REQUIRE(cost_of(f, metric, fixed.triangles) == Approx(fixed.cost).margin(tolerance(brute)));
      ++cases;
    }
  }
  CHECK(cases == 4500);
}

TEST_CASE("exact tiling matches an all-starts DP on medium pairs", "[tiling]") {
  // Deep recursion and both orientations of the cut (m < n, m > n).
  std::mt19937 rng(777);
  std::uniform_int_distribution<int> size(8, 40);
  for (int trial = 0; trial < 60; ++trial) {
    const int m = size(rng), n = size(rng);
    const auto P = random_ring(rng, m, false, {0, 0, 0}, 1);
    const auto Q = random_ring(rng, n, trial % 2 == 0, {0.3, -0.2, 0.7}, 1.3);
    const Frame f = frame(P, Q, true);
    for (TilingMetric metric : kMetrics) {
      INFO("trial " << trial << " m " << m << " n " << n << " metric " << metric_name(metric));
      const double brute = brute_force(f, metric);
      const Tiling exact = tile_contours(P, Q, {metric, TilingSearch::Exact, true});
      check_band(exact.triangles, static_cast<std::uint32_t>(m), static_cast<std::uint32_t>(n));
      REQUIRE(exact.cost == Approx(brute).margin(tolerance(brute)));
    }
  }
}

TEST_CASE("branch and bound never cuts the optimum", "[tiling]") {
  // Medium and larger pairs, similar (the bound closes early) and dissimilar
  // (deep recursion), both cut orientations: the same cost as the plain
  // divide and conquer, and a tiling of that cost.
  std::mt19937 rng(4242);
  std::uniform_int_distribution<int> size(10, 160);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 150; ++trial) {
    const int m = size(rng), n = trial % 3 == 0 ? m : size(rng);
    const auto P = random_ring(rng, m, trial % 4 == 0, {0, 0, 0}, 1);
    const double spacing = trial % 2 ? 0.05 : 0.8;
    const auto Q = random_ring(rng, n, trial % 5 == 0, {0.2 * u(rng), 0.2 * u(rng), spacing}, 1 + 0.3 * u(rng));
    const Frame f = frame(P, Q, true);
    for (TilingMetric metric : kMetrics) {
      INFO("trial " << trial << " m " << m << " n " << n << " metric " << metric_name(metric));
      TilingOptions opt{metric, TilingSearch::Exact, true};
      opt.plan = TilingPlan::Tables;  // the only search with the bound
      const Tiling bounded = tile_contours(P, Q, opt);
      opt.bound = false;
      const Tiling plain = tile_contours(P, Q, opt);
      check_band(bounded.triangles, static_cast<std::uint32_t>(m), static_cast<std::uint32_t>(n));
      REQUIRE(bounded.cost == Approx(plain.cost).margin(1e-12 * (1 + std::abs(plain.cost))));
      REQUIRE(cost_of(f, metric, bounded.triangles) == Approx(bounded.cost).margin(tolerance(plain.cost)));
    }
  }
}

TEST_CASE("tiling of concentric circles faces outward", "[tiling]") {
  for (auto [m, n] : {std::pair{12, 12}, {7, 19}, {30, 5}, {3, 3}}) {
    const auto P = circle(m, 1.0, 0.0, 0.1);
    const auto Q = circle(n, 1.5, 1.0, 0.37);
    for (TilingMetric metric : kMetrics)
      for (TilingSearch search : {TilingSearch::Exact, TilingSearch::FixedStart}) {
        INFO("m " << m << " n " << n << " " << metric_name(metric) << " " << search_name(search));
        const Tiling t = tile_contours(P, Q, {metric, search, true});
        check_band(t.triangles, static_cast<std::uint32_t>(m), static_cast<std::uint32_t>(n));
        auto at = [&](std::uint32_t v) {
          return v < static_cast<std::uint32_t>(m) ? P[v] : Q[v - static_cast<std::uint32_t>(m)];
        };
        for (const auto& tri : t.triangles) {
          const Vec3 a = at(tri[0]), b = at(tri[1]), c = at(tri[2]);
          const Vec3 normal = cross(b - a, c - a);
          const Vec3 mid = (1.0 / 3) * (a + b + c);
          REQUIRE(normal.x * mid.x + normal.y * mid.y > 0);
        }
      }
  }
}

TEST_CASE("the chosen tiling is invariant under translation and scaling of both contours", "[tiling]") {
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 200; ++trial) {
    const int m = 5 + trial % 40, n = 5 + (trial * 7) % 37;
    auto P = random_ring(rng, m, false, {0, 0, 0}, 1);
    auto Q = random_ring(rng, n, false, {0.2, 0.1, 1.0}, 1.2);
    const double s = trial % 2 ? 1e-6 * (1 + std::abs(u(rng))) : 1e6 * (1 + std::abs(u(rng)));
    const Vec3 shift = s * Vec3{10 * u(rng), 10 * u(rng), 10 * u(rng)};
    std::vector<Vec3> P2, Q2;
    for (auto p : P) P2.push_back(s * p + shift);
    for (auto q : Q) Q2.push_back(s * q + shift);
    for (TilingMetric metric : kMetrics)
      for (TilingSearch search : {TilingSearch::Exact, TilingSearch::FixedStart})
        for (bool normalize : {true, false}) {
          INFO("trial " << trial << " " << metric_name(metric) << " " << search_name(search) << " normalize "
                        << normalize);
          const Tiling a = tile_contours(P, Q, {metric, search, normalize});
          const Tiling b = tile_contours(P2, Q2, {metric, search, normalize});
          REQUIRE(a.triangles == b.triangles);
          REQUIRE(a.triangles.front()[0] == 0);
          REQUIRE(a.triangles.front()[1] == 1);
        }
  }
}

TEST_CASE("degenerate contour sizes do not crash", "[tiling]") {
  const auto ring5 = circle(5, 1, 1);
  const std::vector<Vec3> one{{0, 0, 0}};
  const auto two = circle(2, 1, 0);
  for (TilingMetric metric : kMetrics)
    for (TilingSearch search : {TilingSearch::Exact, TilingSearch::FixedStart}) {
      const TilingOptions opt{metric, search, true};
      CHECK(tile_contours({}, ring5, opt).triangles.empty());
      CHECK(tile_contours(ring5, {}, opt).triangles.empty());
      // A single point: a fan over the other ring's edges.
      const Tiling fan = tile_contours(one, ring5, opt);
      REQUIRE(fan.triangles.size() == 5);
      for (const auto& t : fan.triangles) CHECK(t[0] == 0);
      CHECK(tile_contours(ring5, std::span(one), opt).triangles.size() == 5);
      CHECK(tile_contours(one, std::span(one), opt).triangles.empty());
      // Two points: two back-to-back triangles over the "edges" 0-1 and 1-0.
      check_band(tile_contours(two, ring5, opt).triangles, 2, 5);
      check_band(tile_contours(ring5, two, opt).triangles, 5, 2);
      // Coincident points everywhere: no crash, a band all the same.
      const std::vector<Vec3> flat(4, Vec3{1, 1, 1});
      check_band(tile_contours(flat, flat, opt).triangles, 4, 4);
    }
}

TEST_CASE("fixed start is never better than exact on larger wavy pairs", "[tiling]") {
  std::mt19937 rng(2024);
  for (int trial = 0; trial < 20; ++trial) {
    const int m = 60 + 13 * trial, n = 300 - 9 * trial;
    const auto P = random_ring(rng, m, false, {0, 0, 0}, 1);
    const auto Q = random_ring(rng, n, false, {0.1, 0, 0.5}, 1);
    for (TilingMetric metric : kMetrics) {
      const Tiling e = tile_contours(P, Q, {metric, TilingSearch::Exact, true});
      const Tiling f = tile_contours(P, Q, {metric, TilingSearch::FixedStart, true});
      check_band(e.triangles, static_cast<std::uint32_t>(m), static_cast<std::uint32_t>(n));
      check_band(f.triangles, static_cast<std::uint32_t>(m), static_cast<std::uint32_t>(n));
      REQUIRE(f.cost >= e.cost - tolerance(e.cost));
    }
  }
}

TEST_CASE("every kernel level gives bitwise the same tiling", "[tiling]") {
  // TilingIsa caps the kernels (levels above the CPU's fall back), so this
  // compares the SIMD paths with the baseline wherever it runs. Sizes around
  // the vector widths, both cut orientations, and exact ties (equal circles,
  // repeated points) for the closest pair of FixedStart.
  std::mt19937 rng(31337);
  std::uniform_int_distribution<int> size(3, 90);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 120; ++trial) {
    const int m = trial < 20 ? 3 + trial : size(rng), n = trial % 3 == 0 ? m : size(rng);
    std::vector<Vec3> P, Q;
    if (trial % 5 == 0) {
      P = circle(m, 1.0, 0.0), Q = circle(n, 1.0, 0.3);
    } else {
      P = random_ring(rng, m, trial % 4 == 0, {0, 0, 0}, 1);
      Q = random_ring(rng, n, false, {0.2 * u(rng), 0.2 * u(rng), trial % 2 ? 0.05 : 0.7}, 1 + 0.3 * u(rng));
      if (trial % 7 == 0) Q[static_cast<std::size_t>(n / 2)] = Q[0];
    }
    for (TilingMetric metric : kMetrics)
      for (TilingSearch search : {TilingSearch::Exact, TilingSearch::FixedStart})
        for (bool normalize : {true, false}) {
          INFO("trial " << trial << " m " << m << " n " << n << " " << metric_name(metric) << " "
                        << search_name(search) << " normalize " << normalize);
          for (TilingPlan plan : {TilingPlan::Pruned, TilingPlan::Tables}) {
            TilingOptions opt{metric, search, normalize};
            opt.plan = plan;
            opt.isa = TilingIsa::Baseline;
            const Tiling base = tile_contours(P, Q, opt);
            for (TilingIsa isa : {TilingIsa::Avx2, TilingIsa::Avx512, TilingIsa::Best}) {
              opt.isa = isa;
              const Tiling t = tile_contours(P, Q, opt);
              REQUIRE(std::memcmp(&t.cost, &base.cost, sizeof(double)) == 0);
              REQUIRE(t.triangles == base.triangles);
            }
          }
        }
  }
}

TEST_CASE("pruning the grid changes no tiling", "[tiling]") {
  // Pruned visits only the vertices its lower bounds cannot rule out; Full
  // runs the same DP over all of them. Same bits, for both searches, on
  // pairs that are close (the bounds prune hard), far, offset, scaled, not
  // apart along the axis (no bound from the gap), with ties (equal circles,
  // repeated points) and on the benchmark tube's rings.
  std::mt19937 rng(99);
  std::uniform_int_distribution<int> size(3, 120);
  std::uniform_real_distribution<double> u(-1, 1);
  int kept = 0, handed_over = 0;
  auto same = [&](const std::vector<Vec3>& P, const std::vector<Vec3>& Q, bool normalize) {
    for (TilingSearch search : {TilingSearch::Exact, TilingSearch::FixedStart}) {
      INFO(search_name(search) << " normalize " << normalize);
      TilingOptions opt{TilingMetric::Area, search, normalize};
      const Tiling pruned = tile_contours(P, Q, opt);
      opt.plan = TilingPlan::Full;
      const Tiling full = tile_contours(P, Q, opt);
      opt.plan = TilingPlan::Tables;
      const Tiling tables = tile_contours(P, Q, opt);
      REQUIRE(tables.tabulated);
      // Where the bounds do not apply (or do not settle Exact) both take the tables.
      REQUIRE(full.tabulated == pruned.tabulated);
      const Tiling& twin = pruned.tabulated ? tables : full;
      REQUIRE(std::memcmp(&pruned.cost, &twin.cost, sizeof(double)) == 0);
      REQUIRE(pruned.triangles == twin.triangles);
      REQUIRE(tables.cost == Approx(full.cost).margin(tolerance(full.cost)));
      ++(pruned.tabulated ? handed_over : kept);
    }
  };
  for (int trial = 0; trial < 300; ++trial) {
    const int m = size(rng), n = trial % 3 == 0 ? m : size(rng);
    INFO("trial " << trial << " m " << m << " n " << n);
    std::vector<Vec3> P, Q;
    const double scale = std::exp2(20 * u(rng));
    if (trial % 6 == 0) {
      P = circle(m, scale, 0.0), Q = circle(n, scale, 0.02 * scale);
    } else if (trial % 2 == 0) {  // neighbouring sections of one smooth shape
      const std::array<double, 4> a{0.2 * u(rng), 0.1 * u(rng), 0.05 * u(rng), 0.03 * u(rng)};
      const double turn = 0.05 * u(rng), grow = 1 + 0.05 * u(rng);
      P = smooth_ring(rng, m, a, 0, {0, 0, 0}, scale);
      Q = smooth_ring(rng, n, a, turn, {0.05 * u(rng) * scale, 0.05 * u(rng) * scale, 0.04 * scale}, grow * scale);
    } else {
      P = random_ring(rng, m, trial % 4 == 0, {0, 0, 0}, scale);
      const double spacing = trial % 5 == 0 ? 0 : trial % 2 ? 0.03 : 0.8;  // 0: the same plane
      Q = random_ring(rng, n, trial % 4 == 1, {0.2 * u(rng) * scale, 0.2 * u(rng) * scale, spacing * scale},
                      scale * (1 + 0.3 * u(rng)));
      if (trial % 7 == 0) Q[static_cast<std::size_t>(n / 2)] = Q[0];
    }
    same(P, Q, trial % 8 != 7);
  }
  for (int s = 0; s < 40; s += 3) {
    const auto P = bench::wavy_tube_ring(s, 40, 200), Q = bench::wavy_tube_ring(s + 1, 40, 200);
    INFO("tube section " << s);
    same(P, Q, true);
  }
  // Both ways are exercised: most pairs stay pruned, the same-plane ones go
  // to the tables.
  CHECK(kept > 400);
  CHECK(handed_over > 30);
}

TEST_CASE("sections that differ in shape tile to the optimum of every start", "[tiling]") {
  // Pairs whose outline changes a lot (bench/dissimilar_pairs.hpp, and
  // random lobed outlines against circles and turned ellipses): Exact, by
  // whichever search it takes, gives bitwise what it gives over every vertex
  // (Full), the optimum of an all-starts DP on the small ones, the tables'
  // cost on the larger ones, and FixedStart never beats it. The shapes that
  // differ most go to the tables at once, the bump and slightly changed
  // outlines stay pruned.
  std::mt19937 rng(1313);
  std::uniform_real_distribution<double> u(-1, 1);
  int tabulated = 0, pruned = 0;
  auto check = [&](const std::vector<Vec3>& P, const std::vector<Vec3>& Q, bool brute) {
    TilingOptions opt{TilingMetric::Area, TilingSearch::Exact, true};
    const Tiling exact = tile_contours(P, Q, opt);
    opt.plan = TilingPlan::Full;
    const Tiling full = tile_contours(P, Q, opt);
    opt.plan = TilingPlan::Tables;
    const Tiling tables = tile_contours(P, Q, opt);
    check_band(exact.triangles, static_cast<std::uint32_t>(P.size()), static_cast<std::uint32_t>(Q.size()));
    REQUIRE(exact.tabulated == full.tabulated);
    REQUIRE(std::memcmp(&exact.cost, &full.cost, sizeof(double)) == 0);
    REQUIRE(exact.triangles == full.triangles);
    REQUIRE(exact.cost == Approx(tables.cost).margin(tolerance(tables.cost)));
    if (brute) REQUIRE(exact.cost == Approx(brute_force(frame(P, Q, true), TilingMetric::Area)).margin(tolerance(exact.cost)));
    const Tiling fixed = tile_contours(P, Q, {TilingMetric::Area, TilingSearch::FixedStart, true});
    REQUIRE(fixed.cost >= exact.cost - tolerance(exact.cost));
    ++(exact.tabulated ? tabulated : pruned);
    return exact.tabulated;
  };
  for (int which = 0; which < bench::kDissimilarPairs; ++which)
    for (int n : {12, 30, 120, 400}) {
      INFO("case " << which << " n " << n);
      const auto [P, Q] = bench::dissimilar_pair(which, n);
      const bool tables = check(P, Q, n <= 30);
      if (n == 400 && which < 2) CHECK(tables);   // far beyond the gap bounds
      if (n == 400 && which == 2) CHECK(!tables); // the bump stays pruned
    }
  for (int trial = 0; trial < 40; ++trial) {
    const int m = 20 + trial * 7, n = trial % 3 == 0 ? m : 30 + trial * 5;
    INFO("trial " << trial << " m " << m << " n " << n);
    const std::array<double, 4> a{0.3 * u(rng), 0.3 * u(rng), 0.2 * u(rng), 0.2 * u(rng)};
    // Evenly sampled lobed outline of radius 100 at height z, turned by `turn`.
    auto even = [](int count, const std::array<double, 4>& c, double turn, double z) {
      std::vector<Vec3> ring;
      for (int i = 0; i < count; ++i) {
        const double t = 2 * std::numbers::pi * i / count;
        double r = 100;
        for (std::size_t k = 0; k < c.size(); ++k) r += 100 * c[k] * std::sin(static_cast<double>(k + 1) * t);
        ring.push_back({r * std::cos(t + turn), r * std::sin(t + turn), z});
      }
      return ring;
    };
    const auto P = trial % 2 ? smooth_ring(rng, m, a, 0, {0, 0, 0}, 100) : circle(m, 100, 0);
    std::vector<Vec3> Q;
    if (trial % 5 == 1) {  // the same outline a section on, a little changed: stays pruned
      std::array<double, 4> b = a;
      for (double& x : b) x += 0.005 * u(rng);
      const double turn = 0.005 * u(rng);
      const bool tables = check(even(m, a, 0, 0), even(n, b, turn, 2.5), false);
      CHECK(!tables);
      continue;
    }
    if (trial % 4 == 0) {  // an ellipse turned by a random angle
      const double turn = std::numbers::pi * u(rng);
      for (Vec3 q : circle(n, 100, 2.5))
        Q.push_back({1.6 * q.x * std::cos(turn) - 0.6 * q.y * std::sin(turn),
                     1.6 * q.x * std::sin(turn) + 0.6 * q.y * std::cos(turn), q.z});
    } else {
      const std::array<double, 4> b{0.3 * u(rng), 0.3 * u(rng), 0.3 * u(rng), 0.3 * u(rng)};
      Q = smooth_ring(rng, n, b, u(rng), {5 * u(rng), 5 * u(rng), 2.5}, 100 * (1 + 0.2 * u(rng)));
    }
    check(P, Q, false);
  }
  CHECK(tabulated > 10);
  CHECK(pruned > 8);
}

TEST_CASE("metric and search names", "[tiling]") {
  CHECK(metric_name(TilingMetric::Area) == "area");
  CHECK(metric_name(TilingMetric::SpanLength) == "span-length");
  CHECK(metric_name(TilingMetric::Volume) == "volume");
  CHECK(search_name(TilingSearch::Exact) == "exact");
  CHECK(search_name(TilingSearch::FixedStart) == "fixed-start");
}
