#include "srblab/engine/spall_size.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "srblab/engine/diagnosis.h"
#include "srblab/engine/force_profile.h"
#include "srblab/engine/signal_analysis.h"

namespace srblab::engine {
namespace {

using std::numbers::pi;

// Quasi-static force profiles of the paper's bearing and displacement with a flat-bottomed
// rectangular spall (docs/MODEL.md §5) 0.1 mm deep, so the roller unloads fully over it, at
// 50 kHz for 0.5 s; white noise of 30 % of the force's RMS makes it a measurement.
constexpr double kSampleRate = 50000, kDuration = 0.5, kNoiseFraction = 0.3;

struct SpallCase {
  DefectLocation race;
  double length_mm, rpm;
};

SignalAnalysisSpec SpallRecord(const SpallCase& c, double noise_fraction = kNoiseFraction) {
  ForceProfileSpec spec;
  spec.speeds.inner = c.rpm * 2 * pi / 60;
  spec.displacement = {0, -32.4e-6, 0};
  spec.duration = kDuration;
  spec.sample_rate = kSampleRate;
  if (c.length_mm > 0) {
    spec.bearing.defects = {
        {.location = c.race,
         .shape = RectangularSpall{.length = c.length_mm * 1e-3, .depth = 0.1e-3},
         .position_angle = 1.5 * pi}};
  }
  const ForceProfile p = CalcForceProfile(spec);
  SignalAnalysisSpec a;
  a.signal.assign(p.fy.data(), p.fy.data() + p.fy.size());
  a.sample_rate = kSampleRate;
  a.bearing = spec.bearing.geometry;
  a.speeds = spec.speeds;
  // A force record's spectrum is its lines: cepstral prewhitening would flatten them into the
  // noise; the plain band envelope keeps the dips' edges.
  a.prewhitening = Prewhitening::kNone;
  std::mt19937 rng(3);
  std::normal_distribution<double> normal;
  const double rms = std::sqrt((p.fy - p.fy.mean()).square().mean());
  for (double& v : a.signal) v += noise_fraction * rms * normal(rng);
  return a;
}

SpallSizeEstimate SizeOf(const SignalAnalysisSpec& a) {
  const SignalAnalysis r = AnalyzeSignal(a);
  EXPECT_TRUE(r.diagnosis.spall_size.has_value());
  if (r.diagnosis.spall_size && !r.diagnosis.spall_size->IsEstimated()) {
    std::printf("diagnosis: %s\n", r.diagnosis.summary.c_str());
  }
  return r.diagnosis.spall_size.value_or(SpallSizeEstimate{});
}

// Noise-free, the entry and exit edges are placed on the envelope's grid (a quarter of the
// band's resolution, interpolated): 1 %. With noise the autocorrelation's peak moves by a few of
// its lags; 6 % of the length bounds the cases below (docs/SIGNALS.md §3
// has the table), and the reported uncertainty must cover the error too.
constexpr double kNoiseFreeTolerance = 0.01, kNoisyTolerance = 0.06;

TEST(SpallSize, LengthsAcrossSizesSpeedsAndRacesWithinTolerance) {
  const SpallCase cases[] = {
      {DefectLocation::kOuterRace, 2, 750},  {DefectLocation::kOuterRace, 4, 750},
      {DefectLocation::kOuterRace, 6, 750},  {DefectLocation::kOuterRace, 2, 1500},
      {DefectLocation::kOuterRace, 4, 1500}, {DefectLocation::kInnerRace, 2, 750},
      {DefectLocation::kInnerRace, 4, 750},  {DefectLocation::kInnerRace, 6, 1500}};
  for (const SpallCase& c : cases) {
    SCOPED_TRACE(std::to_string(c.length_mm) + " mm at " + std::to_string(c.rpm) + " rpm");
    const double truth = c.length_mm * 1e-3;
    const SpallSizeEstimate noisy = SizeOf(SpallRecord(c));
    ASSERT_TRUE(noisy.IsEstimated()) << noisy.reason;
    EXPECT_EQ(noisy.race,
              c.race == DefectLocation::kOuterRace ? FaultType::kOuterRace : FaultType::kInnerRace);
    EXPECT_NEAR(noisy.length, truth, kNoisyTolerance * truth) << noisy.reason;
    EXPECT_LE(std::abs(noisy.length - truth), noisy.uncertainty) << noisy.reason;
    const SpallSizeEstimate clean = SizeOf(SpallRecord(c, 0));
    ASSERT_TRUE(clean.IsEstimated()) << clean.reason;
    EXPECT_NEAR(clean.length, truth, kNoiseFreeTolerance * truth) << clean.reason;
  }
}

TEST(SpallSize, SaysWhyItCannot) {
  // A 1 mm spall at 750 rpm crosses in 0.39 ms: under the noise, its edges' pair is lost.
  EXPECT_EQ(SizeOf(SpallRecord({DefectLocation::kOuterRace, 1, 750})).refusal,
            SpallSizeRefusal::kNoDoubleEvent);
  // A healthy bearing has no race fault to size.
  EXPECT_EQ(SizeOf(SpallRecord({DefectLocation::kOuterRace, 0, 750})).refusal,
            SpallSizeRefusal::kNoRaceFault);
  // An order-tracked record changes its entry-exit time with the speed.
  SignalAnalysisSpec a = SpallRecord({DefectLocation::kOuterRace, 4, 1500});  // 12.5 turns
  a.shaft_angle.resize(a.signal.size());
  for (size_t i = 0; i < a.shaft_angle.size(); ++i)
    a.shaft_angle[i] = a.speeds.inner * i / kSampleRate;
  EXPECT_EQ(SizeOf(a).refusal, SpallSizeRefusal::kVaryingSpeed);
}

// The record as an accelerometer on a structure would see it: the force through one resonance,
// H(s) = s² / (s² + 2ζω_n s + ω_n²) (acceleration of a single degree of freedom driven by the
// force), discretised by the bilinear transform with the resonance prewarped.
std::vector<double> ThroughResonance(const std::vector<double>& f, double fs, double fn,
                                     double zeta) {
  const double w = 2 * pi * fn, k = w / std::tan(w / (2 * fs));
  const double a0 = k * k + 2 * zeta * w * k + w * w;
  const double b0 = k * k / a0, b1 = -2 * k * k / a0, b2 = k * k / a0;
  const double a1 = (2 * w * w - 2 * k * k) / a0, a2 = (k * k - 2 * zeta * w * k + w * w) / a0;
  std::vector<double> y(f.size());
  double x1 = 0, x2 = 0, y1 = 0, y2 = 0;
  for (size_t i = 0; i < f.size(); ++i) {
    y[i] = b0 * f[i] + b1 * x1 + b2 * x2 - a1 * y1 - a2 * y2;
    x2 = x1, x1 = f[i], y2 = y1, y1 = y[i];
  }
  return y;
}

// As a sensor would record it: the noise-free force through a 6 kHz resonance (ζ = 0.05), then
// white noise of 30 % of that acceleration's RMS.
SignalAnalysisSpec ResonanceRecord(const SpallCase& c) {
  SignalAnalysisSpec a = SpallRecord(c, 0);
  a.signal = ThroughResonance(a.signal, kSampleRate, 6000, 0.05);
  double power = 0;
  for (double v : a.signal) power += v * v / static_cast<double>(a.signal.size());
  std::mt19937 rng(5);
  std::normal_distribution<double> normal;
  for (double& v : a.signal) v += kNoiseFraction * std::sqrt(power) * normal(rng);
  return a;
}

TEST(SpallSize, LengthsThroughAResonanceWithinTolerance) {
  const SpallCase cases[] = {
      {DefectLocation::kOuterRace, 2, 750},  {DefectLocation::kOuterRace, 6, 750},
      {DefectLocation::kOuterRace, 2, 1500}, {DefectLocation::kOuterRace, 4, 1500},
      {DefectLocation::kInnerRace, 2, 750},  {DefectLocation::kInnerRace, 6, 750}};
  for (const SpallCase& c : cases) {
    SCOPED_TRACE(std::to_string(c.length_mm) + " mm at " + std::to_string(c.rpm) + " rpm");
    const double truth = c.length_mm * 1e-3;
    const SpallSizeEstimate s = SizeOf(ResonanceRecord(c));
    ASSERT_TRUE(s.IsEstimated()) << s.reason;
    EXPECT_NEAR(s.length, truth, kNoisyTolerance * truth) << s.reason;
    EXPECT_LE(std::abs(s.length - truth), s.uncertainty) << s.reason;
  }
}

// The validation table of docs/SIGNALS.md §3, printed by
//   srblab_engine_tests --gtest_also_run_disabled_tests --gtest_filter='*PrintsTheValidationTable'
TEST(SpallSize, DISABLED_PrintsTheValidationTable) {
  std::printf("| race | rpm | true mm | force+noise mm | through resonance+noise mm |\n");
  for (DefectLocation race : {DefectLocation::kOuterRace, DefectLocation::kInnerRace}) {
    for (double rpm : {750.0, 1500.0}) {
      for (double length : {1.0, 2.0, 3.0, 4.0, 6.0}) {
        std::string cells[2];
        const SpallSizeEstimate e[2] = {SizeOf(SpallRecord({race, length, rpm})),
                                        SizeOf(ResonanceRecord({race, length, rpm}))};
        for (int k = 0; k < 2; ++k) {
          char buf[64];
          if (e[k].IsEstimated()) {
            std::snprintf(buf, sizeof buf, "%.2f ± %.2f", e[k].length * 1e3,
                          e[k].uncertainty * 1e3);
          } else {
            std::snprintf(buf, sizeof buf, "— (%s)", ToString(e[k].refusal));
          }
          cells[k] = buf;
        }
        std::printf("| %s | %.0f | %.1f | %s | %s |\n",
                    race == DefectLocation::kOuterRace ? "outer" : "inner", rpm, length,
                    cells[0].c_str(), cells[1].c_str());
      }
    }
  }
}

}  // namespace
}  // namespace srblab::engine
