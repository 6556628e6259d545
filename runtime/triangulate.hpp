// Triangulation of simple planar polygons (end caps, canyon polygons) using
// their own vertices only, then improvement by edge flips under a pluggable
// evaluation function (Delaunay's circumcircle criterion by default).
#pragma once
#include <array>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "runtime/vec.hpp"

namespace sdl {

using Tri = std::array<std::uint32_t, 3>;  // indices into the ring

// Triangulates a simple polygon (either orientation) into n-2 triangles, each
// counter-clockwise in the plane. Works on collinear runs and near-degenerate
// input; returns an empty vector only when the ring is not simple.
std::vector<Tri> triangulate_polygon(std::span<const Vec2> ring);

// Evaluation of a quad's diagonal for flipping: given the two triangles that
// share an edge, a lower score is better. Flip when the other diagonal scores
// strictly lower (by a relative margin, so flipping terminates).
using FlipScore = std::function<double(Vec2, Vec2, Vec2)>;  // score of one triangle

// The default: the larger circumradius of the two triangles (Delaunay).
double circumradius_score(Vec2 a, Vec2 b, Vec2 c);

// Flips interior edges of a triangulation of `points` while the score of the
// two triangles around the edge improves; boundary edges never move.
// Returns the number of flips.
std::size_t improve_by_flips(std::span<const Vec2> points, std::vector<Tri>& triangles,
                             const FlipScore& score = circumradius_score);

}  // namespace sdl
