// A linear-ish proof that a layered mesh has no self-intersections, for the
// checker to try before its exact pair search. A mesh is layered along an
// axis k (z, x or y, tried in that order) when, calling the distinct k values
// of its referenced vertices the levels z_0 < z_1 < ..., every triangle either
// lies in one level (flat) or has vertices on exactly two adjacent levels
// (a slab-L triangle, between z_L and z_L+1). Everything is derived from the
// positions and indices; nothing the compiler's passes know is trusted.
//
// The argument. "Meet properly" means as check_mesh counts it: two triangles
// meet only in the convex hull of the vertex indices they share (nothing,
// a vertex, an edge); sharing all three is improper.
// 1. A slab-L triangle lies in z_L <= k <= z_L+1 and a flat one at level L in
//    k = z_L, so triangles of slabs (or levels) not adjacent are disjoint.
//    A slab-L triangle meets the plane k = z_L (and z_L+1) only in its
//    feature there: its vertex or edge on that level (any point with weight
//    on a vertex off the plane is off it). So a slab-L triangle T meets a
//    slab-(L-1) triangle U, or a flat level-L triangle F, only in
//    f_T ∩ f_U (f_T ∩ F): a question about the level's 2D arrangement.
// 2. Per level: the level's vertices, its in-plane edges (mesh edges with
//    both ends on it) and its flat triangles. Checked exactly (orient2d and
//    comparisons, over pairs whose (u, v) boxes overlap, found by a sort and
//    sweep): no in-plane edge of zero length; two edges without a shared
//    endpoint do not meet; two with one do not overlap (collinear, same
//    direction from it); an isolated vertex (in no in-plane edge) is not on
//    another's position or an edge; on levels with flat triangles no vertex
//    other than a triangle's own lies in it (closed); no flat triangle twice.
//    Then distinct vertices have distinct positions and no vertex lies inside
//    an edge (else two edges meet improperly at it), any two edges or
//    vertices meet in the hull of their shared indices, an edge meets a
//    flat triangle's interior only if an endpoint lies in it or it crosses
//    an edge or a vertex of it, and two flat triangles with overlapping
//    interiors would each contain the other, i.e. be the same triangle. So
//    every feature or flat triangle meets another only in the hull of shared
//    indices, which with 1. settles every pair except slab-L with slab-L.
// 2'. A level without flat triangles or isolated vertices whose in-plane
//    edges from one slab beside it (as index pairs) are all edges of the
//    other slab's triangles, that other slab proven whole by 3., needs no
//    sweep: every feature of the level is then a face of a triangle of that
//    slab, and two triangles that meet properly (non-degenerate: faces of a
//    simplex meet in the face of their common indices) have faces that meet
//    only in the hull of the faces' shared indices. (The usual case, each
//    ring edge once in each slab, is seen by marking; a composite ring's
//    bridge, an edge of two triangles of its own slab only, by sorted index
//    pairs.)
// 2''. A level whose edges are as in 2' and whose flat triangles are caps
//    needs no sweep either. Its vertices are ring vertices (on the rings of
//    that slab: the cycles of its in-plane edges, each vertex on one) and
//    inner vertices (on no ring: the points subdivision adds inside a cap);
//    every flat triangle has the same strict orientation s (orient2d), the
//    flat edges cancel in pairs (one triangle each way) except ring edges,
//    each used once, so every edge at an inner vertex cancels; a ring is
//    capped all round or not at all; flat triangles touch only capped
//    rings, and no ring has a vertex inside a capped ring (exact crossing
//    count; rings are disjoint, so one vertex says where all of it is).
//    Why: for a point x on no edge, the number of flat triangles holding x
//    is s times the winding number of the chain's boundary, the capped
//    rings, around x; they are simple and none inside another, so it is at
//    most 1: interiors are disjoint. The triangles at an inner vertex wind
//    around it at least once, so an inner vertex on a ring (outside which
//    the count is 0) or inside another flat triangle or its edge, or two at
//    one position, would make a count of 0 or 2 hold a triangle; a ring
//    vertex inside an interior edge would have its own triangles overlap
//    the two on that edge; ring edges hold no vertex (rings simple and
//    apart). So flat triangles meet in shared indices only, each lies in
//    its ring's closed inside, which holds no other ring, and a slab
//    triangle meets the level in a ring feature or an inner vertex, which
//    lies in no flat triangle but its own: every pair is proper.
// 3. Per slab: a slab triangle has two span edges (one end on each level);
//    written as (P_i, P_i+1, Q_j) or (P_i, Q_j+1, Q_j), as the certificate
//    takes them, it starts at span P_i Q_j and ends at P_i+1 Q_j or P_i Q_j+1.
//    In a consistently oriented manifold band a triangle's end span is the
//    start span of its neighbour there. Starts are looked up per vertex (P_i
//    for the first form, Q_j for the second; a chain of them where a
//    composite ring passes a vertex twice), and "next = the one starting
//    where this ends" must be unique and a permutation (checked), so the
//    slab falls into cycles, each triangle in one: bands. A band is proven
//    (no two of its triangles meet improperly) in one of two ways. The star
//    certificate: its rings rebuilt in walk order, with local-id triangles
//    that are the mesh's own point for point, band_certified_uncrossed must
//    certify it (the rings lie exactly in the two level planes; it proves
//    them simple, so distinct local ids are distinct vertices and its
//    shared ids are the mesh's). Or, when that refuses (a composite ring
//    passes a bridge point twice, so no slice is star-shaped about one
//    centre), the exact test on the band alone: no triangle degenerate, and
//    detail::triangles_intersect_improperly false on every pair of its
//    triangles whose (u, v) boxes meet (slab triangles whose boxes are apart
//    are disjoint), found by a sort and sweep within its budget.
//    Two bands of a slab: at fraction t between the planes every point of a
//    slab triangle is (1-t) p + t q with p, q in the hulls of its vertices
//    on each level, so a band (a triangle) lies in the moving box (1-t) B0 +
//    t B1 of its vertices' boxes on the two levels. When two bands' moving
//    boxes are apart at every t they are disjoint; each of the four gaps
//    (one box right of, or above, the other) is linear in t, so that holds
//    when one gap is positive at t = 0 and 1, or one on [0, t*] and another
//    on [t*, 1] (checked at the ends, the gaps at t* in floating point with
//    an error bound). Otherwise their triangles are tested pairwise with the
//    exact test, over pairs whose boxes meet and moving boxes are not apart.
// What is not proven is left open rather than given up (LayeredProof): a
// band proven neither way (a crossing, a degenerate triangle, a budget),
// with every band whose moving box meets its own, or a pair of bands whose
// exact test finds a crossing; a whole slab that does not split into bands
// (or has too many pairs of bands not apart), or beside a level not proven,
// with that level's flat triangles. Every other pair is settled above: a
// pair in one slab lies in one proven band or in two apart or tested; a
// pair across a plane meets there in the level's arrangement, proven by its
// sweep (2.) or by 2'/2'' only when the slab whose triangles they use was
// proven whole.
// So every improper pair has both triangles open, and the pair search over
// the open triangles finds exactly the pairs it finds over the mesh.
// A mesh layered only in part (no axis layers every triangle: --fit's
// saddles between branches leave the section planes): the levels are then
// the values held by three vertices or more, the triangles off them or
// across non-adjacent ones are open, with every other triangle whose box
// meets one of theirs, and the proof runs on the rest alone. Sound because
// whether a pair meets properly depends on the pair only: the proof on the
// rest leaves open both triangles of each of its improper pairs, and a pair
// with an off-level triangle meets only where their boxes do. When fewer
// than half the triangles are layered on every axis: nothing is proven.
// Any doubt, or a sweep over its budget (about 256 pairs per item plus 1e6
// per level; a 2000-triangle fan of slivers exceeds it): not proven.
//
// Precondition for usefulness (not for soundness): clean topology, i.e.
// watertight, edge- and vertex-manifold, consistently oriented, no
// degenerate triangles, finite coordinates. On anything else it returns a
// sound answer, usually false; it never reads out of range (indices are
// checked) and does not throw except std::bad_alloc.
#pragma once

#include <cstdint>
#include <vector>

#include "runtime/mesh/mesh.hpp"

namespace sdl {

// What the proof leaves to the pair search. With everything_open, nothing
// is proven (not layered, bad indices, non-finite coordinates). Otherwise
// every pair of triangles that meet improperly has both triangles in `open`
// (ascending mesh indices), so the pair search over `open` alone finds every
// such pair of the mesh: a slab's open bands (and the bands whose moving
// boxes meet theirs), the whole slabs beside a level not proven and that
// level's flat triangles.
struct LayeredProof {
  bool everything_open = true;
  std::vector<std::uint32_t> open;
  std::size_t levels_swept = 0;  // levels proven by the sweep of 2. (the rest by 2'/2'' or not at all)
  std::size_t bands_tested = 0;  // bands proven by the exact test of 3. (composite rings), not the star
};

// The proof above. Unused vertices are ignored. O(V + F) plus, per level
// that is not just rings and caps (canyon floors), a sort and box sweep of
// its items, and per composite band one of its triangles (on the vessel
// tree with --infer=auto: 207 bands, 8 levels); on `threads` threads
// (0 = all cores), the answer the
// same for any thread count. For the 1.6e6-triangle tube of
// bench/mesh_driver: 0.10 s CPU, 0.06 s wall on 2 cores.
LayeredProof layered_proof(const Mesh& mesh, unsigned threads = 0);

// True only when no two triangles of the mesh meet other than at the vertex
// or along the edge whose indices they share, i.e. only when check_mesh would
// count 0 self-intersecting pairs; false means "not proven". layered_proof
// with nothing open.
bool proven_free_of_self_intersections(const Mesh& mesh, unsigned threads = 0);

}  // namespace sdl
