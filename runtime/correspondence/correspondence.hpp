// Correspondence inference: which contours of consecutive sections belong to
// one surface. Input is the stack's contours projected into one plane with
// their heights; output is a set of contour-to-contour links between
// consecutive sections, with what each method measured. The methods:
//
//   mst        Meyers, Skinner & Sloan §2.1: a minimum spanning tree over the
//              contours at (x, y, A, B), edges between consecutive sections
//              weighted by squared distance; edges longer than
//              kMaxLinkSpan contour diameters are left out of the graph, so
//              the tree is a forest where objects are far apart.
//   cylinders  Soroka's local processor, bounded: elliptical cylinders grown
//              through elliptical contours and elliptical sub-contours of
//              complex ones, then joined into objects at branch points.
//   overlap    contours linked when their projected interiors overlap; allows
//              cycles (a torus on its side keeps its hole).
//
// Every method is independent of the order contours are written in: ties
// are broken by a canonical rank (centroid, then area).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "runtime/geometry/ellipse.hpp"
#include "runtime/geometry/overlap.hpp"

namespace sdl {

struct CorrStack {
  std::vector<std::vector<std::vector<Vec2>>> rings;  // [section][contour], one common plane
  std::vector<double> heights;                          // section heights along the stack axis
};

struct CorrLink {
  std::uint32_t section = 0;  // the lower section k; the link joins k and k+1
  std::uint32_t lower = 0;    // contour index in section k
  std::uint32_t upper = 0;    // contour index in section k+1
  double cost = 0;            // mst: squared (x, y, A, B) distance; others: their own measure
  double overlap = 0;         // intersection area / the smaller contour's area
  std::string why;            // a few words for the annotated SDL
  friend bool operator<(const CorrLink& a, const CorrLink& b) {
    if (a.section != b.section) return a.section < b.section;
    if (a.lower != b.lower) return a.lower < b.lower;
    return a.upper < b.upper;
  }
};

struct CorrResult {
  std::vector<CorrLink> links;     // sorted, no duplicates
  std::vector<CorrLink> rejected;  // candidate links the method refused as absurd
  std::vector<std::string> notes;  // what the method found (cylinders, branch points)
};

// Geometry shared by the methods: one fit per contour, and nesting.
struct ContourShape {
  EllipseFit fit;
  Box2 box;
  int depth = 0;           // contours of its section enclosing it; odd = hole
  int parent = -1;         // the innermost of them (smallest area), or -1
  std::uint32_t rank = 0;  // canonical position in its section
};
// `with_ellipticity`: also each fit's ellipticity (an overlay per contour;
// only the cylinders method reads it). Sections on up to `threads` workers.
std::vector<std::vector<ContourShape>> describe(const CorrStack& stack, bool with_ellipticity = true,
                                                unsigned threads = 1);

// What mst, overlap and auto read, computed once per stack: the shapes
// (without ellipticity) and the overlap of every pair of contours of
// consecutive sections whose boxes meet (found by a grid, not by testing
// all pairs; the overlays on up to `threads` workers).
struct CorrGeometry {
  struct Overlap {
    std::uint32_t lower = 0, upper = 0;
    double ratio = 0;  // overlap_ratio(): 0 across nesting depths
  };
  std::vector<std::vector<ContourShape>> shapes;
  std::vector<std::vector<Overlap>> overlaps;  // [k]: pairs of sections k, k+1, sorted by (lower, upper)
  unsigned threads = 1;
  // overlap_ratio() of contour `lower` of section k and `upper` of k + 1.
  double overlap(std::uint32_t k, std::uint32_t lower, std::uint32_t upper) const;
};
CorrGeometry analyse(const CorrStack& stack, unsigned threads = 1);

// The contours' boxes, in order (for overlapping_boxes).
std::vector<Box2> boxes_of(const std::vector<ContourShape>& shapes);

// A link whose centres lie more than this many mean diameters of the larger
// contour apart is absurd: no method makes it. Two diameters lets a thin
// oblique tube move well clear of itself between sections.
inline constexpr double kMaxLinkSpan = 2.0;
// Overlap (intersection over the smaller area) needed for an overlap link.
inline constexpr double kMinOverlap = 0.1;
// Shift tolerance: contours left unlinked on a side are retried grown by
// this fraction about their centroids.
inline constexpr double kOverlapSlack = 0.3;

// mst's candidate edges are the plausible pairs (centres within
// kMaxLinkSpan diameters), found through boxes; its rejected links are the
// absurd edges a spanning tree over its links and each contour's cheapest
// absurd edge to either neighbouring section would take.
// `explain`: each link says why in `why`, for the annotated SDL; without,
// the links' `why` stay empty (the rejected links' never: a diagnostic
// quotes them).
CorrResult infer_mst(const CorrStack& stack, const CorrGeometry& geometry, bool explain = true);
CorrResult infer_overlap(const CorrStack& stack, const CorrGeometry& geometry, bool explain = true);
CorrResult infer_mst(const CorrStack& stack);
CorrResult infer_overlap(const CorrStack& stack);
CorrResult infer_cylinders(const CorrStack& stack);

// --infer=auto: overlap when at least kAutoOverlapShare of the links mst
// would make also overlap, else mst.
inline constexpr double kAutoOverlapShare = 0.9;
struct AutoChoice {
  bool overlap = false;
  double share = 0;  // fraction of mst's links whose contours overlap
  std::size_t mst_links = 0;
  CorrResult mst;  // what mst gives, when it is chosen (explained, if asked); empty when overlap is
};
AutoChoice choose_method(const CorrStack& stack, const CorrGeometry& geometry, bool explain = true);
AutoChoice choose_method(const CorrStack& stack);
// The links' `why` of an mst result computed with explain = false.
void explain_mst(CorrResult& r, const CorrGeometry& geometry);

// Motion, after any method: a contour that moves more than kMaxLinkSpan
// diameters a section (a branch swinging out between coarse sections) is
// linked by no method, and one that moves a diameter or two clear of itself
// by overlap alone neither; each such section makes no surface. Where the
// method left contours open (nothing above, nothing below), an open end and
// the next section's open end are linked when each is the other's nearest of
// the same depth and a similar size (kMotionSize) and their centres lie more
// than kMotionStep diameters apart (contours that overlap are the methods'
// to link or to leave); and only in runs of at least kMotionRun such links
// in consecutive sections whose steps agree (each within half its length of
// the one before): one far pair is as likely two objects, one ending and
// one starting, as one object moving. The links are added to r.links (with
// a reason when `explain`) and taken out of r.rejected; each run is returned.
inline constexpr std::size_t kMotionRun = 3;
inline constexpr double kMotionSize = 1.5;  // largest ratio of mean diameters
inline constexpr double kMotionStep = 1.0;  // least centre distance, in the larger's mean diameters
struct MotionRun {
  std::uint32_t section = 0;            // of the first contour
  std::vector<std::uint32_t> contours;  // one per section from there, kMotionRun + 1 or more
  double step = 0;                      // mean distance between consecutive centres
};
std::vector<MotionRun> link_moving(const CorrGeometry& geometry, CorrResult& r, bool explain = true);

// Intersection area over the smaller area, 0 for contours of different
// nesting depth (a hole never links to an outer contour, nor an island in a
// hole to the contour around that hole).
double overlap_ratio(const std::vector<Vec2>& a, const ContourShape& sa, const std::vector<Vec2>& b,
                     const ContourShape& sb);

}  // namespace sdl
