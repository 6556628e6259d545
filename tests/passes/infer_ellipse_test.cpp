// runtime/geometry/ellipse.hpp: the principal-axis fit recovers exact ellipses (centre,
// diameters A and B, angle θ) and tells elliptical contours from complex ones.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

#include "runtime/geometry/ellipse.hpp"
#include "runtime/geometry/overlap.hpp"
#include "runtime/geometry/polygon.hpp"

using namespace sdl;

namespace {

std::vector<Vec2> ellipse(Vec2 c, double a, double b, double th, int n) {
  std::vector<Vec2> r;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * std::numbers::pi * i / n;
    const double x = a * std::cos(t), y = b * std::sin(t);
    r.push_back({c.x + std::cos(th) * x - std::sin(th) * y, c.y + std::sin(th) * x + std::cos(th) * y});
  }
  return r;
}

// Area of the intersection of two convex counter-clockwise rings, clipped
// in long double: a reference more accurate than either path under test.
long double convex_reference_area(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  struct P {
    long double x, y;
  };
  std::vector<P> cur, next;
  for (auto v : a) cur.push_back({v.x, v.y});
  for (std::size_t e = 0; e < b.size() && !cur.empty(); ++e) {
    const P p{b[e].x, b[e].y}, q{b[(e + 1) % b.size()].x, b[(e + 1) % b.size()].y};
    auto side = [&](P t) { return (q.x - p.x) * (t.y - p.y) - (q.y - p.y) * (t.x - p.x); };
    next.clear();
    P s = cur.back();
    for (P t : cur) {
      const long double ss = side(s), st = side(t);
      if ((ss < 0 && st > 0) || (ss > 0 && st < 0))
        next.push_back({s.x + ss / (ss - st) * (t.x - s.x), s.y + ss / (ss - st) * (t.y - s.y)});
      if (st >= 0) next.push_back(t);
      s = t;
    }
    cur.swap(next);
  }
  long double twice = 0;
  for (std::size_t i = 0; i < cur.size(); ++i)
    twice += cur[i].x * cur[(i + 1) % cur.size()].y - cur[i].y * cur[(i + 1) % cur.size()].x;
  return twice / 2;
}

double angle_gap(double a, double b) {
  double d = std::fmod(std::abs(a - b), std::numbers::pi);
  return std::min(d, std::numbers::pi - d);
}

}  // namespace

TEST_CASE("the fit recovers an exact ellipse", "[ellipse]") {
  struct Case {
    Vec2 c;
    double a, b, th;
  };
  for (const auto& k : {Case{{0, 0}, 3, 1, 0.3}, Case{{12.5, -4}, 2, 1.5, 2.0}, Case{{1e5, 2e5}, 40, 10, 1.1},
                        Case{{-3, 7}, 0.02, 0.01, 0.0}}) {
    // Many points: the polygon's moments are the ellipse's to ~1e-5.
    const auto fit = fit_ellipse(ellipse(k.c, k.a, k.b, k.th, 720));
    CHECK(fit.centre.x == Approx(k.c.x).margin(1e-6 * k.a));
    CHECK(fit.centre.y == Approx(k.c.y).margin(1e-6 * k.a));
    CHECK(fit.major == Approx(2 * k.a).epsilon(1e-4));
    CHECK(fit.minor == Approx(2 * k.b).epsilon(1e-4));
    CHECK(angle_gap(fit.angle, k.th) < 1e-6);
    CHECK(fit.angle >= 0);
    CHECK(fit.angle < std::numbers::pi);
    CHECK(fit.ellipticity > 0.99);
    CHECK(fit.elliptical());
  }
}

TEST_CASE("orientation and starting point do not change the fit", "[ellipse]") {
  auto r = ellipse({2, 3}, 4, 2, 0.7, 64);
  const auto a = fit_ellipse(r);
  std::reverse(r.begin(), r.end());
  std::rotate(r.begin(), r.begin() + 17, r.end());
  const auto b = fit_ellipse(r);
  CHECK(a.major == Approx(b.major));
  CHECK(a.minor == Approx(b.minor));
  CHECK(angle_gap(a.angle, b.angle) < 1e-9);
  CHECK(a.area == Approx(b.area));
}

TEST_CASE("complex contours are not elliptical", "[ellipse]") {
  // An L, a peanut of two discs joined by a neck, a five-pointed star.
  const std::vector<Vec2> ell{{0, 0}, {4, 0}, {4, 1}, {1, 1}, {1, 4}, {0, 4}};
  std::vector<Vec2> peanut, star;
  for (int i = 0; i < 80; ++i) {
    const double t = 2 * std::numbers::pi * i / 80;
    const double r = 1 + 0.8 * std::cos(2 * t);  // a waist across the y axis
    peanut.push_back({r * std::cos(t), 0.6 * r * std::sin(t)});
    const double s = i % 16 < 8 ? 1.0 : 0.4;
    star.push_back({s * std::cos(t), s * std::sin(t)});
  }
  for (const std::vector<Vec2>* ring : {&ell, static_cast<const std::vector<Vec2>*>(&peanut), static_cast<const std::vector<Vec2>*>(&star)}) {
    const auto fit = fit_ellipse(*ring);
    INFO("ellipticity " << fit.ellipticity);
    CHECK_FALSE(fit.elliptical());
    CHECK(fit.area > 0);
  }
  // A square is close to its ellipse: elliptical, but less than an ellipse.
  const std::vector<Vec2> square{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  const auto sq = fit_ellipse(square);
  CHECK(sq.major == Approx(sq.minor));
  CHECK(sq.ellipticity < 0.95);
  CHECK(sq.centre.x == Approx(0.5));
}

TEST_CASE("intersection areas of polygons", "[overlap]") {
  const std::vector<Vec2> a{{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  const std::vector<Vec2> b{{1, 1}, {3, 1}, {3, 3}, {1, 3}};
  const std::vector<Vec2> far{{10, 10}, {11, 10}, {11, 11}};
  CHECK(intersection_area(a, b) == Approx(1));
  std::vector<Vec2> rb(b.rbegin(), b.rend());  // either orientation
  CHECK(intersection_area(a, rb) == Approx(1));
  CHECK(intersection_area(a, far) == 0);
  CHECK(intersection_area(a, a) == Approx(4));
  // Far from the origin, as DICOM coordinates are.
  std::vector<Vec2> a2, b2;
  for (auto p : a) a2.push_back({p.x + 1e6, p.y - 1e6});
  for (auto p : b) b2.push_back({p.x + 1e6, p.y - 1e6});
  CHECK(intersection_area(a2, b2) == Approx(1).epsilon(1e-6));
  const auto halves = clip_left(a, {1, 0}, {0, 1});  // keeps x < 1
  REQUIRE(halves.size() == 1);
  double area = 0;
  for (std::size_t i = 0; i < halves[0].size(); ++i)
    area += cross(halves[0][i], halves[0][(i + 1) % halves[0].size()]) / 2;
  CHECK(area == Approx(2));
}

TEST_CASE("rings that cross properly take the edge-sum path and get the overlay's area", "[overlap]") {
  // Ellipses and lobed (not convex) rings of a few dozen to a hundred points,
  // as vessel and tube sections are; either orientation, any start, far from
  // the origin; collinear points; nested, crossing, apart and identical.
  std::uint64_t seed = 12345;
  auto uniform = [&](double lo, double hi) {
    seed = seed * 6364136223846793005ull + 1442695040888963407ull;
    return lo + (hi - lo) * static_cast<double>(seed >> 11) / 9007199254740992.0;
  };
  auto lobed = [&](Vec2 c, double r, int lobes, double depth, int n) {
    std::vector<Vec2> ring;
    const double phase = uniform(0, 6.28);
    for (int i = 0; i < n; ++i) {
      const double t = 2 * std::numbers::pi * i / n, rr = r * (1 + depth * std::sin(lobes * t + phase));
      ring.push_back({c.x + rr * std::cos(t), c.y + 0.85 * rr * std::sin(t)});
    }
    return ring;
  };
  int compared = 0, met = 0;
  for (int k = 0; k < 3000; ++k) {
    const Vec2 at{k % 3 == 0 ? 1e5 : 0.0, k % 5 == 0 ? -2e5 : 0.0};
    const Vec2 ca{at.x + uniform(-1, 1), at.y + uniform(-1, 1)}, cb{at.x + uniform(-2, 2), at.y + uniform(-2, 2)};
    std::vector<Vec2> a, b;
    if (k % 2) {
      a = ellipse(ca, uniform(0.5, 2), uniform(0.2, 1), uniform(0, 3.14), 3 + k % 40);
      b = ellipse(cb, uniform(0.5, 2), uniform(0.2, 1), uniform(0, 3.14), 3 + (7 * k) % 45);
    } else {
      a = lobed(ca, uniform(0.5, 2), 2 + k % 5, uniform(0, 0.4), 20 + k % 90);
      b = lobed(cb, uniform(0.5, 2), 2 + k % 7, uniform(0, 0.4), 20 + (3 * k) % 90);
    }
    // Ellipses about the origin: the exact area to compare with.
    const long double exact = k % 2 && at.x == 0 && at.y == 0 ? convex_reference_area(a, b) : -1;
    if (k % 4 < 2) std::reverse(b.begin(), b.end());
    if (k % 7 == 0) b = a;
    if (k % 11 == 0) {  // a midpoint on every edge of a: collinear points
      std::vector<Vec2> mid;
      for (std::size_t i = 0; i < a.size(); ++i)
        mid.push_back(a[i]), mid.push_back(0.5 * (a[i] + a[(i + 1) % a.size()]));
      a = mid;
    }
    std::rotate(a.begin(), a.begin() + k % a.size(), a.end());
    const double fast = intersection_area(a, b), overlay = overlay_intersection_area(a, b);
    const double scale = std::min(std::abs(signed_area(a)), std::abs(signed_area(b)));
    INFO("case " << k << ": fast " << fast << ", overlay " << overlay);
    // The overlay rounds both rings to an integer grid (its rescaling), so
    // it agrees to about 1e-7 of their size; the edge sums to rounding.
    CHECK(std::abs(fast - overlay) <= 1e-6 * scale);
    if (exact >= 0 && k % 7 != 0 && k % 11 != 0) CHECK(std::abs(fast - static_cast<double>(exact)) <= 1e-12 * scale);
    ++compared, met += overlay > 0;
  }
  CHECK(met > compared / 2);  // most pairs do overlap
}

TEST_CASE("the overlay's area of rings spread far beyond 32-bit integers", "[overlap]") {
  // A repeated point sends the pair to the overlay; at 4e12 Boost.Geometry
  // would round the points to integers as they are and overflow 64 bits in
  // its determinants, unless they are scaled into its range first.
  for (double size : {4.0, 4e9, 4e12, 4e17}) {
    const std::vector<Vec2> a{{0, 0}, {size, 0}, {size, 0}, {size, size}, {0, size}};
    const std::vector<Vec2> b{
        {size / 2, size / 2}, {1.5 * size, size / 2}, {1.5 * size, 1.5 * size}, {size / 2, 1.5 * size}};
    INFO("size " << size);
    CHECK(intersection_area(a, b) == Approx(size * size / 4).epsilon(1e-6));
    CHECK(overlay_intersection_area(a, b) == Approx(size * size / 4).epsilon(1e-6));
    // The overlay's grid is about 10^7 across its half-plane, 8x the ring.
    const auto left = clip_left(a, {size / 4, 0}, {0, 1});  // keeps x < size / 4
    REQUIRE(left.size() == 1);
    CHECK(std::abs(signed_area(left[0])) == Approx(size * size / 4).epsilon(1e-5));
  }
}

TEST_CASE("rings that touch: points on the other ring, shared edges, the same ring", "[overlap]") {
  // An L and squares in its notch, over its corner, on its edges and with a
  // corner on one: the edge sums settle the contacts as if one ring had moved
  // an infinitesimal step, which leaves the area as it is.
  const std::vector<Vec2> ell{{0, 0}, {4, 0}, {4, 1}, {1, 1}, {1, 4}, {0, 4}};
  const std::vector<Vec2> notch{{2, 2}, {3, 2}, {3, 3}, {2, 3}};
  const std::vector<Vec2> corner{{0.5, 0.5}, {3, 0.5}, {3, 3}, {0.5, 3}};
  const std::vector<Vec2> shared{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  const std::vector<Vec2> outside{{1, 1}, {2, 1}, {2, 2}, {1, 2}};  // on the L's inner edges, from outside
  const std::vector<Vec2> on_edge{{2, 1}, {3, 2}, {2, 3}, {1.5, 2}};
  const std::vector<Vec2> across{{2, 0}, {3, 0.5}, {2, 1}, {1.5, 0.5}};  // corners on both long edges
  struct Case {
    const std::vector<Vec2>* ring;
    double area;
  };
  for (const auto& [ring, area] : {Case{&notch, 0}, Case{&corner, 2.25}, Case{&shared, 1}, Case{&outside, 0},
                                  Case{&on_edge, 0}, Case{&across, 0.75}, Case{&ell, 7}}) {
    std::vector<Vec2> r = *ring;
    for (int turn = 0; turn < 2; ++turn, std::reverse(r.begin(), r.end())) {
      CHECK(intersection_area(ell, r) == Approx(area).margin(1e-12));
      CHECK(intersection_area(r, ell) == Approx(area).margin(1e-12));
      CHECK(overlay_intersection_area(ell, r) == Approx(area).margin(1e-6));
    }
  }
  // A sampled circle against itself, turned by one point, and against a copy
  // moved along one of its edges.
  auto c = ellipse({3, -2}, 1.5, 1.5, 0, 33);
  auto turned = c;
  std::rotate(turned.begin(), turned.begin() + 1, turned.end());
  const double own = std::abs(signed_area(c));
  CHECK(intersection_area(c, c) == Approx(own).epsilon(1e-12));
  CHECK(intersection_area(c, turned) == Approx(own).epsilon(1e-12));
  std::vector<Vec2> slid;
  for (auto p : c) slid.push_back(p + 0.5 * (c[1] - c[0]));
  CHECK(intersection_area(c, slid) == Approx(overlay_intersection_area(c, slid)).epsilon(1e-6));
}
