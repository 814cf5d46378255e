// Cage slip and the pose over time (docs/MODEL.md §12): the cage angle integrates a cage speed
// that an Ornstein–Uhlenbeck slip makes wander; the lines of a force profile and of a transient
// move with it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <span>
#include <vector>

#include "srblab/engine/errors.h"
#include "srblab/engine/force_profile.h"
#include "srblab/engine/force_profile_analysis.h"
#include "srblab/engine/kinematics.h"
#include "srblab/engine/rotor.h"
#include "srblab/engine/spectrum.h"

namespace srblab::engine {
namespace {

using std::numbers::pi;

constexpr double kPaperShaftSpeed = 2 * pi * 12.5;  // 750 rpm, in rad/s
const RingSpeeds kSpeeds{.inner = kPaperShaftSpeed, .outer = 0};

TEST(BearingMotion, WithoutSlipIsThePoseAtTimeExactly) {
  const BearingGeometry g = Bearing22216EK();
  const BearingMotion motion(g, {.inner = 80, .outer = -3}, {}, 1.0);
  for (double t : {0.0, 1e-4, 0.37, 0.999, 1.5}) {
    const BearingPose a = motion.PoseAt(t), b = PoseAtTime(g, {.inner = 80, .outer = -3}, t);
    EXPECT_EQ(a.cage_angle, b.cage_angle);
    EXPECT_EQ(a.inner_ring_angle, b.inner_ring_angle);
    EXPECT_EQ(a.outer_ring_angle, b.outer_ring_angle);
  }
}

TEST(BearingMotion, AMeanSlipSlowsTheCageByItsFraction) {
  const BearingGeometry g = Bearing22216EK();
  const BearingMotion motion(g, kSpeeds, {.mean = 0.025}, 2.0);
  const double kinematic = CalcCageSpeed(g, kSpeeds);
  for (double t : {0.1, 0.5, 1.7}) {
    EXPECT_NEAR(motion.PoseAt(t).cage_angle, 0.975 * kinematic * t, 1e-13 * kinematic * t);
    EXPECT_EQ(motion.PoseAt(t).inner_ring_angle, kPaperShaftSpeed * t);  // the rings do not slip
  }
  const CageSpeedStatistics s = motion.CageSpeedOver(0, 2.0);
  EXPECT_NEAR(s.mean, 0.975 * kinematic, 1e-13 * kinematic);
  EXPECT_EQ(s.spread, 0);
}

TEST(BearingMotion, TheCageAngleIsTheIntegralOfTheCageSpeed) {
  const BearingGeometry g = Bearing22216EK();
  const BearingMotion motion(g, kSpeeds, {.mean = 0.01, .spread = 0.02, .correlation_time = 0.05},
                             1.0);
  // Simpson's rule on the (piecewise linear) speed with steps far finer than its grid of τ/16.
  const int n = 200000;
  const double h = 0.8 / n;
  double angle = 0;
  for (int i = 0; i <= n; ++i) {
    angle += (i == 0 || i == n ? 1 : (i % 2 ? 4 : 2)) * motion.CageSpeedAt(i * h);
  }
  angle *= h / 3;
  // A kink at each grid point costs Simpson O(h² |Δω'|) per kink: ~1e-9 rad here.
  EXPECT_NEAR(motion.PoseAt(0.8).cage_angle, angle, 1e-7 * angle);
}

TEST(CageSlip, TheWalkHasItsMeanSpreadAndCorrelationTime) {
  const BearingGeometry g = Bearing22216EK();
  const double tau = 0.01, duration = 4000 * tau;
  const CageSlip slip{.mean = 0.02, .spread = 0.01, .correlation_time = tau, .seed = 7};
  const BearingMotion motion(g, kSpeeds, slip, duration);
  const double kinematic = CalcCageSpeed(g, kSpeeds);
  // Sample s(t) = 1 − ω_c/ω_kin on the walk's own grid (τ/16).
  std::vector<double> s;
  for (double t = 0; t < duration; t += tau / 16)
    s.push_back(1 - motion.CageSpeedAt(t) / kinematic);
  double mean = 0;
  for (double x : s) mean += x;
  mean /= s.size();
  double variance = 0, lag = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    variance += (s[i] - mean) * (s[i] - mean);
    if (i + 16 < s.size()) lag += (s[i] - mean) * (s[i + 16] - mean);
  }
  variance /= s.size();
  lag /= s.size() - 16;
  // 4000 correlation times hold ~2000 independent values: the mean within 4σ/√2000 = 0.09σ,
  // the variance and the correlation at one τ (e⁻¹) within 4·sqrt(2/2000) = 13 %.
  EXPECT_NEAR(mean, 0.02, 0.09 * 0.01);
  EXPECT_NEAR(std::sqrt(variance), 0.01, 0.13 * 0.01);
  EXPECT_NEAR(lag / variance, std::exp(-1.0), 0.13);
  const CageSpeedStatistics stats = motion.CageSpeedOver(0, duration);
  EXPECT_NEAR(stats.mean, (1 - mean) * kinematic, 1e-3 * kinematic);
  EXPECT_NEAR(stats.spread, std::sqrt(variance) * kinematic, 1e-3 * kinematic);
}

TEST(CageSlip, ASeedRepeatsItsWalkAndAnotherDoesNot) {
  const BearingGeometry g = Bearing22216EK();
  const CageSlip slip{.spread = 0.01, .correlation_time = 0.02, .seed = 3};
  const BearingMotion a(g, kSpeeds, slip, 1.0), b(g, kSpeeds, slip, 1.0);
  CageSlip other = slip;
  other.seed = 4;
  const BearingMotion c(g, kSpeeds, other, 1.0);
  EXPECT_EQ(a.PoseAt(0.77).cage_angle, b.PoseAt(0.77).cage_angle);
  EXPECT_NE(a.PoseAt(0.77).cage_angle, c.PoseAt(0.77).cage_angle);
}

TEST(CageSlip, RefusesAWalkThatIsNoLongerRolling) {
  EXPECT_THROW(ValidateCageSlip({.mean = 0.4, .spread = 0.05}), InvalidParameter);
  EXPECT_THROW(ValidateCageSlip({.spread = -0.01}), InvalidParameter);
  EXPECT_THROW(ValidateCageSlip({.spread = 0.01, .correlation_time = 0}), InvalidParameter);
  // τ/16 steps over a minute at τ = 1e-4 s: 9.6 million, above kMaxSlipSteps.
  EXPECT_THROW(
      BearingMotion(Bearing22216EK(), kSpeeds, {.spread = 0.01, .correlation_time = 1e-4}, 60.0),
      InvalidParameter);
}

// The largest line of a spectrum within [lo, hi] Hz.
double LineNear(const Spectrum& s, double lo, double hi) {
  double best = 0, at = 0;
  for (std::size_t k = 0; k < s.frequency_hz.size(); ++k) {
    if (s.frequency_hz[k] >= lo && s.frequency_hz[k] <= hi && s.amplitude[k] > best) {
      best = s.amplitude[k];
      at = s.frequency_hz[k];
    }
  }
  return at;
}

TEST(CageSlip, TheForceProfilesBpfoLineMovesByTheSlip) {
  // 2.5 % slip (the outer race line of a measured IMS record sits 2.5 % under its kinematic
  // BPFO): the outer defect's line moves from 115.95 Hz to 113.05 Hz, 11.6 bins of 0.25 Hz.
  ForceProfileAnalysisSpec spec;
  spec.profile.speeds = kSpeeds;
  spec.profile.displacement = {0, -32.4e-6, 0};
  spec.profile.duration = 4;
  spec.profile.sample_rate = 10000;
  spec.profile.bearing.defects = {
      {.location = DefectLocation::kOuterRace,
       .shape = EllipticalConcavity{.semi_axis_a = 10e-3, .semi_axis_b = 5e-3, .depth = 0.05e-3},
       .position_angle = 1.5 * pi}};
  spec.profile.bearing.cage_slip = {.mean = 0.025};
  const ForceProfileAnalysis a = AnalyzeForceProfile(spec);
  const double kinematic = a.profile.frequencies.bpfo_hz;
  const double line = LineNear(a.spectra.y, 100, 125);
  const double resolution = a.spectra.y.resolution_hz;
  EXPECT_NEAR(line, 0.975 * kinematic, resolution);
  EXPECT_GT(kinematic - line, 10 * resolution);
  // The report and the labels follow the realised cage.
  EXPECT_NEAR(a.profile.realised_frequencies.bpfo_hz, 0.975 * kinematic, 1e-12 * kinematic);
  EXPECT_NEAR(a.profile.cage_speed.mean, 0.975 * CalcCageSpeed(Bearing22216EK(), kSpeeds), 1e-12);
  ASSERT_FALSE(a.peaks.empty());
  EXPECT_EQ(a.peaks[0].label, "BPFO");
  EXPECT_NEAR(a.peaks[0].frequency_hz, 0.975 * kinematic, resolution);
}

TEST(CageSlip, AWanderingCageSpreadsTheBpfoLine) {
  // With a spread the line keeps its mean place but widens: the largest bin holds less.
  ForceProfileSpec spec;
  spec.speeds = kSpeeds;
  spec.displacement = {0, -32.4e-6, 0};
  spec.duration = 4;
  spec.sample_rate = 10000;
  spec.bearing.defects = {Defect{}};  // the paper's outer ellipse at 270°
  spec.bearing.cage_slip = {.mean = 0.025};
  const ForceProfile steady = CalcForceProfile(spec);
  spec.bearing.cage_slip = {.mean = 0.025, .spread = 0.005, .correlation_time = 0.2, .seed = 11};
  const ForceProfile wandering = CalcForceProfile(spec);
  const auto spectrum = [](const ForceProfile& p) {
    return CalcAmplitudeSpectrum(std::span<const double>(p.fy.data(), p.fy.size()), p.sample_rate,
                                 Window::kHann);
  };
  const Spectrum a = spectrum(steady), b = spectrum(wandering);
  const double f = steady.realised_frequencies.bpfo_hz;
  EXPECT_LT(AmplitudeAt(b, f, 2), 0.8 * AmplitudeAt(a, f, 2));
  EXPECT_GT(wandering.cage_speed.spread,
            0.5 * 0.005 * CalcCageSpeed(spec.bearing.geometry, kSpeeds));
  EXPECT_NEAR(wandering.realised_frequencies.bpfo_hz, f, 0.01 * f);
}

TEST(CageSlip, TheTransientsBpfoLineMovesByTheSlip) {
  // The paper's rotor with an outer defect on bearing 1 and 3 % slip there: its vertical
  // displacement shows BPFO at 0.97 of the kinematic 115.95 Hz (2 s record, 0.5 Hz bins).
  TransientSpec spec;
  spec.bearings[0].setup.defects = {
      {.location = DefectLocation::kOuterRace,
       .shape = EllipticalConcavity{.semi_axis_a = 30e-3, .semi_axis_b = 15e-3, .depth = 0.10e-3}}};
  spec.bearings[0].setup.cage_slip = {.mean = 0.03};
  spec.duration = 2;
  spec.sample_rate = 5000;
  const TransientResult r = SimulateTransient(spec);
  ASSERT_TRUE(r.summary.IsSolutionUsable()) << r.summary.message;
  const Eigen::ArrayXd& y = r.bearings[0].displacement.y;
  const Spectrum s = CalcAmplitudeSpectrum(std::span<const double>(y.data(), y.size()),
                                           r.sample_rate, Window::kHann);
  const double kinematic =
      CalcCharacteristicFrequencies(spec.bearings[0].setup.geometry, kSpeeds).bpfo_hz;
  const double line = LineNear(s, 100, 125);
  EXPECT_NEAR(line, 0.97 * kinematic, s.resolution_hz);
  EXPECT_GT(kinematic - line, 5 * s.resolution_hz);
}

}  // namespace
}  // namespace srblab::engine
