// What a force profile costs as it grows (bench/README.md "Cost table"): the engine's
// CalcForceProfile on the paper's 22216-EK at 750 rpm, e_y = -32.4 um, 20 kHz, for
// args {duration in ms, rows, rollers per row, defects}. Defects are outer race ellipses
// 10 x 5 mm, 0.05 mm deep, spread around the race (the first at 270 deg as in the paper).
// bench/cost_table.py runs each case in a process of its own for its peak memory.
// Run: build/<dir>/bench/srblab_bench --benchmark_filter=BM_ForceProfileCost
#include <benchmark/benchmark.h>

#include <numbers>

#include "srblab/engine/force_profile.h"

namespace srblab::engine {
namespace {

constexpr double kSampleRateHz = 20000;
constexpr double kMsPerS = 1000;
// The largest sample count the API allows (api::Limits::kMaxSamples) and its defect limit
// (api::Limits::kMaxDefects); the engine itself has neither.
constexpr double kLargestSamples = 4e6;
constexpr int kLargestDefects = 16;

ForceProfileSpec CostCase(double duration_s, double sample_rate, int rows, int rollers,
                          int defects) {
  ForceProfileSpec spec;
  spec.speeds.inner = 2 * std::numbers::pi * 12.5;  // 750 rpm
  spec.displacement = {0, -32.4e-6, 0};
  spec.duration = duration_s;
  spec.sample_rate = sample_rate;
  spec.bearing.geometry.rows = rows;
  spec.bearing.geometry.rollers_per_row = rollers;
  for (int d = 0; d < defects; ++d) {
    spec.bearing.defects.push_back(
        {.location = DefectLocation::kOuterRace,
         .shape = EllipticalConcavity{.semi_axis_a = 10e-3, .semi_axis_b = 5e-3, .depth = 0.05e-3},
         .position_angle = 1.5 * std::numbers::pi + 2 * std::numbers::pi * d / defects});
  }
  return spec;
}

void BM_ForceProfileCost(benchmark::State& state) {
  const double duration_s = static_cast<double>(state.range(0)) / kMsPerS;
  const ForceProfileSpec spec =
      CostCase(duration_s, kSampleRateHz, static_cast<int>(state.range(1)),
               static_cast<int>(state.range(2)), static_cast<int>(state.range(3)));
  for (auto _ : state) benchmark::DoNotOptimize(CalcForceProfile(spec));
  const double samples = duration_s * kSampleRateHz;
  state.counters["samples"] = samples;
  state.counters["ns_per_roller_sample"] = benchmark::Counter(
      samples * static_cast<double>(state.range(1) * state.range(2)) * 1e-9,
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_ForceProfileCost)
    ->ArgNames({"ms", "rows", "rollers", "defects"})
    // duration at 2 x 21 rollers, one defect
    ->Args({100, 2, 21, 1})
    ->Args({1000, 2, 21, 1})
    ->Args({10000, 2, 21, 1})
    ->Args({60000, 2, 21, 1})
    // rows x rollers, 1 s, one defect
    ->Args({1000, 1, 21, 1})
    ->Args({1000, 2, 10, 1})
    ->Args({1000, 2, 15, 1})
    // defects, 1 s, 2 x 21
    ->Args({1000, 2, 21, 0})
    ->Args({1000, 2, 21, 4})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The largest profile the API accepts: 4e6 samples (60 s at 66 667 Hz) with 16 defects.
void BM_ForceProfileLargestAllowed(benchmark::State& state) {
  const double duration_s = 60;
  const ForceProfileSpec spec =
      CostCase(duration_s, kLargestSamples / duration_s, 2, 21, kLargestDefects);
  for (auto _ : state) benchmark::DoNotOptimize(CalcForceProfile(spec));
  state.counters["samples"] = kLargestSamples;
}
BENCHMARK(BM_ForceProfileLargestAllowed)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

}  // namespace
}  // namespace srblab::engine
