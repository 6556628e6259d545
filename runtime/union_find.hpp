// Disjoint sets over 0..n-1 with path halving; find and unite are
// amortised nearly O(1). The smaller index becomes the root, so a set's root
// is its first member.
#pragma once
#include <cstdint>
#include <numeric>
#include <vector>

namespace sdl {

struct UnionFind {
  std::vector<std::uint32_t> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  std::uint32_t find(std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a < b) parent[b] = a;
    else if (b < a) parent[a] = b;
  }
};

}  // namespace sdl
