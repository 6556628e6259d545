// Tiling of one pair of wavy contours (a section pair of a realistic tube:
// similar lobed outlines, slightly turned and deformed, unevenly sampled,
// spacing small against size). The project target is 2000 x 400-point
// sections in 1 s on 2 cores with Exact: well under 1 ms per 400 x 400 pair.
//
// BM_Dissimilar*: pairs whose shape changes a lot between sections (issue
// 13), at the spacing of a CT body outline (2.5 mm against a 150 mm radius):
// a circle against a five-lobed star, an ellipse against itself turned by
// 90 degrees, a circle that grows a bump (an arm or breast joining), and a
// circle of 300 points against a seven-lobed star of 800. Arguments: the
// case, then the number of points.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

#include "runtime/tiling/tiling.hpp"

namespace {

std::vector<sdl::Vec3> wavy(int n, double z, double turn, double wobble) {
  std::vector<sdl::Vec3> ring;
  ring.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double s = 2 * std::numbers::pi * i / n;
    const double t = s + 0.15 * std::sin(3 * s + wobble);  // uneven sampling
    const double r = 1 + 0.25 * std::sin(5 * t + turn) + 0.08 * std::sin(13 * t + 2 * wobble);
    ring.push_back({r * std::cos(t + turn), 0.8 * r * std::sin(t + turn), z});
  }
  return ring;
}

void run(benchmark::State& state, sdl::TilingSearch search, sdl::TilingMetric metric,
         sdl::TilingPlan plan = sdl::TilingPlan::Pruned) {
  const int m = static_cast<int>(state.range(0)), n = static_cast<int>(state.range(1));
  const auto P = wavy(m, 0.0, 0.0, 0.0);
  const auto Q = wavy(n, 0.05, 0.04, 0.3);
  sdl::TilingOptions options{metric, search, true};
  options.plan = plan;
  for (auto _ : state) {
    auto t = sdl::tile_contours(P, Q, options);
    benchmark::DoNotOptimize(t.cost);
    benchmark::DoNotOptimize(t.triangles.data());
  }
  state.SetItemsProcessed(state.iterations() * m * n);  // grid cells per second
}

void BM_Exact(benchmark::State& s) { run(s, sdl::TilingSearch::Exact, sdl::TilingMetric::Area); }
void BM_FixedStart(benchmark::State& s) { run(s, sdl::TilingSearch::FixedStart, sdl::TilingMetric::Area); }
// The tabulated searches (what Pruned replaced for Area; the other metrics' only ones).
void BM_ExactTables(benchmark::State& s) {
  run(s, sdl::TilingSearch::Exact, sdl::TilingMetric::Area, sdl::TilingPlan::Tables);
}
void BM_FixedStartTables(benchmark::State& s) {
  run(s, sdl::TilingSearch::FixedStart, sdl::TilingMetric::Area, sdl::TilingPlan::Tables);
}
void BM_ExactSpan(benchmark::State& s) { run(s, sdl::TilingSearch::Exact, sdl::TilingMetric::SpanLength); }
void BM_ExactVolume(benchmark::State& s) { run(s, sdl::TilingSearch::Exact, sdl::TilingMetric::Volume); }

// The dissimilar pairs (see the header); `n` points on each side, except
// case 3 (n / 2 against 4n / 3).
std::pair<std::vector<sdl::Vec3>, std::vector<sdl::Vec3>> dissimilar(int which, int n) {
  auto ring = [](int count, double z, auto radius, double sx, double sy, double rot) {
    std::vector<sdl::Vec3> out;
    for (int i = 0; i < count; ++i) {
      const double t = 2 * std::numbers::pi * i / count, r = radius(t);
      const double x = sx * r * std::cos(t), y = sy * r * std::sin(t);
      out.push_back({x * std::cos(rot) - y * std::sin(rot), x * std::sin(rot) + y * std::cos(rot), z});
    }
    return out;
  };
  const double R = 150, gap = 2.5;
  auto round = [](double) { return 1.0; };
  switch (which) {
    case 0: return {ring(n, 0, round, R, R, 0), ring(n, gap, [](double t) { return 1 + 0.3 * std::sin(5 * t); }, R, R, 0)};
    case 1: return {ring(n, 0, round, R, R / 2, 0), ring(n, gap, round, R, R / 2, std::numbers::pi / 2)};
    case 2: {
      auto bump = [](double t) { return 1 + 0.5 * std::exp(-20 * (t - 1) * (t - 1)); };
      return {ring(n, 0, round, R, R, 0), ring(n, gap, bump, R, R, 0)};
    }
    default: {
      auto star = [](double t) { return 1 + 0.2 * std::sin(7 * t); };
      return {ring(n / 2, 0, round, R, R, 0), ring(4 * n / 3, gap, star, R, R, 0)};
    }
  }
}

void run_dissimilar(benchmark::State& state, sdl::TilingSearch search, sdl::TilingPlan plan) {
  const auto [P, Q] = dissimilar(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  sdl::TilingOptions options{sdl::TilingMetric::Area, search, true};
  options.plan = plan;
  bool tabulated = false;
  for (auto _ : state) {
    auto t = sdl::tile_contours(P, Q, options);
    tabulated = t.tabulated;
    benchmark::DoNotOptimize(t.cost);
    benchmark::DoNotOptimize(t.triangles.data());
  }
  state.counters["tabulated"] = tabulated;  // 1: the pruned search handed the pair to the tables
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(P.size() * Q.size()));
}

void BM_DissimilarExact(benchmark::State& s) { run_dissimilar(s, sdl::TilingSearch::Exact, sdl::TilingPlan::Pruned); }
void BM_DissimilarFixedStart(benchmark::State& s) {
  run_dissimilar(s, sdl::TilingSearch::FixedStart, sdl::TilingPlan::Pruned);
}
void BM_DissimilarExactTables(benchmark::State& s) {
  run_dissimilar(s, sdl::TilingSearch::Exact, sdl::TilingPlan::Tables);
}

void dissimilar_sizes(benchmark::internal::Benchmark* b) {
  for (int which = 0; which < 4; ++which) b->Args({which, 600});
  b->Unit(benchmark::kMicrosecond);
}

void sizes(benchmark::internal::Benchmark* b) {
  b->Args({100, 100})->Args({400, 400})->Args({1000, 1000})->Args({400, 1000})->Unit(benchmark::kMicrosecond);
}

}  // namespace

BENCHMARK(BM_Exact)->Apply(sizes);
BENCHMARK(BM_FixedStart)->Apply(sizes);
BENCHMARK(BM_ExactTables)->Apply(sizes);
BENCHMARK(BM_FixedStartTables)->Apply(sizes);
BENCHMARK(BM_ExactSpan)->Args({400, 400})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ExactVolume)->Args({400, 400})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DissimilarExact)->Apply(dissimilar_sizes);
BENCHMARK(BM_DissimilarFixedStart)->Apply(dissimilar_sizes);
BENCHMARK(BM_DissimilarExactTables)->Apply(dissimilar_sizes);
