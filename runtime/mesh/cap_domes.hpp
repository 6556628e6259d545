// Domed end caps for fit-surface (--fit-caps=dome): where the last band of
// sections says the solid is closing, the flat cap at the end section rises
// to a dome that continues the band beyond it; where it says the end is a
// cut (a cylinder's, a bent tube's), the cap stays planar.
//
// The model. Call w the half-width of a cap's region (its inradius D at the
// end section: a disc's radius, an annulus's half ring width) and δ the
// mean inward step of the contour over the last band of spacing Δz, from
// the two rings' areas A and perimeters P: δ = (A_prev - A_end) / mean P,
// so w_prev = D + δ. A smooth solid closes as w² falls linearly in height
// (a pole or a ridge). Through the last band that closes the solid
// H = D² Δz / ((D + δ)² - D²) beyond the end section. The cap is a dome iff
// δ > 0 and H <= Δz: had the solid gone on for a full spacing more at the
// band's rate, the next section would not be the last. Its height is
// min(H, Δz / 2): the half-slab convention of --ends=half-slab (a section
// stands for the slab of its spacing; nothing beyond half of it is seen).
// A cap point at distance d from the rim rises by h (2u - u²), u = d / D:
// the w² model's profile, level at the top, with the model's slope 2h/D at
// the rim.
//
// Rim points (shared with the sides) and hence every data point stay where
// they are; only points inside the cap, all added by subdivision, move,
// along the cap's outward normal. A dome is a graph over its planar cap,
// on the far side of the end plane from its band, so it crosses neither
// itself nor its sides; anything else it meets the checker finds.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "runtime/mesh/mesh.hpp"

namespace sdl {

// From the flat mesh: the caps to dome (δ > 0 and H <= Δz) and how high.
// O(F) plus the caps and their bands.
struct DomePlan {
  struct Cap {
    Vec3 out;            // unit outward normal of the cap's plane
    double step = 0;     // δ
    double spacing = 0;  // Δz
    double depth = 0;    // D
    double height = 0;   // min(H, Δz / 2)
    std::vector<std::array<Vec3, 2>> rim;  // the rim's segments
  };
  std::vector<std::uint32_t> cap_of;  // per flat triangle: index into caps, or UINT32_MAX
  std::vector<Cap> caps;
  std::size_t cap_count = 0;  // every cap seen, domed or not
};
DomePlan plan_domes(const Mesh& flat, Vec3 up);

struct DomeLift {
  std::size_t domes = 0, points = 0;
  double highest = 0;
};
// Raises the domes on `fitted`, the flat mesh subdivided `levels` times
// (triangle t of it comes from flat triangle t >> 2 levels), caps linear.
// O(F) plus, per candidate cap, its inner points times its rim segments.
DomeLift lift_domes(Mesh& fitted, const DomePlan& plan, unsigned levels);

}  // namespace sdl
