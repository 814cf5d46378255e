#include "srblab/engine/sweep.h"

#include <gtest/gtest.h>

#include <atomic>
#include <functional>
#include <mutex>
#include <numbers>
#include <stdexcept>
#include <thread>
#include <variant>
#include <vector>

namespace srblab::engine {
namespace {

using std::numbers::pi;

// The paper's case with its outer race defect (a = 10 mm, b = 5 mm, 0.05 mm deep, row 1, 270°).
ForceProfileSpec PapersOuterDefectCase() {
  ForceProfileSpec spec;
  spec.speeds.inner = 2 * pi * 12.5;  // 750 rpm
  spec.displacement = {0, -32.4e-6, 0};
  spec.bearing.defects = {
      {.location = DefectLocation::kOuterRace,
       .shape = EllipticalConcavity{.semi_axis_a = 10e-3, .semi_axis_b = 5e-3, .depth = 0.05e-3},
       .position_angle = 1.5 * pi}};
  return spec;
}

// Deeper and longer defects keep each passing roller unloaded for longer (the chord
// w = 2a sqrt(1 − (1 − D/b)²) grows: 2.82, 3.98, 4.86 mm for 0.05, 0.10, 0.15 mm), so the BPFO
// line must grow strictly (the paper's figs. 8 and 9).
TEST(Sweep, BpfoAmplitudeGrowsStrictlyWithDefectDepth) {
  const std::vector<ForceProfileSpec> cases = MakeSweepCases(
      PapersOuterDefectCase(), SweepParameter::kDefectDepth, {0.05e-3, 0.10e-3, 0.15e-3});
  ASSERT_EQ(cases.size(), 3u);
  EXPECT_EQ(DepthOf(cases[1].bearing.defects[0].shape), 0.10e-3);
  const SweepResult r = RunSweep(cases);
  ASSERT_EQ(r.cases.size(), 3u);
  EXPECT_FALSE(r.cancelled);
  EXPECT_LT(r.cases[0].bpfo_amplitude, r.cases[1].bpfo_amplitude);
  EXPECT_LT(r.cases[1].bpfo_amplitude, r.cases[2].bpfo_amplitude);
  for (const SweepCaseResult& c : r.cases) {
    ASSERT_FALSE(c.peaks.empty());
    EXPECT_EQ(c.peaks[0].label, "BPFO");
  }
}

// 10×5, 20×10, 30×15 mm (semi-axes a×b) at 0.05 mm: chords 2.82, 4.00, 4.90 mm.
TEST(Sweep, BpfoAmplitudeGrowsStrictlyWithDefectSize) {
  const std::vector<ForceProfileSpec> cases =
      MakeSweepCases(PapersOuterDefectCase(), SweepParameter::kDefectSize, {10e-3, 20e-3, 30e-3});
  const auto& largest = std::get<EllipticalConcavity>(cases[2].bearing.defects[0].shape);
  EXPECT_DOUBLE_EQ(largest.semi_axis_a, 30e-3);
  EXPECT_DOUBLE_EQ(largest.semi_axis_b, 15e-3);
  const SweepResult r = RunSweep(cases);
  ASSERT_EQ(r.cases.size(), 3u);
  EXPECT_LT(r.cases[0].bpfo_amplitude, r.cases[1].bpfo_amplitude);
  EXPECT_LT(r.cases[1].bpfo_amplitude, r.cases[2].bpfo_amplitude);
}

TEST(Sweep, CasesChangeOnlyTheirParameter) {
  ForceProfileSpec base = PapersOuterDefectCase();
  base.load = Eigen::Vector3d(0, -3000, -4000);
  const auto load = MakeSweepCases(base, SweepParameter::kLoad, {1000, 10000});
  EXPECT_TRUE(load[1].load->isApprox(Eigen::Vector3d(0, -6000, -8000)));
  const auto speed = MakeSweepCases(base, SweepParameter::kSpeed, {100.0});
  EXPECT_EQ(speed[0].speeds.inner, 100.0);
  EXPECT_EQ(DepthOf(speed[0].bearing.defects[0].shape), DepthOf(base.bearing.defects[0].shape));
  const auto clearance = MakeSweepCases(base, SweepParameter::kClearance, {20e-6});
  EXPECT_EQ(clearance[0].bearing.geometry.diametral_clearance, 20e-6);
  const auto a = MakeSweepCases(base, SweepParameter::kDefectSemiAxisA, {12e-3});
  const auto& ellipse = std::get<EllipticalConcavity>(a[0].bearing.defects[0].shape);
  EXPECT_EQ(ellipse.semi_axis_a, 12e-3);
  EXPECT_EQ(ellipse.semi_axis_b, 5e-3);
}

TEST(Sweep, RefusesParametersTheBaseCannotTake) {
  const ForceProfileSpec base = PapersOuterDefectCase();
  EXPECT_THROW(MakeSweepCases(base, SweepParameter::kDefectDepth, {1e-4}, 1),
               std::invalid_argument);
  EXPECT_THROW(MakeSweepCases(base, SweepParameter::kDefectLength, {1e-3}), std::invalid_argument);
  EXPECT_THROW(MakeSweepCases(base, SweepParameter::kLoad, {1e3}), std::invalid_argument);
  EXPECT_THROW(MakeSweepCases(base, SweepParameter::kSpeed, {NAN}), std::invalid_argument);
  // Values are checked when the case runs, naming the case.
  const auto cases = MakeSweepCases(base, SweepParameter::kDefectDepth, {0.05e-3, 6e-3});
  try {
    RunSweep(cases);
    ADD_FAILURE() << "ran a defect deeper than its ellipse";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("cases[1]"), std::string::npos) << error.what();
  }
}

TEST(Sweep, ReportsProgressAndCanBeCancelled) {
  ForceProfileSpec base = PapersOuterDefectCase();
  base.duration = 0.5;
  const auto cases = MakeSweepCases(base, SweepParameter::kDefectDepth, {0.05e-3, 0.1e-3, 0.15e-3});
  double last = 0;
  const SweepResult r = RunSweep(cases, {}, [&](double fraction) {
    EXPECT_GE(fraction, last);
    last = fraction;
    return fraction < 0.5;
  });
  EXPECT_TRUE(r.cancelled);
  EXPECT_EQ(r.cases.size(), 1u);
}

// A ParallelFor on `threads` threads of its own, each taking the next index (the contract of
// SweepOptions::parallel, without the server's pool).
ParallelFor OnThreads(int threads) {
  return [threads](std::size_t n, const std::function<void(std::size_t)>& body) {
    std::atomic<std::size_t> next = 0;
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t) {
      pool.emplace_back([&] {
        for (std::size_t i = next++; i < n; i = next++) body(i);
      });
    }
    for (std::thread& t : pool) t.join();
  };
}

SweepOptions Parallel(int threads) {
  SweepOptions options;
  options.parallel = OnThreads(threads);
  return options;
}

std::vector<ForceProfileSpec> SevenDepths() {
  ForceProfileSpec base = PapersOuterDefectCase();
  base.duration = 0.2;
  return MakeSweepCases(base, SweepParameter::kDefectDepth,
                        {0.02e-3, 0.04e-3, 0.06e-3, 0.08e-3, 0.10e-3, 0.12e-3, 0.14e-3});
}

// The cases are independent computations: run at the same time they give the serial result
// bit for bit, in the order of the input.
TEST(Sweep, CasesRunInParallelGiveTheSerialResultExactly) {
  const auto cases = SevenDepths();
  const SweepResult serial = RunSweep(cases);
  const SweepResult parallel = RunSweep(cases, Parallel(3));
  ASSERT_EQ(parallel.cases.size(), serial.cases.size());
  EXPECT_FALSE(parallel.cancelled);
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const SweepCaseResult &a = serial.cases[i], &b = parallel.cases[i];
    EXPECT_EQ(a.spectrum.amplitude, b.spectrum.amplitude) << i;
    EXPECT_EQ(a.bpfo_amplitude, b.bpfo_amplitude) << i;
    EXPECT_EQ(a.bpfi_amplitude, b.bpfi_amplitude) << i;
    EXPECT_EQ(a.displacement, b.displacement) << i;
    ASSERT_EQ(a.peaks.size(), b.peaks.size()) << i;
    for (std::size_t k = 0; k < a.peaks.size(); ++k) {
      EXPECT_EQ(a.peaks[k].frequency_hz, b.peaks[k].frequency_hz) << i << " peak " << k;
      EXPECT_EQ(a.peaks[k].amplitude, b.peaks[k].amplitude) << i << " peak " << k;
    }
  }
}

// Cases report their own fractions from several threads; the sweep's fraction must still rise
// monotonically to exactly 1, one call at a time.
TEST(Sweep, ProgressStaysMonotonicWhenCasesRunInParallel) {
  const auto cases = SevenDepths();
  std::mutex mutex;
  std::vector<double> seen;
  std::atomic<int> inside = 0, overlapping = 0;
  const SweepResult r = RunSweep(cases, Parallel(3), [&](double fraction) {
    if (inside++ > 0) ++overlapping;
    {
      std::lock_guard lock(mutex);
      seen.push_back(fraction);
    }
    --inside;
    return true;
  });
  EXPECT_FALSE(r.cancelled);
  EXPECT_EQ(overlapping, 0) << "progress called from two threads at once";
  ASSERT_GT(seen.size(), cases.size());
  for (std::size_t k = 1; k < seen.size(); ++k) EXPECT_GT(seen[k], seen[k - 1]) << k;
  EXPECT_EQ(seen.back(), 1.0);
}

// A stop asked for while cases run in parallel: the sweep ends cancelled with the finished
// cases of the beginning, in order.
TEST(Sweep, AParallelSweepCanBeCancelled) {
  const auto cases = SevenDepths();
  const SweepResult r =
      RunSweep(cases, Parallel(2), [](double fraction) { return fraction < 0.4; });
  EXPECT_TRUE(r.cancelled);
  EXPECT_LT(r.cases.size(), cases.size());
}

}  // namespace
}  // namespace srblab::engine
