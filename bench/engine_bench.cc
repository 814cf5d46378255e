// Engine benchmarks: force profiles with defects and their spectra (docs/DESIGN.md targets:
// 1 s at 20 kHz with 2 × 21 rollers and one defect ≤ 5 ms on one core; its spectrum ≤ 2 ms).
// Run: build/<dir>/bench/srblab_bench --benchmark_filter='ForceProfile|Spectrum|Envelope'
#include <benchmark/benchmark.h>

#include <numbers>
#include <vector>

#include "srblab/engine/bearing_force.h"
#include "srblab/engine/force_profile.h"
#include "srblab/engine/kinematics.h"
#include "srblab/engine/spectrum.h"

namespace srblab::engine {
namespace {

// The paper's case: 22216-EK at 750 rpm, inner ring 32.4 µm down, 1 s at 20 kHz.
ForceProfileSpec PapersCase() {
  ForceProfileSpec spec;
  spec.speeds.inner = 2 * std::numbers::pi * 12.5;  // 750 rpm, in rad/s
  spec.displacement = {0, -32.4e-6, 0};
  spec.duration = 1.0;
  spec.sample_rate = 20000;
  return spec;
}

// Outer race ellipse a = 10 mm, b = 5 mm, depth 0.05 mm, row 1, at 270° (the paper's 10×5 mm).
ForceProfileSpec PapersOuterDefectCase() {
  ForceProfileSpec spec = PapersCase();
  spec.bearing.defects = {
      {.location = DefectLocation::kOuterRace,
       .shape = EllipticalConcavity{.semi_axis_a = 10e-3, .semi_axis_b = 5e-3, .depth = 0.05e-3},
       .position_angle = 1.5 * std::numbers::pi}};
  return spec;
}

void BM_ForceProfileHealthy(benchmark::State& state) {
  const ForceProfileSpec spec = PapersCase();
  for (auto _ : state) benchmark::DoNotOptimize(CalcForceProfile(spec));
  state.SetItemsProcessed(state.iterations() * 20000);
}
BENCHMARK(BM_ForceProfileHealthy)->Unit(benchmark::kMillisecond);

void BM_ForceProfileOuterDefect(benchmark::State& state) {
  const ForceProfileSpec spec = PapersOuterDefectCase();
  for (auto _ : state) benchmark::DoNotOptimize(CalcForceProfile(spec));
  state.SetItemsProcessed(state.iterations() * 20000);
}
BENCHMARK(BM_ForceProfileOuterDefect)->Unit(benchmark::kMillisecond);

void BM_ForceProfileOuterDefectWithRollerLoads(benchmark::State& state) {
  ForceProfileSpec spec = PapersOuterDefectCase();
  spec.keep_roller_loads = true;
  for (auto _ : state) benchmark::DoNotOptimize(CalcForceProfile(spec));
}
BENCHMARK(BM_ForceProfileOuterDefectWithRollerLoads)->Unit(benchmark::kMillisecond);

// The same with speed effects (docs/MODEL.md §11): a Newton solve per roller and sample, for the
// shared line of centres (arg 0) and separate contact angles (arg 1).
void BM_ForceProfileOuterDefectCentrifugal(benchmark::State& state) {
  ForceProfileSpec spec = PapersOuterDefectCase();
  spec.bearing.speed_effects = {.centrifugal = true,
                                .separate_contact_angles = state.range(0) == 1};
  for (auto _ : state) benchmark::DoNotOptimize(CalcForceProfile(spec));
  state.SetItemsProcessed(state.iterations() * 20000);
}
BENCHMARK(BM_ForceProfileOuterDefectCentrifugal)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// A defect on roller 16 of row 1 (docs/MODEL.md §5): found from the spin angle per sample.
void BM_ForceProfileRollerDefect(benchmark::State& state) {
  ForceProfileSpec spec = PapersCase();
  spec.bearing.defects = {{.location = DefectLocation::kRollingElement,
                           .shape = EllipticalConcavity{},
                           .rows = DefectRows::kRow1,
                           .position_angle = 0,
                           .roller = 16}};
  for (auto _ : state) benchmark::DoNotOptimize(CalcForceProfile(spec));
  state.SetItemsProcessed(state.iterations() * 20000);
}
BENCHMARK(BM_ForceProfileRollerDefect)->Unit(benchmark::kMillisecond);

void BM_SpectrumRect20k(benchmark::State& state) {
  const ForceProfile profile = CalcForceProfile(PapersOuterDefectCase());
  const std::vector<double> fy(profile.fy.begin(), profile.fy.end());
  CalcAmplitudeSpectrum(fy, profile.sample_rate);  // the plan is made once per size, not timed
  for (auto _ : state) {
    benchmark::DoNotOptimize(CalcAmplitudeSpectrum(fy, profile.sample_rate, Window::kRectangular));
  }
}
BENCHMARK(BM_SpectrumRect20k)->Unit(benchmark::kMillisecond);

void BM_EnvelopeSpectrum20k(benchmark::State& state) {
  const ForceProfile profile = CalcForceProfile(PapersOuterDefectCase());
  const std::vector<double> fy(profile.fy.begin(), profile.fy.end());
  CalcEnvelopeSpectrum(fy, profile.sample_rate, 500, 5000);
  for (auto _ : state) {
    benchmark::DoNotOptimize(CalcEnvelopeSpectrum(fy, profile.sample_rate, 500, 5000));
  }
}
BENCHMARK(BM_EnvelopeSpectrum20k)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace srblab::engine

namespace srblab::engine {
namespace {

// The force kernel alone over the 20 000 instants of 1 s at 750 rpm, the outer defect case:
// the one-pose CalcForce with its scalar roller loop (arg 0, the oracle, what CalcForceProfile
// called before) against CalcForceBlock's SIMD lanes (arg 1). One process for both, so that a
// loaded machine slows both alike.
void BM_ForceKernelOuterDefect(benchmark::State& state) {
  const ForceProfileSpec spec = PapersOuterDefectCase();
  const BearingForceModel model(spec.bearing, spec.speeds);
  const double cage_speed = CalcCageSpeed(spec.bearing.geometry, spec.speeds);
  constexpr int kSamples = 20000, kBlock = BearingForceModel::kForceBlock;
  std::vector<BearingPose> poses(kSamples);
  for (int i = 0; i < kSamples; ++i) {
    const double t = i / spec.sample_rate;
    poses[i] = {.cage_angle = cage_speed * t, .inner_ring_angle = spec.speeds.inner * t};
  }
  std::vector<double> fx(kSamples), fy(kSamples), fz(kSamples);
  for (auto _ : state) {
    if (state.range(0) == 0) {
      for (int i = 0; i < kSamples; ++i) {
        const Eigen::Vector3d f = model.CalcForce(spec.displacement, poses[i]);
        fx[i] = f.x();
        fy[i] = f.y();
        fz[i] = f.z();
      }
    } else {
      for (int i = 0; i < kSamples; i += kBlock) {
        model.CalcForceBlock(spec.displacement, &poses[i], kBlock, &fx[i], &fy[i], &fz[i]);
      }
    }
    benchmark::DoNotOptimize(fy.data());
  }
}
BENCHMARK(BM_ForceKernelOuterDefect)
    ->ArgName("block")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace srblab::engine
