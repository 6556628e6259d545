// Triangulation of simple planar polygons (end caps, canyon polygons) using
// their own vertices only, then improvement by edge flips under a pluggable
// evaluation function (Delaunay's circumcircle criterion by default).
#pragma once
#include <array>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "runtime/geometry/vec.hpp"

namespace sdl {

using Tri = std::array<std::uint32_t, 3>;  // indices into the ring

// Triangulates a simple polygon (either orientation) into n-2 triangles, each
// counter-clockwise in the plane. Works on collinear runs and near-degenerate
// input; returns an empty vector only when the ring is not simple.
std::vector<Tri> triangulate_polygon(std::span<const Vec2> ring);

// Triangulates a polygon with holes, all rings given as indices into
// `points`: `outer` a simple ring, each of `holes` a simple ring inside it;
// no two rings touch (either orientation). Each hole is joined to the rest
// by a bridge between two of their points that see each other, closest
// first (the keyhole ring visits the bridge's ends twice), then the
// keyhole is ear clipped. Triangles index `points`, counter-clockwise;
// 2 (h - 1) + the number of points in all for h rings. Empty when it fails.
// O(n^2 h) bridge search for n points, then ear clipping as above.
std::vector<Tri> triangulate_polygon_with_holes(std::span<const Vec2> points, std::span<const std::uint32_t> outer,
                                                const std::vector<std::vector<std::uint32_t>>& holes);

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
