// Tiling of one pair of wavy contours (a section pair of a realistic tube:
// similar lobed outlines, slightly turned and deformed, unevenly sampled,
// spacing small against size). The project target is 2000 x 400-point
// sections in 1 s on 2 cores with Exact: well under 1 ms per 400 x 400 pair.
//
// BM_Dissimilar*: pairs whose shape changes a lot between sections
// (bench/dissimilar_pairs.hpp). Arguments: the case, then the number of points.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "bench/dissimilar_pairs.hpp"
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

void run_dissimilar(benchmark::State& state, sdl::TilingSearch search, sdl::TilingPlan plan) {
  const auto [P, Q] = sdl::bench::dissimilar_pair(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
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
  for (int which = 0; which < sdl::bench::kDissimilarPairs; ++which) b->Args({which, 600});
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
