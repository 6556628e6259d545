// The mesh checker. Topology comes from each vertex's list of triangles;
// geometry sums against a reference point at the centre of the bounding box;
// self-intersections are found by a bounding-volume hierarchy over triangle
// boxes and decided by exact predicates (runtime/geometry/tri_intersect.hpp), over
// the triangles runtime/mesh/layered_check.hpp leaves open when the mesh is
// clean and layered (none, usually), over all of them otherwise.
#include "runtime/mesh/mesh_check.hpp"
#include "runtime/union_find.hpp"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <memory>
#include <mutex>
#include <numeric>

#include "runtime/heap.hpp"
#include "runtime/mesh/layered_check.hpp"
#include "runtime/parallel.hpp"
#include "runtime/geometry/tri_intersect.hpp"

namespace sdl {
namespace {

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

// A fixed-size array left uninitialised, so that the threads filling it also
// take its page faults (std::vector would zero it on one thread first).
template <class T>
class Array {
 public:
  Array() = default;
  explicit Array(std::size_t n) : p_(std::make_unique_for_overwrite<T[]>(n)), n_(n) {}
  T& operator[](std::size_t i) { return p_[i]; }
  const T& operator[](std::size_t i) const { return p_[i]; }
  T* data() { return p_.get(); }
  T* begin() { return p_.get(); }
  T* end() { return p_.get() + n_; }
  std::size_t size() const { return n_; }

 private:
  std::unique_ptr<T[]> p_;
  std::size_t n_ = 0;
};


// Neumaier's compensated sum: volumes of large meshes cancel heavily.
class Sum {
 public:
  void add(double x) {
    double t = s_ + x;
    c_ += std::fabs(s_) >= std::fabs(x) ? (s_ - t) + x : (x - t) + s_;
    s_ = t;
  }
  double value() const { return s_ + c_; }

 private:
  double s_ = 0, c_ = 0;
};

// Floats rounded outward: half the memory of doubles for the tree's walk,
// and a box still holds its triangle, so no overlapping pair is missed.
struct Box {
  float lo[3], hi[3];
};

bool overlap(const Box& a, const Box& b) {
  for (int k = 0; k < 3; ++k)
    if (a.hi[k] < b.lo[k] || b.hi[k] < a.lo[k]) return false;
  return true;
}

// The float nearest x towards -infinity / +infinity, for finite x (no libm call).
float float_down(double x) {
  float f = static_cast<float>(x);
  if (!(f > x)) return f;
  if (f == 0) return -std::numeric_limits<float>::denorm_min();
  auto bits = std::bit_cast<std::uint32_t>(f);
  return std::bit_cast<float>(bits >> 31 ? bits + 1 : bits - 1);
}
float float_up(double x) { return -float_down(-x); }

Box box_of(const detail::TrianglePoints& t) {
  Box b;
  for (int k = 0; k < 3; ++k) {
    double v0 = k == 0 ? t[0].x : k == 1 ? t[0].y : t[0].z;
    double v1 = k == 0 ? t[1].x : k == 1 ? t[1].y : t[1].z;
    double v2 = k == 0 ? t[2].x : k == 1 ? t[2].y : t[2].z;
    b.lo[k] = float_down(std::min({v0, v1, v2}));
    b.hi[k] = float_up(std::max({v0, v1, v2}));
  }
  return b;
}

// The split of [0, n) into chunks: how many, and chunk c as [first, second).
std::size_t chunk_count(std::size_t n) { return std::clamp<std::size_t>(n / 16384, 1, 64); }
std::pair<std::size_t, std::size_t> chunk_bounds(std::size_t n, std::size_t c) {
  const std::size_t chunks = chunk_count(n);
  return {n * c / chunks, n * (c + 1) / chunks};
}

// Calls f(chunk, begin, end) for each chunk of [0, n) on `threads` threads.
// The split depends on n alone, so per-chunk results combined in chunk order
// do not depend on the thread count; small n is one chunk, inline.
template <class F>
void for_chunks(std::size_t n, unsigned threads, F&& f) {
  parallel_for(chunk_count(n), threads, [&](std::size_t c) {
    auto [begin, end] = chunk_bounds(n, c);
    f(c, begin, end);
  });
}

// A binary tree of boxes over the Morton order of their centres (a sort and
// a linear build, not a median split per node). The pair search is split into
// sub-searches in a fixed order and run on worker threads, so what each finds
// does not depend on the thread count.
class Bvh {
 public:
  struct Node {
    Box box;
    std::uint32_t first = 0, count = 0;  // leaf: slots [first, first + count)
    std::uint32_t left = 0;              // inner: children left and left + 1
    bool leaf() const { return count > 0; }
  };

  // boxes[i] is the box of item items[i].
  Bvh(const Array<Box>& boxes, const Array<std::uint32_t>& items, unsigned threads) {
    if (items.size() == 0) return;
    const std::size_t n = items.size();
    // Items in Morton order of their box centres (cubic cells, so the curve
    // splits the longest extent first); a stable sort, so ties keep item order.
    std::vector<std::array<double, 6>> range(chunk_count(n));
    for_chunks(n, threads, [&](std::size_t c, std::size_t begin, std::size_t end) {
      auto& r = range[c];
      for (int k = 0; k < 3; ++k) r[k] = r[k + 3] = centre(boxes[begin], k);
      for (std::size_t i = begin; i < end; ++i)
        for (int k = 0; k < 3; ++k) {
          r[k] = std::min(r[k], centre(boxes[i], k));
          r[k + 3] = std::max(r[k + 3], centre(boxes[i], k));
        }
    });
    double lo[3], hi[3];
    for (int k = 0; k < 3; ++k) {
      lo[k] = range[0][k], hi[k] = range[0][k + 3];
      for (const auto& r : range) lo[k] = std::min(lo[k], r[k]), hi[k] = std::max(hi[k], r[k + 3]);
    }
    const double size = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
    const double scale = size > 0 ? 2097151.0 / size : 0;  // 21 bits per axis
    Array<Keyed> keyed(n), spare(n);
    std::vector<std::uint64_t> varying(chunk_count(n), 0);
    auto morton = [&](std::size_t i) {
      std::uint64_t code = 0;
      for (int k = 0; k < 3; ++k) {
        const double q = (centre(boxes[i], k) - lo[k]) * scale;  // NaN when infinities meet
        code |= spread_bits(q >= 0 ? static_cast<std::uint64_t>(std::min(q, 2097151.0)) : 0) << k;
      }
      return code;
    };
    const std::uint64_t code0 = morton(0);
    for_chunks(n, threads, [&](std::size_t c, std::size_t begin, std::size_t end) {
      for (std::size_t i = begin; i < end; ++i) {
        keyed[i] = {morton(i), static_cast<std::uint32_t>(i)};
        varying[c] |= keyed[i].code ^ code0;
      }
    });
    std::uint64_t vary = 0;
    for (auto v : varying) vary |= v;
    sort_codes(keyed, spare, vary, threads);
    codes_ = Array<std::uint64_t>(n);
    ids_ = Array<std::uint32_t>(n);
    slot_boxes_ = Array<Box>(n);
    for_chunks(n, threads, [&](std::size_t, std::size_t begin, std::size_t end) {
      for (std::size_t i = begin; i < end; ++i) {
        codes_[i] = keyed[i].code;
        ids_[i] = items[keyed[i].id];
        slot_boxes_[i] = boxes[keyed[i].id];
      }
    });
    nodes_.reserve(2 * n / kLeafSize + 2);
    nodes_.emplace_back();
    build(0, 0, static_cast<std::uint32_t>(n));
    codes_ = {};
  }

  // The item in each slot of the tree's order.
  const Array<std::uint32_t>& ids() const { return ids_; }

  // Calls f(si, sj) once for every unordered pair of slots whose boxes overlap;
  // the pairs are split into `jobs.size()` searches, search s calling
  // its Job's f. Job must offer `void operator()(std::uint32_t, std::uint32_t)`.
  template <class Job>
  void for_each_overlapping_pair(std::vector<Job>& jobs, unsigned threads) const {
    parallel_for(jobs.size(), threads, [&](std::size_t s) { search(starts_[s], jobs[s]); });
  }

  // The number of searches for_each_overlapping_pair wants: the node pairs
  // at the top of the search, found by expanding it breadth first.
  std::size_t plan_searches() {
    starts_.clear();
    if (nodes_.empty()) return 0;
    std::vector<std::pair<std::uint32_t, std::uint32_t>> queue{{0, 0}}, next;
    while (!queue.empty() && starts_.size() + queue.size() < kSearches) {
      next.clear();
      for (auto [a, b] : queue) {
        const Node& na = nodes_[a];
        const Node& nb = nodes_[b];
        if (a == b) {
          if (na.leaf()) {
            starts_.push_back({a, b});
          } else {
            next.push_back({na.left, na.left});
            next.push_back({na.left + 1, na.left + 1});
            next.push_back({na.left, na.left + 1});
          }
        } else if (overlap(na.box, nb.box)) {
          if (na.leaf() && nb.leaf()) starts_.push_back({a, b});
          else if (na.leaf() || (!nb.leaf() && extent(nb.box) > extent(na.box))) {
            next.push_back({a, nb.left});
            next.push_back({a, nb.left + 1});
          } else {
            next.push_back({na.left, b});
            next.push_back({na.left + 1, b});
          }
        }
      }
      queue.swap(next);
    }
    starts_.insert(starts_.end(), queue.begin(), queue.end());
    return starts_.size();
  }

 private:
  static constexpr std::uint32_t kLeafSize = 4;
  static constexpr std::size_t kSearches = 256;  // sub-searches of the pair search


  template <class Job>
  void search(std::pair<std::uint32_t, std::uint32_t> start, Job& f) const {
    std::vector<std::pair<std::uint32_t, std::uint32_t>> stack{start};
    while (!stack.empty()) {
      auto [a, b] = stack.back();
      stack.pop_back();
      const Node& na = nodes_[a];
      const Node& nb = nodes_[b];
      if (a == b) {
        if (na.leaf()) {
          for (std::uint32_t i = na.first; i < na.first + na.count; ++i)
            for (std::uint32_t j = i + 1; j < na.first + na.count; ++j) visit(i, j, f);
        } else {
          stack.push_back({na.left, na.left});
          stack.push_back({na.left + 1, na.left + 1});
          stack.push_back({na.left, na.left + 1});
        }
        continue;
      }
      if (!overlap(na.box, nb.box)) continue;
      if (na.leaf() && nb.leaf()) {
        for (std::uint32_t i = na.first; i < na.first + na.count; ++i)
          if (overlap(slot_boxes_[i], nb.box))
            for (std::uint32_t j = nb.first; j < nb.first + nb.count; ++j) visit(i, j, f);
      } else if (na.leaf() || (!nb.leaf() && extent(nb.box) > extent(na.box))) {
        stack.push_back({a, nb.left});
        stack.push_back({a, nb.left + 1});
      } else {
        stack.push_back({na.left, b});
        stack.push_back({na.left + 1, b});
      }
    }
  }

  template <class F>
  void visit(std::uint32_t si, std::uint32_t sj, F& f) const {
    if (overlap(slot_boxes_[si], slot_boxes_[sj])) f(si, sj);
  }

  static float extent(const Box& b) {
    return (b.hi[0] - b.lo[0]) + (b.hi[1] - b.lo[1]) + (b.hi[2] - b.lo[2]);
  }

  static double centre(const Box& b, int k) { return 0.5 * double{b.lo[k]} + 0.5 * double{b.hi[k]}; }

  // Bits 0..20 of x at bits 0, 3, 6, ...
  static std::uint64_t spread_bits(std::uint64_t x) {
    x &= 0x1fffff;
    x = (x | x << 32) & 0x1f00000000ffffull;
    x = (x | x << 16) & 0x1f0000ff0000ffull;
    x = (x | x << 8) & 0x100f00f00f00f00full;
    x = (x | x << 4) & 0x10c30c30c30c30c3ull;
    x = (x | x << 2) & 0x1249249249249249ull;
    return x;
  }

  struct Keyed {
    std::uint64_t code;
    std::uint32_t id;  // index into the items
  };

  // Stable by code. The top 11 of the varying bits scatter the items into
  // buckets (in parallel, stable), then each bucket gets an LSD radix sort on
  // the bits below, 8 a pass, skipping passes where every digit agrees.
  static void sort_codes(Array<Keyed>& v, Array<Keyed>& spare, std::uint64_t vary, unsigned threads) {
    if (vary == 0) return;
    const int top = 63 - std::countl_zero(vary);
    const int shift = std::max(0, top - 10);
    const std::size_t n = v.size(), chunks = chunk_count(n);
    constexpr std::size_t kBuckets = 2048;
    std::vector<std::uint32_t> count(chunks * kBuckets, 0);
    auto bucket = [&](const Keyed& x) { return static_cast<std::size_t>((x.code >> shift) & (kBuckets - 1)); };
    for_chunks(n, threads, [&](std::size_t c, std::size_t begin, std::size_t end) {
      std::uint32_t* cnt = &count[c * kBuckets];
      for (std::size_t i = begin; i < end; ++i) ++cnt[bucket(v[i])];
    });
    // Offsets: bucket-major, chunk order within a bucket (stable).
    std::vector<std::uint32_t> bucket_start(kBuckets + 1, 0);
    std::uint32_t sum = 0;
    for (std::size_t d = 0; d < kBuckets; ++d) {
      bucket_start[d] = sum;
      for (std::size_t c = 0; c < chunks; ++c) {
        const std::uint32_t k = count[c * kBuckets + d];
        count[c * kBuckets + d] = sum;
        sum += k;
      }
    }
    bucket_start[kBuckets] = sum;
    for_chunks(n, threads, [&](std::size_t c, std::size_t begin, std::size_t end) {
      std::uint32_t* next = &count[c * kBuckets];
      for (std::size_t i = begin; i < end; ++i) spare[next[bucket(v[i])]++] = v[i];
    });
    std::swap(v, spare);
    if (shift == 0) return;
    parallel_for(kBuckets, n < 16384 ? 1 : threads, [&](std::size_t d) {
      Keyed* a = v.data() + bucket_start[d];
      Keyed* b = spare.data() + bucket_start[d];
      const std::size_t m = bucket_start[d + 1] - bucket_start[d];
      if (m < 2) return;
      if (m <= 32) {  // insertion sort: stable
        for (std::size_t i = 1; i < m; ++i)
          for (std::size_t j = i; j > 0 && a[j - 1].code > a[j].code; --j) std::swap(a[j - 1], a[j]);
        return;
      }
      bool in_a = true;
      for (int s = 0; s < shift; s += 8) {
        const std::uint64_t mask = (std::uint64_t{1} << std::min(8, shift - s)) - 1;
        std::uint32_t cnt[257] = {};
        for (std::size_t i = 0; i < m; ++i) ++cnt[((a[i].code >> s) & mask) + 1];
        if (std::find(cnt + 1, cnt + 257, m) != cnt + 257) continue;
        for (int k = 0; k < 256; ++k) cnt[k + 1] += cnt[k];
        for (std::size_t i = 0; i < m; ++i) b[cnt[(a[i].code >> s) & mask]++] = a[i];
        std::swap(a, b);
        in_a = !in_a;
      }
      if (!in_a) std::copy(a, a + m, b);  // a is the spare's range: copy back into v
    });
  }

  // Splits [lo, hi) where the highest bit in which its codes differ turns on
  // (the middle when all codes agree); leaves hold at most kLeafSize.
  void build(std::uint32_t node, std::uint32_t lo, std::uint32_t hi) {
    if (hi - lo <= kLeafSize) {
      nodes_[node].first = lo;
      nodes_[node].count = hi - lo;
      fit(node);
      return;
    }
    std::uint32_t mid = lo + (hi - lo) / 2;
    const std::uint64_t diff = codes_[lo] ^ codes_[hi - 1];
    if (diff != 0) {
      const std::uint64_t bit = std::uint64_t{1} << (63 - std::countl_zero(diff));
      mid = static_cast<std::uint32_t>(std::partition_point(codes_.begin() + lo, codes_.begin() + hi,
                                                            [&](std::uint64_t c) { return !(c & bit); }) -
                                       codes_.begin());
    }
    auto left = static_cast<std::uint32_t>(nodes_.size());
    nodes_[node].left = left;
    nodes_.emplace_back();
    nodes_.emplace_back();
    build(left, lo, mid);
    build(left + 1, mid, hi);
    fit(node);
  }

  // A node's box, once its children have theirs.
  void fit(std::uint32_t node) {
    Node& n = nodes_[node];
    Box box;
    if (n.leaf()) {
      box = slot_boxes_[n.first];
      for (std::uint32_t i = n.first + 1; i < n.first + n.count; ++i) unite(box, slot_boxes_[i]);
    } else {
      box = nodes_[n.left].box;
      unite(box, nodes_[n.left + 1].box);
    }
    nodes_[node].box = box;
  }

  static void unite(Box& a, const Box& b) {
    for (int k = 0; k < 3; ++k) {
      a.lo[k] = std::min(a.lo[k], b.lo[k]);
      a.hi[k] = std::max(a.hi[k], b.hi[k]);
    }
  }

  std::vector<Node> nodes_;
  Array<std::uint64_t> codes_;  // while building
  Array<std::uint32_t> ids_;    // item in each slot
  Array<Box> slot_boxes_;       // its box
  std::vector<std::pair<std::uint32_t, std::uint32_t>> starts_;
};

std::string plural(std::size_t n, const char* one, const char* many) {
  return fmt::format("{} {}", n, n == 1 ? one : many);
}

bool finite(Vec3 p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }

// True when the triangle's projection along the axis of n's largest component
// is surely not collinear: its orientation, in floating point, clears an error
// bound (Shewchuk's, with margin; no underflow or overflow). A cheap inline
// answer for nearly every triangle; is_collinear decides the rest exactly.
bool surely_not_collinear(const detail::TrianglePoints& p, Vec3 n) {
  const double mx = std::fabs(n.x), my = std::fabs(n.y), mz = std::fabs(n.z);
  const int axis = mx >= my ? (mx >= mz ? 0 : 2) : (my >= mz ? 1 : 2);
  auto at = [](Vec3 q, int k) { return k == 0 ? q.x : k == 1 ? q.y : q.z; };
  const int i = (axis + 1) % 3, j = (axis + 2) % 3;
  const double d[4] = {at(p[0], i) - at(p[2], i), at(p[1], j) - at(p[2], j), at(p[0], j) - at(p[2], j),
                       at(p[1], i) - at(p[2], i)};
  for (double x : d)
    if (x != 0 && std::fabs(x) < 1e-150) return false;
  const double l = d[0] * d[1], r = d[2] * d[3], permanent = std::fabs(l) + std::fabs(r);
  if (!(permanent > 1e-250 && permanent < 1e250)) return false;
  return std::fabs(l - r) > 4 * std::numeric_limits<double>::epsilon() * permanent;
}

enum class TriKind : std::uint8_t { Proper, Invalid, Repeated };

// The first offender of one kind and how many, per chunk; chunks merge in order.
struct Tally {
  std::size_t count = 0;
  std::uint64_t first = kNone;
  void add(std::uint64_t x) {
    if (count++ == 0) first = x;
  }
  void merge(const Tally& o) {
    if (count == 0) first = o.first;
    count += o.count;
  }
};

struct TriangleChunk {
  Tally invalid;
  std::size_t proper = 0, repeated = 0;
  std::uint32_t lo = kNone, hi = 0;  // the vertices of its proper triangles lie in [lo, hi]
  // Of vertex lo + i: its proper triangles here (parallel incidence). 16 bits,
  // half of what these take at the checker's peak (3.5 MB on the vessel
  // tree); a vertex in 65,535 triangles or more sends the lists to the serial path.
  std::vector<std::uint16_t> count;
  bool counted = false;
};

struct VertexChunk {
  Tally unused, nonfinite, added, boundary, nonmanifold, misoriented;
  std::size_t vertices = 0, fan_vertices = 0, edges = 0;
  Vec3 lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
          std::numeric_limits<double>::infinity()};
  Vec3 hi = -lo;
  // The rare kinds, for the serial steps after: (edge, a triangle of it), (a triangle, uses).
  std::vector<std::pair<std::uint64_t, std::uint32_t>> boundary_edges;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> nonmanifold_edges;
  std::vector<std::uint32_t> pinched;  // vertices whose link is not one piece, ascending
};

struct ComponentWork {
  std::size_t vertices = 0, boundary_edges = 0;
  std::size_t nonmanifold_edges = 0, nonmanifold_uses = 0;  // edges in 3 or more triangles; their uses
  bool nonmanifold = false, nonorientable = false;
  Sum area, det;
};

// Disjoint sets over triangles that threads unite concurrently. A link goes
// from the larger root to the smaller by compare-and-swap, so a set's root is
// its smallest member whatever the order of the unions, as in UnionFind.
class ConcurrentSets {
 public:
  explicit ConcurrentSets(std::uint32_t* parent) : p_(parent) {}
  // Path halving, except at x itself: a triangle keeps pointing at its
  // strip's first (see check_mesh), so unite's test of the parents stays cheap.
  std::uint32_t find(std::uint32_t x) const {
    if (const std::uint32_t p = load(x); p != x) x = p;
    for (std::uint32_t p; (p = load(x)) != x;) {
      const std::uint32_t g = load(p);
      if (g != p) store(x, g);  // any ancestor is a valid parent
      x = g;
    }
    return x;
  }
  void unite(std::uint32_t a, std::uint32_t b) const {
    if (load(a) == load(b)) return;  // the same parent: one set already
    for (;;) {
      a = find(a);
      b = find(b);
      if (a == b) return;
      if (a < b) std::swap(a, b);
      std::uint32_t expected = a;
      if (std::atomic_ref(p_[a]).compare_exchange_weak(expected, b, std::memory_order_relaxed)) return;
    }
  }
  // The root, which x then points at directly.
  std::uint32_t flatten(std::uint32_t x) const {
    const std::uint32_t r = find(x);
    if (r != x) store(x, r);
    return r;
  }

 private:
  std::uint32_t load(std::uint32_t x) const { return std::atomic_ref(p_[x]).load(std::memory_order_relaxed); }
  void store(std::uint32_t x, std::uint32_t v) const { std::atomic_ref(p_[x]).store(v, std::memory_order_relaxed); }
  std::uint32_t* p_;
};

// The proper triangles at each vertex v, in triangle order: incident[start[v]]
// .. incident[start[v + 1] - 1], a counting sort. The counts come with the
// triangles' classification: either in start[v + 1] (serial), or, when each
// chunk of triangles uses a narrow range of vertices (layered meshes do), in
// per-chunk counters over that range, and then it runs in parallel. False,
// with nothing built, when a vertex's list is too long for those counters:
// then count serially and build with local = false.
bool build_incidence(const std::vector<Triangle>& tris, const Array<TriKind>& kind, std::size_t nv,
                     std::vector<TriangleChunk>& tc, bool local, unsigned threads, Array<std::uint32_t>& start,
                     Array<std::uint32_t>& incident) {
  const std::size_t nt = tris.size(), chunks = tc.size();
  start[0] = 0;
  if (!local) {
    for (std::size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t t = 0; t < nt; ++t)
      if (kind[t] == TriKind::Proper)
        for (auto v : tris[t]) incident[fill[v]++] = static_cast<std::uint32_t>(t);
    return true;
  }
  // Per vertex: its degree, and each chunk's counter becomes where that
  // chunk's triangles start in the vertex's list (chunk order, so triangle order).
  std::vector<std::uint32_t> chunk_sum(chunk_count(nv));
  std::atomic<bool> too_long{false};
  for_chunks(nv, threads, [&](std::size_t vc, std::size_t begin, std::size_t end) {
    for (std::size_t v = begin; v < end; ++v) start[v + 1] = 0;
    bool wide = false;
    for (std::size_t c = 0; c < chunks; ++c) {
      if (!tc[c].counted || tc[c].hi < begin || tc[c].lo >= end) continue;
      const std::size_t lo = std::max<std::size_t>(begin, tc[c].lo), hi = std::min<std::size_t>(end - 1, tc[c].hi);
      for (std::size_t v = lo; v <= hi; ++v) {
        std::uint16_t& k = tc[c].count[v - tc[c].lo];
        const std::uint32_t x = k;
        wide |= start[v + 1] + x > 0xFFFF;  // the fill below counts k up to start[v + 1] + x - 1
        k = static_cast<std::uint16_t>(start[v + 1]);
        start[v + 1] += x;
      }
    }
    if (wide) too_long = true;
    std::uint32_t sum = 0;
    for (std::size_t v = begin; v < end; ++v) start[v + 1] = sum += start[v + 1];
    chunk_sum[vc] = sum;
  });
  if (too_long) {
    for (auto& ch : tc) ch.count = {};
    return false;
  }
  std::vector<std::uint32_t> offset(chunk_sum.size(), 0);
  for (std::size_t vc = 1; vc < offset.size(); ++vc) offset[vc] = offset[vc - 1] + chunk_sum[vc - 1];
  for_chunks(nv, threads, [&](std::size_t vc, std::size_t begin, std::size_t end) {
    for (std::size_t v = begin; v < end; ++v) start[v + 1] += offset[vc];
  });
  for_chunks(nt, threads, [&](std::size_t c, std::size_t begin, std::size_t end) {
    for (std::size_t t = begin; t < end; ++t)
      if (kind[t] == TriKind::Proper)
        for (auto v : tris[t]) incident[start[v] + tc[c].count[v - tc[c].lo]++] = static_cast<std::uint32_t>(t);
    tc[c].count = {};
  });
  return true;
}

// One vertex's fan: per incident triangle, its corner after the vertex and
// the one before (it runs v -> a and b -> v), on scratch vectors.
struct Fan {
  std::vector<std::uint32_t> tri, a, b, next, lid, parent;
  std::vector<std::uint64_t> keys;
  void resize(std::size_t d) {
    if (tri.size() >= d) return;
    for (auto* x : {&tri, &a, &b, &next}) x->resize(d);
  }
  std::uint32_t root(std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
};

// True when each edge at the fan's vertex is in exactly two of its d
// triangles, run opposite ways (the usual case: no sort needed); next[i] is
// then the triangle across the edge v -> a[i].
bool closed_fan(Fan& f, std::uint32_t d) {
  if (d > 64) return false;
  // next[i] = the first j with b[j] == a[i]. When that is one-to-one, the a[i]
  // are distinct (equal ones would share their first j), so the b[j] are the
  // same vertices once each: every edge v-w has one use each way.
  std::uint64_t hit = 0;
  // The usual small fan padded to a fixed-length row, which the compiler vectorises.
  std::uint32_t b8[8];
  std::fill(b8, b8 + 8, kNone);
  std::copy(f.b.begin(), f.b.begin() + std::min(d, 8u), b8);
  for (std::uint32_t i = 0; i < d; ++i) {
    std::uint64_t m = 0;
    if (d <= 8) {
      for (std::uint32_t j = 0; j < 8; ++j) m |= std::uint64_t{b8[j] == f.a[i]} << j;
      m &= (std::uint64_t{1} << d) - 1;  // should kNone be a vertex after all
    } else {
      for (std::uint32_t j = 0; j < d; ++j) m |= std::uint64_t{f.b[j] == f.a[i]} << j;
    }
    if (m == 0) return false;
    const std::uint64_t first = m & (~m + 1);
    if (hit & first) return false;
    hit |= first;
    f.next[i] = static_cast<std::uint32_t>(std::countr_zero(first));
  }
  return true;
}

// A triangle's area and volume term (six times the signed volume of the
// tetrahedron on ref), from n = (p1 - p0) x (p2 - p0). The totals take them
// as measure_triangles computes them; the sums by component and tube compute
// them again here, so both see the same bits.
struct Measure {
  double area, det;
};
Measure measure(const detail::TrianglePoints& p, Vec3 n, Vec3 ref) {
  return {0.5 * norm(n), dot(p[0] - ref, cross(p[1] - ref, p[2] - ref))};
}

constexpr std::uint32_t kMixed = kNone - 1;  // a chunk's summed triangles are in several tubes
enum : std::uint8_t { kSkip, kSummed, kTestable };  // a triangle's part in the sums; kTestable is summed too

// check_mesh's phases and what each hands on to the next. They run in the
// order declared: classify the triangles, build the incidence lists, walk
// each vertex's fan (topology), measure each triangle (geometry), number the
// components, then orientability, genus, the sums per component and tube,
// self-intersections, and last the list of problems.
struct MeshCheck {
  MeshCheck(const Mesh& m, const MeshCheckOptions& o, MeshReport& report)
      : mesh(m), options(o), r(report), pos(m.positions), tris(m.triangles), nv(pos.size()), nt(tris.size()),
        threads(o.threads), chunks(chunk_count(nt)), vchunks(chunk_count(nv)),
        serial_counts(threads == 1 || chunks == 1), with_tubes(!m.tube_names.empty()), kind(nt), parent(nt),
        tc(chunks), start(nv + 1), sets(parent.data()) {}

  // Each triangle proper, invalid (an index out of range) or repeated (an index twice); the strips' sets.
  void classify_triangles();
  // The proper triangles at each vertex, in triangle order.
  void build_incidence_lists();
  // Per vertex: counts, bounds, its fan's edges (uniting triangles across them), pinched or not.
  void walk_fans();
  void walk_vertices(VertexChunk& ch, std::size_t begin, std::size_t end) const;
  // The vertex chunks' tallies into the report.
  void merge_vertex_chunks();
  // Boundary edges joined into loops.
  void count_boundary_loops();
  // Without pinched vertices or misoriented edges the phases after need of
  // each vertex only one of its triangles: 4 bytes a vertex instead of the
  // incidence lists' 12 a triangle, freed before geometry makes its arrays.
  void keep_first_incident();
  // Per triangle: area, volume term, degenerate or testable; the total sums alongside.
  void measure_triangles();
  // Components in order of their first triangle, and each triangle's.
  void number_components();
  // Each component's boundary and non-manifold edges, and its vertices whose link is one piece.
  void count_component_edges_and_vertices();
  // Vertices whose link is several pieces: their components, and whether one is pinched there.
  void split_pinched_vertices();
  // Whether a consistent orientation exists, per component.
  void check_orientability();
  // Euler characteristic and genus, per component and in all.
  void euler_and_genus();
  // Area and volume per component and per tube.
  void sum_by_component_and_tube();
  // What only the phases before needed (kinds, incidence, sets, components):
  // freed before the self-intersection search allocates its own, so the two
  // never add up at the peak.
  void release_topology();
  // The layered proof, else the exact pair search.
  void find_self_intersections();
  void search_pairs(const std::vector<std::uint32_t>* only = nullptr);
  // What fails, most fundamental first.
  std::vector<std::string> list_problems() const;

  std::uint32_t tube_of(std::size_t t) const {
    std::size_t tube = t < mesh.triangle_origins.size() ? mesh.triangle_origins[t].tube : 0;
    return static_cast<std::uint32_t>(std::min(tube, mesh.tube_names.size()));
  }
  std::uint32_t comp_of(std::uint32_t t) const { return r.components == 1 ? 0u : comp[t]; }

  const Mesh& mesh;
  const MeshCheckOptions& options;
  MeshReport& r;
  const std::vector<Vec3>& pos;
  const std::vector<Triangle>& tris;
  const std::size_t nv, nt;
  const unsigned threads;
  const std::size_t chunks, vchunks;
  const bool serial_counts;
  const bool with_tubes;

  // Classification.
  Array<TriKind> kind;
  Array<std::uint32_t> parent;  // of the triangles' sets (components)
  std::vector<TriangleChunk> tc;
  Array<std::uint32_t> start;  // of the incidence lists; first each vertex's count in start[v + 1]
  const ConcurrentSets sets;
  Tally invalid;
  std::size_t proper = 0, repeated = 0;
  std::vector<std::uint8_t> repeated_used;
  // Incidence.
  Array<std::uint32_t> incident;
  Array<std::uint32_t> first_incident;  // once incident is freed: a triangle at each used vertex
  // Topology.
  std::vector<VertexChunk> vcs;
  Tally unused, nonfinite, added, boundary, nonmanifold, misoriented;
  std::size_t fan_vertices = 0;
  Vec3 lo, hi;
  // Geometry.
  Vec3 ref;
  Array<std::uint8_t> role;
  // Per chunk, its triangles' measures until the totals have taken them:
  // the whole mesh's would be 16 bytes a triangle at the checker's peak.
  std::vector<Array<Measure>> chunk_measures;
  std::vector<std::size_t> chunk_degenerate, chunk_testable, chunk_summed, chunk_roots;
  std::vector<std::uint32_t> chunk_first_degenerate, chunk_first_root, chunk_tube;
  Sum total_area, total_det;
  std::uint32_t first_degenerate = kNone;
  // Components.
  std::vector<ComponentWork> work;
  Array<std::uint32_t> comp;  // only with two or more components; else 0 for every proper triangle
  std::uint32_t first_fan = kNone;
};

void MeshCheck::classify_triangles() {
  if (serial_counts)
    for (std::size_t v = 0; v <= nv; ++v) start[v] = 0;
  std::atomic<std::size_t> counters{0};  // given to chunks for the parallel incidence; at most 4 nv
  // A run of consecutive proper triangles each sharing an edge with the one
  // before (a tiled strip) is one set from the start, under its first: the
  // unions across edges then mostly find their triangles already joined.
  for_chunks(nt, threads, [&](std::size_t c, std::size_t begin, std::size_t end) {
    TriangleChunk ch;  // filled here, stored at the end: no false sharing between chunks
    std::uint32_t run = kNone;
    for (std::size_t t = begin; t < end; ++t) {
      const Triangle& tr = tris[t];
      parent[t] = static_cast<std::uint32_t>(t);
      if (tr[0] >= nv || tr[1] >= nv || tr[2] >= nv) {
        kind[t] = TriKind::Invalid;
        ch.invalid.add(t);
        run = kNone;
      } else if (tr[0] == tr[1] || tr[1] == tr[2] || tr[2] == tr[0]) {
        kind[t] = TriKind::Repeated;
        ++ch.repeated;
        run = kNone;
      } else {
        kind[t] = TriKind::Proper;
        ++ch.proper;
        ch.lo = std::min({ch.lo, tr[0], tr[1], tr[2]});
        ch.hi = std::max({ch.hi, tr[0], tr[1], tr[2]});
        if (serial_counts)
          for (auto v : tr) ++start[v + 1];
        if (run != kNone) {
          const Triangle& pr = tris[t - 1];
          int shared = 0;
          for (auto v : tr) shared += (v == pr[0]) + (v == pr[1]) + (v == pr[2]);
          if (shared >= 2) parent[t] = run;
          else run = static_cast<std::uint32_t>(t);
        } else {
          run = static_cast<std::uint32_t>(t);
        }
      }
    }
    const std::size_t span = ch.proper > 0 ? std::size_t{ch.hi} - ch.lo + 1 : 0;
    if (!serial_counts && span > 0 && counters.fetch_add(span, std::memory_order_relaxed) + span <= 4 * nv) {
      ch.count.assign(span, 0);
      bool wrapped = false;
      for (std::size_t t = begin; t < end; ++t)  // again, from cache
        if (kind[t] == TriKind::Proper)
          for (auto v : tris[t]) wrapped |= ++ch.count[v - ch.lo] == 0;
      ch.counted = !wrapped;
      if (wrapped) ch.count = {};
    }
    tc[c] = std::move(ch);
  });
  for (const auto& ch : tc) {
    invalid.merge(ch.invalid);
    proper += ch.proper;
    repeated += ch.repeated;
  }
  r.invalid_triangles = invalid.count;
  // Vertices used only by repeated-index triangles, which take no part in topology.
  repeated_used.assign(repeated > 0 ? nv : 0, 0);
  if (repeated > 0)
    for (std::size_t t = 0; t < nt; ++t)
      if (kind[t] == TriKind::Repeated)
        for (auto v : tris[t]) repeated_used[v] = 1;
}

void MeshCheck::build_incidence_lists() {
  auto count_here = [&] {
    for (std::size_t v = 0; v <= nv; ++v) start[v] = 0;
    for (std::size_t t = 0; t < nt; ++t)
      if (kind[t] == TriKind::Proper)
        for (auto v : tris[t]) ++start[v + 1];
  };
  bool local = !serial_counts;
  for (const auto& ch : tc) local = local && (ch.counted || ch.proper == 0);
  if (!serial_counts && !local) count_here();  // too wide a spread of vertices, or a chunk's count wrapped
  incident = Array<std::uint32_t>(3 * proper);
  if (!build_incidence(tris, kind, nv, tc, local, threads, start, incident)) {  // a list too long for 16 bits
    count_here();
    build_incidence(tris, kind, nv, tc, false, threads, start, incident);
  }
}

void MeshCheck::walk_fans() {
  // Per vertex, in parallel: the vertex counts and bounding box, and from its
  // fan the undirected edges {v, w} with w > v (an edge's uses are the
  // triangles at v that also hold w), uniting triangles across them, and
  // whether the link (the fan's far edges) is one piece.
  vcs.resize(vchunks);
  for_chunks(nv, threads, [&](std::size_t vc, std::size_t begin, std::size_t end) {
    VertexChunk ch;  // stored at the end, as the triangles' chunks
    walk_vertices(ch, begin, end);
    vcs[vc] = std::move(ch);
  });
  merge_vertex_chunks();
}

// Vertices [begin, end), each from its fan: counts and bounds, its edges {v, w}
// with w > v (an edge's uses are the triangles at v that also hold w), and
// whether its link is one piece.
void MeshCheck::walk_vertices(VertexChunk& ch, std::size_t begin, std::size_t end) const {
  Fan f;
  for (std::size_t v = begin; v < end; ++v) {
    const std::uint32_t s = start[v], d = start[v + 1] - s;
    const auto u = static_cast<std::uint32_t>(v);
    if (d == 0 && (repeated_used.empty() || !repeated_used[v])) {
      ch.unused.add(v);
    } else {
      ++ch.vertices;
      const Vec3 p = pos[v];
      if (!finite(p)) {
        ch.nonfinite.add(v);
      } else {
        ch.lo = {std::min(ch.lo.x, p.x), std::min(ch.lo.y, p.y), std::min(ch.lo.z, p.z)};
        ch.hi = {std::max(ch.hi.x, p.x), std::max(ch.hi.y, p.y), std::max(ch.hi.z, p.z)};
      }
    }
    if (v < mesh.added.size() && mesh.added[v]) ch.added.add(v);
    if (d == 0) continue;
    ++ch.fan_vertices;
    f.resize(d);
    for (std::uint32_t i = 0; i < d; ++i) {
      const std::uint32_t t = incident[s + i];
      const Triangle& tr = tris[t];
      const int c = (tr[1] == u) | (tr[2] == u) << 1;  // the corner at v, without branches
      f.tri[i] = t;
      f.a[i] = tr[c == 2 ? 0 : c + 1];
      f.b[i] = tr[c == 0 ? 2 : c - 1];
    }
    if (closed_fan(f, d)) {
      for (std::uint32_t i = 0; i < d; ++i)
        if (f.a[i] > u) {
          ++ch.edges;
          sets.unite(f.tri[i], f.tri[f.next[i]]);
        }
      // The link's pieces are the cycles of next.
      std::uint32_t len = 1;
      for (std::uint32_t j = f.next[0]; j != 0; j = f.next[j]) ++len;
      if (len != d) ch.pinched.push_back(u);
      continue;
    }
    // Otherwise group the far corners by vertex: (w << 32) | (2 i + side),
    // side 0 for a[i] (the triangle runs v -> w), 1 for b[i] (w -> v).
    f.keys.clear();
    for (std::uint32_t i = 0; i < d; ++i) {
      f.keys.push_back(std::uint64_t{f.a[i]} << 32 | (2 * i));
      f.keys.push_back(std::uint64_t{f.b[i]} << 32 | (2 * i + 1));
    }
    const std::size_t n = f.keys.size();
    if (n > 32) {
      std::sort(f.keys.begin(), f.keys.end());
    } else {
      for (std::size_t i = 1; i < n; ++i)
        for (std::size_t j = i; j > 0 && f.keys[j - 1] > f.keys[j]; --j) std::swap(f.keys[j - 1], f.keys[j]);
    }
    f.lid.resize(n);
    std::uint32_t groups = 0;
    for (std::size_t g = 0; g < n;) {
      const auto w = static_cast<std::uint32_t>(f.keys[g] >> 32);
      std::size_t h = g;
      while (h < n && static_cast<std::uint32_t>(f.keys[h] >> 32) == w) f.lid[f.keys[h++] & 0xffffffffu] = groups;
      ++groups;
      if (w > u) {
        ++ch.edges;
        const std::uint64_t key = std::uint64_t{u} << 32 | w;
        auto use = [&](std::size_t i) { return f.tri[(f.keys[i] & 0xffffffffu) >> 1]; };
        if (h - g == 1) {
          ch.boundary.add(key);
          ch.boundary_edges.push_back({key, use(g)});
        } else if (h - g == 2) {
          if (((f.keys[g] ^ f.keys[g + 1]) & 1) == 0) ch.misoriented.add(key);
          sets.unite(use(g), use(g + 1));
        } else {
          ch.nonmanifold.add(key);
          ch.nonmanifold_edges.push_back({use(g), static_cast<std::uint32_t>(h - g)});
          for (std::size_t i = g + 1; i < h; ++i) sets.unite(use(g), use(i));
        }
      }
      g = h;
    }
    f.parent.resize(groups);
    std::iota(f.parent.begin(), f.parent.end(), 0u);
    std::uint32_t pieces = groups;
    for (std::uint32_t i = 0; i < d; ++i) {
      const std::uint32_t ra = f.root(f.lid[2 * i]), rb = f.root(f.lid[2 * i + 1]);
      if (ra != rb) {
        f.parent[ra] = rb;
        --pieces;
      }
    }
    if (pieces != 1) ch.pinched.push_back(u);
  }
}

void MeshCheck::merge_vertex_chunks() {
  lo = vcs[0].lo, hi = vcs[0].hi;
  for (const auto& ch : vcs) {
    unused.merge(ch.unused);
    nonfinite.merge(ch.nonfinite);
    added.merge(ch.added);
    boundary.merge(ch.boundary);
    nonmanifold.merge(ch.nonmanifold);
    misoriented.merge(ch.misoriented);
    r.vertices += ch.vertices;
    r.edges += ch.edges;
    fan_vertices += ch.fan_vertices;
    // In chunk order, like one pass over the vertices (which of -0 and +0 is kept).
    lo = {std::min(lo.x, ch.lo.x), std::min(lo.y, ch.lo.y), std::min(lo.z, ch.lo.z)};
    hi = {std::max(hi.x, ch.hi.x), std::max(hi.y, ch.hi.y), std::max(hi.z, ch.hi.z)};
  }
  r.unused_vertices = unused.count;
  r.nonfinite_vertices = nonfinite.count;
  r.added_vertices = added.count;
  r.boundary_edges = boundary.count;
  r.nonmanifold_edges = nonmanifold.count;
  r.misoriented_edges = misoriented.count;
}

void MeshCheck::count_boundary_loops() {
  if (r.boundary_edges > 0) {
    UnionFind boundary_sets(nv);
    std::vector<std::uint8_t> on_boundary(nv, 0);
    for (const auto& ch : vcs)
      for (auto [key, t] : ch.boundary_edges) {
        auto a = static_cast<std::uint32_t>(key >> 32), b = static_cast<std::uint32_t>(key);
        boundary_sets.unite(a, b);
        on_boundary[a] = on_boundary[b] = 1;
      }
    for (std::size_t v = 0; v < nv; ++v)
      if (on_boundary[v] && boundary_sets.find(static_cast<std::uint32_t>(v)) == v) ++r.boundary_loops;
  }
}

void MeshCheck::keep_first_incident() {
  if (r.misoriented_edges > 0) return;
  for (const auto& ch : vcs)
    if (!ch.pinched.empty()) return;
  first_incident = Array<std::uint32_t>(nv);
  for_chunks(nv, threads, [&](std::size_t, std::size_t begin, std::size_t end) {
    for (std::size_t v = begin; v < end; ++v) first_incident[v] = start[v] == start[v + 1] ? kNone : incident[start[v]];
  });
  incident = {};
}

void MeshCheck::measure_triangles() {
  // Geometry per triangle, in parallel, against the centre of the bounding
  // box; with each triangle's component root. The sums come after, in
  // triangle order, as the compensated sums depend on the order.
  ref = lo.x <= hi.x ? 0.5 * lo + 0.5 * hi : Vec3{};
  role = Array<std::uint8_t>(nt);
  chunk_measures.resize(chunks);
  chunk_degenerate.assign(chunks, 0), chunk_testable.assign(chunks, 0), chunk_summed.assign(chunks, 0);
  chunk_roots.assign(chunks, 0);
  chunk_first_degenerate.assign(chunks, kNone), chunk_first_root.assign(chunks, kNone);
  chunk_tube.assign(chunks, kNone);
  // The total sums run alongside: whoever finishes a chunk adds, in order,
  // the finished chunks next in line (while its data is still in cache).
  std::mutex sum_mutex;
  std::size_t next_sum = 0;
  bool summing = false;
  std::vector<std::uint8_t> chunk_done(chunks, 0);
  auto sum_chunk = [&](std::size_t c) {
    auto [begin, end] = chunk_bounds(nt, c);
    const Array<Measure>& m = chunk_measures[c];
    for (std::size_t t = begin; t < end; ++t)
      if (role[t] != kSkip) {
        total_area.add(m[t - begin].area);
        total_det.add(m[t - begin].det);
      }
    chunk_measures[c] = {};
  };
  for_chunks(nt, threads, [&](std::size_t c, std::size_t begin, std::size_t end) {
    // Counted in locals, stored at the end: no false sharing between chunks.
    std::size_t degenerate = 0, testable = 0, summed_here = 0, roots = 0;
    std::uint32_t first_degenerate_here = kNone, first_root = kNone, tube_here = kNone;
    Array<Measure> m(end - begin);
    for (std::size_t t = begin; t < end; ++t) {
      role[t] = kSkip;
      if (kind[t] == TriKind::Invalid) continue;
      if (kind[t] == TriKind::Repeated) {
        if (degenerate++ == 0) first_degenerate_here = static_cast<std::uint32_t>(t);
        continue;
      }
      if (sets.flatten(static_cast<std::uint32_t>(t)) == t && roots++ == 0) first_root = static_cast<std::uint32_t>(t);
      detail::TrianglePoints p{pos[tris[t][0]], pos[tris[t][1]], pos[tris[t][2]]};
      if (!finite(p[0]) || !finite(p[1]) || !finite(p[2])) continue;
      const Vec3 n = cross(p[1] - p[0], p[2] - p[0]);
      if (!surely_not_collinear(p, n) && detail::is_collinear(p)) {
        if (degenerate++ == 0) first_degenerate_here = static_cast<std::uint32_t>(t);
        role[t] = kSummed;
      } else {
        role[t] = kTestable;
        ++testable;
      }
      m[t - begin] = measure(p, n, ref);
      ++summed_here;
      if (with_tubes && tube_here != kMixed) {
        const std::uint32_t tube = tube_of(t);
        tube_here = tube_here == kNone || tube_here == tube ? tube : kMixed;
      }
    }
    chunk_degenerate[c] = degenerate;
    chunk_first_degenerate[c] = first_degenerate_here;
    chunk_testable[c] = testable;
    chunk_summed[c] = summed_here;
    chunk_roots[c] = roots;
    chunk_first_root[c] = first_root;
    chunk_tube[c] = tube_here;
    std::unique_lock lock(sum_mutex);
    chunk_measures[c] = std::move(m);
    chunk_done[c] = 1;
    if (summing) return;  // the one summing takes this chunk when its turn comes
    summing = true;
    while (next_sum < chunks && chunk_done[next_sum]) {
      const std::size_t k = next_sum++;
      lock.unlock();
      sum_chunk(k);
      lock.lock();
    }
    summing = false;
  });
  for (std::size_t c = 0; c < chunks; ++c)
    if (chunk_degenerate[c] > 0) {
      if (r.degenerate_triangles == 0) first_degenerate = chunk_first_degenerate[c];
      r.degenerate_triangles += chunk_degenerate[c];
    }
}

void MeshCheck::number_components() {
  std::vector<std::size_t> comp_base(chunks + 1, 0);
  for (std::size_t c = 0; c < chunks; ++c) comp_base[c + 1] = comp_base[c] + chunk_roots[c];
  r.components = comp_base[chunks];
  r.component_stats.resize(r.components);
  work.resize(r.components);
  if (r.components == 1) {
    for (std::size_t c = 0; c < chunks; ++c)
      if (chunk_roots[c] > 0) r.component_stats[0].first_triangle = chunk_first_root[c];
    r.component_stats[0].triangles = proper;
  } else if (r.components > 1) {
    comp = Array<std::uint32_t>(nt);
    for_chunks(nt, threads, [&](std::size_t c, std::size_t begin, std::size_t end) {
      std::size_t id = comp_base[c];
      for (std::size_t t = begin; t < end; ++t)
        if (kind[t] == TriKind::Proper && parent[t] == t) {
          comp[t] = static_cast<std::uint32_t>(id);
          r.component_stats[id++].first_triangle = static_cast<std::uint32_t>(t);
        }
    });
    std::vector<std::vector<std::pair<std::uint32_t, std::size_t>>> runs(chunks);  // (component, triangles)
    for_chunks(nt, threads, [&](std::size_t c, std::size_t begin, std::size_t end) {
      auto& run = runs[c];
      for (std::size_t t = begin; t < end; ++t) {
        if (kind[t] != TriKind::Proper) {
          comp[t] = kNone;
          continue;
        }
        if (parent[t] != t) comp[t] = comp[parent[t]];
        if (!run.empty() && run.back().first == comp[t]) ++run.back().second;
        else run.push_back({comp[t], 1});
      }
    });
    for (const auto& run : runs)
      for (auto [c, k] : run) r.component_stats[c].triangles += k;
  }
}

void MeshCheck::count_component_edges_and_vertices() {
  for (const auto& ch : vcs) {
    for (auto [key, t] : ch.boundary_edges) ++work[comp_of(t)].boundary_edges;
    for (auto [t, uses] : ch.nonmanifold_edges) {
      ComponentWork& w = work[comp_of(t)];
      w.nonmanifold = true;
      ++w.nonmanifold_edges;
      w.nonmanifold_uses += uses;
    }
  }

  // Vertices per component: a vertex whose link is one piece is in the
  // component of any of its triangles; pinched ones are counted below.
  if (r.components == 1) {
    work[0].vertices = fan_vertices;
  } else if (r.components > 1) {
    std::vector<std::vector<std::pair<std::uint32_t, std::size_t>>> runs(vchunks);  // (component, vertices)
    for_chunks(nv, threads, [&](std::size_t vc, std::size_t begin, std::size_t end) {
      auto& run = runs[vc];
      auto pinched = vcs[vc].pinched.begin();
      for (std::size_t v = begin; v < end; ++v) {
        if (start[v] == start[v + 1]) continue;
        if (pinched != vcs[vc].pinched.end() && *pinched == v) {
          ++pinched;
          continue;
        }
        const std::uint32_t c = comp[incident.size() > 0 ? incident[start[v]] : first_incident[v]];
        if (!run.empty() && run.back().first == c) ++run.back().second;
        else run.push_back({c, 1});
      }
    });
    for (const auto& run : runs)
      for (auto [c, k] : run) work[c].vertices += k;
  }
}

void MeshCheck::split_pinched_vertices() {
  // Pinched vertices: the link's pieces around v, as fans.
  struct Link {
    std::vector<std::uint32_t> link, parent;
    std::uint32_t local(std::uint32_t w) const {
      return static_cast<std::uint32_t>(std::lower_bound(link.begin(), link.end(), w) - link.begin());
    }
    std::uint32_t root(std::uint32_t x) {
      while (parent[x] != x) x = parent[x] = parent[parent[x]];
      return x;
    }
  };
  auto far_corners = [&](std::uint32_t t, std::size_t v) {
    const Triangle& tr = tris[t];
    int c = tr[0] == v ? 0 : tr[1] == v ? 1 : 2;
    return std::pair{tr[(c + 1) % 3], tr[(c + 2) % 3]};
  };
  Link l;
  std::vector<std::uint32_t> comps;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> fans;  // (component, fan root)
  for (const auto& ch : vcs)
    for (std::uint32_t v : ch.pinched) {
      if (r.nonmanifold_vertices++ == 0) first_fan = v;
      if (r.components > 1) {
        comps.clear();
        for (std::uint32_t i = start[v]; i < start[v + 1]; ++i) comps.push_back(comp[incident[i]]);
        std::sort(comps.begin(), comps.end());
        comps.erase(std::unique(comps.begin(), comps.end()), comps.end());
        for (auto c : comps) ++work[c].vertices;
      }
      l.link.clear();
      for (std::uint32_t i = start[v]; i < start[v + 1]; ++i) {
        auto [a, b] = far_corners(incident[i], v);
        l.link.push_back(a);
        l.link.push_back(b);
      }
      std::sort(l.link.begin(), l.link.end());
      l.link.erase(std::unique(l.link.begin(), l.link.end()), l.link.end());
      l.parent.resize(l.link.size());
      std::iota(l.parent.begin(), l.parent.end(), 0u);
      for (std::uint32_t i = start[v]; i < start[v + 1]; ++i) {
        auto [a, b] = far_corners(incident[i], v);
        std::uint32_t ra = l.root(l.local(a)), rb = l.root(l.local(b));
        if (ra != rb) l.parent[ra] = rb;
      }
      // Fans of one component meeting here pinch it; fans of different ones only touch.
      fans.clear();
      for (std::uint32_t i = start[v]; i < start[v + 1]; ++i)
        fans.push_back({comp_of(incident[i]), l.root(l.local(far_corners(incident[i], v).first))});
      std::sort(fans.begin(), fans.end());
      fans.erase(std::unique(fans.begin(), fans.end()), fans.end());
      for (std::size_t i = 1; i < fans.size(); ++i)
        if (fans[i].first == fans[i - 1].first) work[fans[i].first].nonmanifold = true;
    }
}

void MeshCheck::check_orientability() {
  // Orientability: propagate a flip bit across manifold edges. With no
  // misoriented edge, flipping nothing is consistent: no search.
  if (r.misoriented_edges > 0) {
    // The other triangle of edge k of t when the edge is in exactly two, and
    // whether it runs the edge the same way. From the shorter of the two
    // ends' lists: at a fan's apex (a cap of 70,000 triangles) every edge has
    // an end of a few, and the apex's own list made the walk quadratic.
    auto across = [&](std::uint32_t t, int k) {
      const std::uint32_t a = tris[t][k], b = tris[t][(k + 1) % 3];
      const std::uint32_t x = start[a + 1] - start[a] <= start[b + 1] - start[b] ? a : b;
      std::uint32_t other = kNone, n = 0;
      bool same = false;
      for (std::uint32_t i = start[x]; i < start[x + 1]; ++i) {
        const std::uint32_t o = incident[i];
        const Triangle& tr = tris[o];
        const int c = tr[0] == a ? 0 : tr[1] == a ? 1 : tr[2] == a ? 2 : -1;
        if (o == t || c < 0 || (tr[(c + 1) % 3] != b && tr[(c + 2) % 3] != b)) continue;
        ++n;
        other = o;
        same = tr[(c + 1) % 3] == b;
      }
      return std::pair{n == 1 ? other : kNone, same};
    };
    std::vector<std::int8_t> flip(nt, -1);
    std::vector<std::uint32_t> queue;
    for (std::size_t s = 0; s < nt; ++s) {
      if (kind[s] != TriKind::Proper || flip[s] >= 0) continue;
      flip[s] = 0;
      queue.assign(1, static_cast<std::uint32_t>(s));
      while (!queue.empty()) {
        std::uint32_t t = queue.back();
        queue.pop_back();
        for (int k = 0; k < 3; ++k) {
          auto [u, same] = across(t, k);
          if (u == kNone) continue;
          auto want = static_cast<std::int8_t>(flip[t] ^ same);
          if (flip[u] < 0) {
            flip[u] = want;
            queue.push_back(u);
          } else if (flip[u] != want) {
            work[comp_of(t)].nonorientable = true;
          }
        }
      }
    }
  }
}

void MeshCheck::euler_and_genus() {
  // Euler characteristic and genus. A component's edges from its uses: 3 per
  // triangle, one per boundary edge, two per other manifold edge.
  r.euler = static_cast<long>(r.vertices) - static_cast<long>(r.edges) + static_cast<long>(proper);
  bool all_genus = !work.empty();
  long genus_sum = 0;
  for (std::size_t c = 0; c < work.size(); ++c) {
    ComponentStats& cs = r.component_stats[c];
    const ComponentWork& w = work[c];
    const std::size_t edges = w.boundary_edges + w.nonmanifold_edges +
                              (3 * cs.triangles - w.boundary_edges - w.nonmanifold_uses) / 2;
    cs.euler = static_cast<long>(w.vertices) - static_cast<long>(edges) + static_cast<long>(cs.triangles);
    if (w.boundary_edges == 0 && !w.nonmanifold && !w.nonorientable && cs.euler % 2 == 0 && cs.euler <= 2)
      cs.genus = (2 - cs.euler) / 2;
    if (cs.genus < 0) all_genus = false;
    else genus_sum += cs.genus;
  }
  r.genus = all_genus ? genus_sum : -1;
}

void MeshCheck::sum_by_component_and_tube() {
  // The other sums, each family in triangle order. With one component its
  // sums are the totals; with every summed triangle in one tube, so are that tube's.
  std::vector<Sum> tube_area, tube_det;
  std::uint32_t one_tube = kNone;  // kNone: no summed triangle; kMixed: several tubes
  std::size_t summed = 0;
  for (std::size_t c = 0; c < chunks; ++c) {
    summed += chunk_summed[c];
    if (chunk_tube[c] != kNone) one_tube = one_tube == kNone || one_tube == chunk_tube[c] ? chunk_tube[c] : kMixed;
  }
  if (with_tubes) {
    r.tubes.resize(mesh.tube_names.size() + 1);
    for (std::size_t i = 0; i < mesh.tube_names.size(); ++i) r.tubes[i].name = mesh.tube_names[i];
    r.tubes.back().name = "(no tube)";
    tube_area.resize(r.tubes.size());
    tube_det.resize(r.tubes.size());
  }
  const bool per_component = r.components > 1;
  // With each component in one tube and each tube one component's (a tree's
  // branches, a bundle's tubes), a tube's sums are its component's: the same
  // triangles in the same order. A pass without measures tells.
  std::vector<std::uint32_t> comp_of_tube;
  std::vector<std::size_t> tube_triangles;
  bool tubes_are_components = false;
  if (per_component && with_tubes && one_tube == kMixed) {
    std::vector<std::uint32_t> tube_of_comp(r.components, kNone);
    comp_of_tube.assign(r.tubes.size(), kNone);
    tube_triangles.assign(r.tubes.size(), 0);
    tubes_are_components = true;
    for (std::size_t t = 0; t < nt && tubes_are_components; ++t) {
      if (role[t] == kSkip) continue;
      const std::uint32_t c = comp[t], tube = tube_of(t);
      if (tube_of_comp[c] == kNone) tube_of_comp[c] = tube;
      if (comp_of_tube[tube] == kNone) comp_of_tube[tube] = c;
      tubes_are_components = tube_of_comp[c] == tube && comp_of_tube[tube] == c;
      ++tube_triangles[tube];
    }
  }
  const bool per_tube = with_tubes && one_tube == kMixed && !tubes_are_components;
  // Each triangle's measure computed once for the families asked for.
  auto sum_families = [&](bool by_component, bool by_tube) {
    for (std::size_t t = 0; t < nt; ++t) {
      if (role[t] == kSkip) continue;
      const detail::TrianglePoints p{pos[tris[t][0]], pos[tris[t][1]], pos[tris[t][2]]};
      const Measure m = measure(p, cross(p[1] - p[0], p[2] - p[0]), ref);
      if (by_component) {
        work[comp[t]].area.add(m.area);
        work[comp[t]].det.add(m.det);
      }
      if (by_tube) {
        const std::uint32_t tube = tube_of(t);
        ++r.tubes[tube].triangles;
        tube_area[tube].add(m.area);
        tube_det[tube].add(m.det);
      }
    }
  };
  // Both families on one thread share the measures; on two, each family
  // recomputes them, in parallel (192M instructions against 127M on the tree).
  const unsigned family_threads = nt < 16384 || !per_component || !per_tube
                                      ? 1u
                                      : std::min(2u, resolve_threads(threads));
  if (family_threads > 1)
    parallel_for(2, family_threads, [&](std::size_t family) { sum_families(family == 0, family == 1); });
  else if (per_component || per_tube)  // else the totals are every family's sums (below)
    sum_families(per_component, per_tube);
  if (r.components == 1) {
    work[0].area = total_area;
    work[0].det = total_det;
  }
  if (tubes_are_components)
    for (std::size_t i = 0; i < comp_of_tube.size(); ++i)
      if (comp_of_tube[i] != kNone) {
        r.tubes[i].triangles = tube_triangles[i];
        tube_area[i] = work[comp_of_tube[i]].area;
        tube_det[i] = work[comp_of_tube[i]].det;
      }
  if (with_tubes && one_tube != kMixed && one_tube != kNone) {
    r.tubes[one_tube].triangles = summed;
    tube_area[one_tube] = total_area;
    tube_det[one_tube] = total_det;
  }
  r.area = total_area.value();
  r.volume = total_det.value() / 6;
  for (std::size_t c = 0; c < work.size(); ++c) {
    r.component_stats[c].area = work[c].area.value();
    r.component_stats[c].volume = work[c].det.value() / 6;
  }
  if (with_tubes) {
    for (std::size_t i = 0; i < r.tubes.size(); ++i) {
      r.tubes[i].area = tube_area[i].value();
      r.tubes[i].volume = tube_det[i].value() / 6;
    }
    if (r.tubes.back().triangles == 0) r.tubes.pop_back();
  }
}

void MeshCheck::release_topology() {
  kind = {}, parent = {}, start = {}, incident = {}, first_incident = {}, comp = {};
  std::vector<TriangleChunk>().swap(tc);
  std::vector<VertexChunk>().swap(vcs);
  // Kept, not given back: the layered proof's arrays, smaller, reuse these
  // pages (given back, the bundle faulted 47 MB in afresh for them, with the
  // same peak). The pair search's, as large, trims first (below).
}

void MeshCheck::find_self_intersections() {
  // Self-intersections. A clean layered mesh (what contour stacks make) is
  // usually settled by the linear proof; anything it cannot prove goes to
  // the exact pair search.
  const bool clean = r.invalid_triangles == 0 && r.nonfinite_vertices == 0 && r.boundary_edges == 0 &&
                     r.nonmanifold_edges == 0 && r.nonmanifold_vertices == 0 && r.misoriented_edges == 0 &&
                     r.degenerate_triangles == 0;
  if (!options.check_self_intersections) return;
  if (options.layered_proof && clean) {
    const LayeredProof proof = layered_proof(mesh, options.threads);
    if (!proof.everything_open && proof.open.empty()) {
      r.self_intersections_checked = true;
      r.self_intersections_proven_layered = true;
      return;
    }
    // Every improper pair has both triangles open: search those alone, on
    // the pages the proof's arrays held (freed, many on worker threads).
    if (!proof.everything_open) {
      give_back_freed_memory();
      return search_pairs(&proof.open);
    }
  }
  // The search's arrays are as large as the topology's: glibc would map most
  // of them afresh rather than reuse the freed ones (its threshold for
  // mapping large blocks rises with the first one freed), so the two would
  // add up at the peak unless those go back first.
  give_back_freed_memory();
  search_pairs();
}

// A bounding-volume hierarchy over the testable triangles (of `only`, when
// given: ascending indices), exact tests of its overlapping pairs.
void MeshCheck::search_pairs(const std::vector<std::uint32_t>* only) {
  r.self_intersections_checked = true;
  Array<Box> boxes;
  Array<std::uint32_t> items;
  if (only) {
    std::size_t n = 0;
    for (std::uint32_t t : *only) n += role[t] == kTestable;
    boxes = Array<Box>(n);
    items = Array<std::uint32_t>(n);
    std::size_t i = 0;
    for (std::uint32_t t : *only)
      if (role[t] == kTestable) items[i++] = t;
    for_chunks(n, options.threads, [&](std::size_t, std::size_t begin, std::size_t end) {
      for (std::size_t k = begin; k < end; ++k) {
        const Triangle& tr = tris[items[k]];
        boxes[k] = box_of({pos[tr[0]], pos[tr[1]], pos[tr[2]]});
      }
    });
  } else {
    std::vector<std::size_t> chunk_offset(chunks + 1, 0);
    for (std::size_t c = 0; c < chunks; ++c) chunk_offset[c + 1] = chunk_offset[c] + chunk_testable[c];
    boxes = Array<Box>(chunk_offset[chunks]);
    items = Array<std::uint32_t>(chunk_offset[chunks]);
    for_chunks(nt, options.threads, [&](std::size_t c, std::size_t begin, std::size_t end) {
      std::size_t i = chunk_offset[c];
      for (std::size_t t = begin; t < end; ++t) {
        if (role[t] != kTestable) continue;
        boxes[i] = box_of({pos[tris[t][0]], pos[tris[t][1]], pos[tris[t][2]]});
        items[i++] = static_cast<std::uint32_t>(t);
      }
    });
  }
  r.self_intersections_searched = items.size();
  Bvh bvh(boxes, items, options.threads);
  boxes = {}, items = {};  // the tree holds its own, in its order
  // The triangles in the tree's order, with their planes: a pair's data is
  // two nearby slots, not indices into the mesh.
  const auto& ids = bvh.ids();
  Array<detail::PreparedTriangle> prepared(ids.size());
  for_chunks(ids.size(), options.threads, [&](std::size_t, std::size_t begin, std::size_t end) {
    for (std::size_t s = begin; s < end; ++s) {
      const Triangle& tr = tris[ids[s]];
      prepared[s] = detail::prepare({pos[tr[0]], pos[tr[1]], pos[tr[2]]}, tr);
    }
  });
  // Each search keeps its smallest pairs; together they hold the smallest overall.
  const std::size_t keep = std::max<std::size_t>(options.pairs_kept, 1);
  const std::size_t sort_at = keep > std::numeric_limits<std::size_t>::max() / 64 ? keep : 64 * keep;  // a huge keep never sorts
  struct Search {
    const Array<detail::PreparedTriangle>* prepared;
    const Array<std::uint32_t>* ids;
    std::size_t keep, sort_at;
    std::size_t found = 0;
    std::vector<std::array<std::uint32_t, 2>> kept;
    void operator()(std::uint32_t si, std::uint32_t sj) {
      std::uint32_t i = (*ids)[si], j = (*ids)[sj];
      if (i > j) {
        std::swap(i, j);
        std::swap(si, sj);
      }
      if (!detail::triangles_intersect_improperly((*prepared)[si], (*prepared)[sj])) return;
      ++found;
      kept.push_back({i, j});
      if (kept.size() >= sort_at) {
        std::sort(kept.begin(), kept.end());
        kept.resize(keep);
      }
    }
  };
  std::vector<Search> searches(bvh.plan_searches(), Search{&prepared, &ids, keep, sort_at, 0, {}});
  bvh.for_each_overlapping_pair(searches, options.threads);
  auto& kept = r.intersecting_pairs;
  for (auto& s : searches) {
    r.self_intersections += s.found;
    kept.insert(kept.end(), s.kept.begin(), s.kept.end());
  }
  std::sort(kept.begin(), kept.end());
  if (kept.size() > keep) kept.resize(keep);
}

std::vector<std::string> MeshCheck::list_problems() const {
  const auto first_invalid = static_cast<std::uint32_t>(invalid.first);
  const auto first_unused = static_cast<std::uint32_t>(unused.first);
  const auto first_nonfinite = static_cast<std::uint32_t>(nonfinite.first);
  const auto first_added = static_cast<std::uint32_t>(added.first);
  const std::uint64_t first_boundary = boundary.first, first_nonmanifold = nonmanifold.first,
                      first_misoriented = misoriented.first;
  auto edge_name = [](std::uint64_t key) {
    return fmt::format("vertices {} and {}", key >> 32, key & 0xffffffffu);
  };
  std::vector<std::string> problems;
  if (nt == 0) problems.push_back("the mesh has no triangles");
  if (r.invalid_triangles > 0)
    problems.push_back(fmt::format("{} with vertex indices out of range (first: triangle {})",
                                   plural(r.invalid_triangles, "triangle", "triangles"), first_invalid));
  if (r.nonfinite_vertices > 0)
    problems.push_back(fmt::format("{} with non-finite coordinates (first: vertex {})",
                                   plural(r.nonfinite_vertices, "vertex", "vertices"), first_nonfinite));
  if (options.require_closed && r.boundary_edges > 0)
    problems.push_back(fmt::format("{} in {} (the surface is open; first: {})",
                                   plural(r.boundary_edges, "boundary edge", "boundary edges"),
                                   plural(r.boundary_loops, "loop", "loops"), edge_name(first_boundary)));
  if (r.nonmanifold_edges > 0)
    problems.push_back(fmt::format("{} in 3 or more triangles (first: {})",
                                   plural(r.nonmanifold_edges, "non-manifold edge", "non-manifold edges"),
                                   edge_name(first_nonmanifold)));
  if (r.nonmanifold_vertices > 0)
    problems.push_back(fmt::format(
        "{} (the triangles around each form more than one fan; first: vertex {})",
        plural(r.nonmanifold_vertices, "non-manifold vertex", "non-manifold vertices"), first_fan));
  if (r.misoriented_edges > 0)
    problems.push_back(fmt::format(
        "{} (neighbouring triangles traverse them the same way; first: {})",
        plural(r.misoriented_edges, "misoriented edge", "misoriented edges"), edge_name(first_misoriented)));
  if (r.degenerate_triangles > 0)
    problems.push_back(fmt::format("{} (first: triangle {})",
                                   plural(r.degenerate_triangles, "degenerate triangle", "degenerate triangles"),
                                   first_degenerate));
  if (r.self_intersections > 0)
    problems.push_back(fmt::format("{} (first: {} and {})",
                                   plural(r.self_intersections, "self-intersecting triangle pair",
                                          "self-intersecting triangle pairs"),
                                   r.intersecting_pairs[0][0], r.intersecting_pairs[0][1]));
  if (nt > 0 && r.boundary_edges == 0 && r.invalid_triangles == 0 && r.nonfinite_vertices == 0 &&
      !(r.volume > 0))
    problems.push_back(r.volume < 0
                           ? fmt::format("enclosed volume is negative ({:.6g}): the triangles face inward", r.volume)
                           : std::string("enclosed volume is zero"));
  if (r.unused_vertices > 0 && !options.allow_unused_vertices)
    problems.push_back(fmt::format("{} (first: vertex {})",
                                   plural(r.unused_vertices, "unused vertex", "unused vertices"), first_unused));
  if (r.added_vertices > 0 && !options.allow_added_vertices)
    problems.push_back(fmt::format("{} not from the data (first: vertex {})",
                                   plural(r.added_vertices, "added vertex", "added vertices"), first_added));
  return problems;
}

}  // namespace

MeshReport check_mesh(const Mesh& mesh, const MeshCheckOptions& options) {
  MeshReport r;
  r.triangles = mesh.triangles.size();
  MeshCheck c(mesh, options, r);
  c.classify_triangles();
  c.build_incidence_lists();
  c.walk_fans();
  c.count_boundary_loops();
  c.keep_first_incident();
  c.measure_triangles();
  c.number_components();
  c.count_component_edges_and_vertices();
  c.split_pinched_vertices();
  c.check_orientability();
  c.euler_and_genus();
  c.sum_by_component_and_tube();
  c.release_topology();
  c.find_self_intersections();
  r.problems = c.list_problems();
  return r;
}

MeshReport check_compacted_mesh(const Mesh& mesh, const MeshCheckOptions& options) {
  std::vector<std::uint8_t> used(mesh.positions.size(), 0);
  for (const auto& t : mesh.triangles)
    for (auto v : t)
      if (v < used.size()) used[v] = 1;
  std::size_t unused = 0, unused_added = 0;
  for (std::size_t v = 0; v < used.size(); ++v)
    if (!used[v]) ++unused, unused_added += v < mesh.added.size() && mesh.added[v];
  if (unused == 0) return check_mesh(mesh, options);
  std::vector<std::uint8_t>().swap(used);
  MeshCheckOptions allowing = options;
  allowing.allow_unused_vertices = true;
  MeshReport r = check_mesh(mesh, allowing);
  if (r.ok()) {
    r.unused_vertices = 0;
    r.added_vertices -= unused_added;
    return r;
  }
  return check_mesh(compact_mesh(mesh), options);
}

std::string format_report(const MeshReport& r) {
  auto num = [](double x) { return fmt::format("{:.6g}", x); };
  auto genus = [](long g) { return g < 0 ? std::string("undefined") : fmt::format("{}", g); };
  std::string s;
  s += fmt::format("mesh: {} vertices, {} triangles, {} edges\n", r.vertices, r.triangles, r.edges);
  s += fmt::format("  unused vertices {}, added vertices {}, invalid triangles {}\n", r.unused_vertices,
                   r.added_vertices, r.invalid_triangles);
  s += fmt::format("  boundary edges {} in {}\n", r.boundary_edges, plural(r.boundary_loops, "loop", "loops"));
  s += fmt::format("  non-manifold edges {}, non-manifold vertices {}, misoriented edges {}\n",
                   r.nonmanifold_edges, r.nonmanifold_vertices, r.misoriented_edges);
  s += fmt::format("  degenerate triangles {}, self-intersecting pairs {}\n", r.degenerate_triangles,
                   r.self_intersections_checked ? fmt::format("{}", r.self_intersections)
                                                : std::string("not checked"));
  s += fmt::format("topology: {}, Euler characteristic {}, genus {}\n",
                   plural(r.components, "component", "components"), r.euler, genus(r.genus));
  s += fmt::format("geometry: area {}, volume {}\n", num(r.area), num(r.volume));
  if (r.component_stats.size() > 1) {
    constexpr std::size_t kShown = 10;
    s += "components:\n";
    for (std::size_t c = 0; c < r.component_stats.size() && c < kShown; ++c) {
      const auto& cs = r.component_stats[c];
      s += fmt::format("  from triangle {}: {} triangles, area {}, volume {}, genus {}\n", cs.first_triangle,
                       cs.triangles, num(cs.area), num(cs.volume), genus(cs.genus));
    }
    if (r.component_stats.size() > kShown)
      s += fmt::format("  ... and {} more\n", r.component_stats.size() - kShown);
  }
  if (!r.tubes.empty()) {
    s += "tubes:\n";
    for (const auto& t : r.tubes)
      s += fmt::format("  {}: {} triangles, area {}, volume {}\n", t.name, t.triangles, num(t.area),
                       num(t.volume));
  }
  if (r.ok()) {
    s += "mesh check: ok\n";
  } else {
    s += "mesh check: FAILED\n";
    for (const auto& p : r.problems) s += fmt::format("  {}\n", p);
  }
  return s;
}

}  // namespace sdl
