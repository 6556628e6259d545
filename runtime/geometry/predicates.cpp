#include "runtime/geometry/predicates.hpp"

#include <boost/multiprecision/cpp_int.hpp>
#include <cmath>
#include <limits>

namespace sdl {
namespace {

using Rational = boost::multiprecision::cpp_rational;
constexpr double kEps = std::numeric_limits<double>::epsilon() / 2;  // unit roundoff

using detail::filter_usable;

int sign_of(const Rational& r) { return r.sign(); }

template <typename... D>
bool any_tiny(double limit, D... d) {
  return (detail::tiny(d, limit) || ...);
}

}  // namespace

int detail::orient2d_exact(Vec2 a, Vec2 b, Vec2 c) {
  Rational ax(a.x), ay(a.y), bx(b.x), by(b.y), cx(c.x), cy(c.y);
  return sign_of((ax - cx) * (by - cy) - (ay - cy) * (bx - cx));
}

int orient3d(Vec3 a, Vec3 b, Vec3 c, Vec3 d) {
  double adx = a.x - d.x, bdx = b.x - d.x, cdx = c.x - d.x;
  double ady = a.y - d.y, bdy = b.y - d.y, cdy = c.y - d.y;
  double adz = a.z - d.z, bdz = b.z - d.z, cdz = c.z - d.z;
  double bc = bdx * cdy - cdx * bdy, ca = cdx * ady - adx * cdy, ab = adx * bdy - bdx * ady;
  double det = adz * bc + bdz * ca + cdz * ab;
  double permanent = (std::fabs(bdx * cdy) + std::fabs(cdx * bdy)) * std::fabs(adz) +
                     (std::fabs(cdx * ady) + std::fabs(adx * cdy)) * std::fabs(bdz) +
                     (std::fabs(adx * bdy) + std::fabs(bdx * ady)) * std::fabs(cdz);
  if (!any_tiny(1e-90, adx, bdx, cdx, ady, bdy, cdy, adz, bdz, cdz) && filter_usable(permanent)) {
    double bound = (7.0 + 60.0 * kEps) * kEps * permanent;
    if (det > bound) return 1;
    if (-det > bound) return -1;
    if (permanent == 0) return 0;
  }
  Rational Adx = Rational(a.x) - d.x, Bdx = Rational(b.x) - d.x, Cdx = Rational(c.x) - d.x;
  Rational Ady = Rational(a.y) - d.y, Bdy = Rational(b.y) - d.y, Cdy = Rational(c.y) - d.y;
  Rational Adz = Rational(a.z) - d.z, Bdz = Rational(b.z) - d.z, Cdz = Rational(c.z) - d.z;
  Rational e = Adz * (Bdx * Cdy - Cdx * Bdy) + Bdz * (Cdx * Ady - Adx * Cdy) + Cdz * (Adx * Bdy - Bdx * Ady);
  return sign_of(e);
}

int incircle(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  double adx = a.x - d.x, ady = a.y - d.y;
  double bdx = b.x - d.x, bdy = b.y - d.y;
  double cdx = c.x - d.x, cdy = c.y - d.y;
  double alift = adx * adx + ady * ady;
  double blift = bdx * bdx + bdy * bdy;
  double clift = cdx * cdx + cdy * cdy;
  double det = alift * (bdx * cdy - cdx * bdy) + blift * (cdx * ady - adx * cdy) +
               clift * (adx * bdy - bdx * ady);
  double permanent = (std::fabs(bdx * cdy) + std::fabs(cdx * bdy)) * alift +
                     (std::fabs(cdx * ady) + std::fabs(adx * cdy)) * blift +
                     (std::fabs(adx * bdy) + std::fabs(bdx * ady)) * clift;
  if (!any_tiny(1e-60, adx, bdx, cdx, ady, bdy, cdy) && filter_usable(permanent)) {
    double bound = (10.0 + 100.0 * kEps) * kEps * permanent;
    if (det > bound) return 1;
    if (-det > bound) return -1;
    if (permanent == 0) return 0;
  }
  Rational Adx = Rational(a.x) - d.x, Ady = Rational(a.y) - d.y;
  Rational Bdx = Rational(b.x) - d.x, Bdy = Rational(b.y) - d.y;
  Rational Cdx = Rational(c.x) - d.x, Cdy = Rational(c.y) - d.y;
  Rational Al = Adx * Adx + Ady * Ady, Bl = Bdx * Bdx + Bdy * Bdy, Cl = Cdx * Cdx + Cdy * Cdy;
  Rational e = Al * (Bdx * Cdy - Cdx * Bdy) + Bl * (Cdx * Ady - Adx * Cdy) + Cl * (Adx * Bdy - Bdx * Ady);
  return sign_of(e);
}

}  // namespace sdl
