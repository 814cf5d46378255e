#include "srblab/engine/speed_profile.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "srblab/engine/errors.h"
#include "srblab/engine/force_profile.h"
#include "srblab/engine/kinematics.h"

namespace srblab::engine {
namespace {

using std::numbers::pi;

constexpr double kRpm = 2 * pi / 60;  // rad/s per rpm
// Angles of a few hundred rad computed two ways agree to rounding: 1e-12 relative.
constexpr double kAngleTolerance = 1e-12;

TEST(SpeedProfile, RampAngleIsTheClosedFormIntegral) {
  const double w0 = 600 * kRpm, w1 = 1200 * kRpm, duration = 2.0;
  const SpeedProfile ramp = SpeedProfile::Ramp(w0, w1, duration);
  for (double t : {0.0, 0.1, 0.77, 1.5, 2.0, 2.5, 3.25}) {
    // ∫ of ω0 + (ω1 − ω0) t / T: ω0 t + (ω1 − ω0) t² / 2T, then the end speed held.
    const double expected = t <= duration
                                ? w0 * t + (w1 - w0) * t * t / (2 * duration)
                                : w0 * duration + 0.5 * (w1 - w0) * duration + w1 * (t - duration);
    EXPECT_NEAR(ramp.AngleAt(t), expected, kAngleTolerance * std::max(1.0, expected)) << t;
    EXPECT_NEAR(ramp.SpeedAt(t), t <= duration ? w0 + (w1 - w0) * t / duration : w1, 1e-12 * w1);
  }
  EXPECT_DOUBLE_EQ(ramp.AccelerationAt(1.0), (w1 - w0) / duration);
  EXPECT_EQ(ramp.AccelerationAt(2.5), 0.0);
}

TEST(SpeedProfile, MotionTurnsRingsAndCageByTheIntegratedSpeed) {
  const BearingGeometry g;
  const double w0 = 600 * kRpm, w1 = 1200 * kRpm, duration = 1.0;
  const BearingMotion motion(g, {.inner = 0, .outer = 0}, {}, duration,
                             SpeedProfile::Ramp(w0, w1, duration));
  const double gamma = Gamma(g);
  for (double t : {0.0, 0.25, 0.5, 0.999}) {
    const double inner = w0 * t + (w1 - w0) * t * t / (2 * duration);
    const BearingPose pose = motion.PoseAt(t);
    EXPECT_NEAR(pose.inner_ring_angle, inner, kAngleTolerance * std::max(1.0, inner));
    // ω_c = ω_in (1 − γ)/2 with the outer ring still, so θ_c = θ_in (1 − γ)/2 (docs/MODEL.md §3).
    EXPECT_NEAR(pose.cage_angle, 0.5 * (1 - gamma) * inner, kAngleTolerance * std::max(1.0, inner));
    EXPECT_EQ(pose.outer_ring_angle, 0.0);
  }
  // A mean slip scales the cage angle by (1 − s̄) on top of the profile (docs/MODEL.md §12).
  const BearingMotion slipped(g, {}, {.mean = 0.02}, duration,
                              SpeedProfile::Ramp(w0, w1, duration));
  EXPECT_NEAR(slipped.PoseAt(0.5).cage_angle, 0.98 * motion.PoseAt(0.5).cage_angle, 1e-12);
}

TEST(SpeedProfile, RefusesBadPointsNamingTheField) {
  auto parameter = [](std::vector<SpeedPoint> points) {
    try {
      SpeedProfile p(std::move(points));
    } catch (const InvalidParameter& e) {
      return e.parameter();
    }
    return std::string("accepted");
  };
  EXPECT_EQ(parameter({}), "points");
  EXPECT_EQ(parameter({{0, 1}, {0, 2}}), "points[1].time");
  EXPECT_EQ(parameter({{-1, 1}}), "points[0].time");
  EXPECT_EQ(parameter({{0, 1}, {1, NAN}}), "points[1].speed");
  EXPECT_EQ(parameter({{0, 1}, {1, 2}}), "accepted");
}

ForceProfileSpec OuterSpallCase() {
  ForceProfileSpec spec;
  spec.speeds.inner = 750 * kRpm;
  spec.displacement = {0, -32.4e-6, 0};
  spec.duration = 0.5;
  spec.sample_rate = 20000;
  spec.bearing.defects = {{.location = DefectLocation::kOuterRace,
                           .shape = RectangularSpall{.length = 2e-3, .depth = 0.05e-3},
                           .position_angle = 1.5 * pi}};
  return spec;
}

TEST(SpeedProfile, ConstantProfileGivesTheConstantSpeedForce) {
  const ForceProfileSpec constant = OuterSpallCase();
  ForceProfileSpec profiled = constant;
  profiled.speed_profile = SpeedProfile({{0, constant.speeds.inner}, {1, constant.speeds.inner}});
  const ForceProfile a = CalcForceProfile(constant), b = CalcForceProfile(profiled);
  ASSERT_EQ(a.sample_count, b.sample_count);
  const double scale = a.fy.abs().maxCoeff();
  // The two paths round the cage angle differently, ((1 − γ)/2 ω) t against (1 − γ)/2 (ω t):
  // an ulp of ~40 rad, 7e-15 rad. The stiff Hertz law (F ∝ δ^1.5 with δ ~ 10 µm out of e·cos β)
  // turns that into ~1e-12 of the force; 1e-11 leaves room for a few ulps.
  constexpr double kRoundingBound = 1e-11;
  EXPECT_LT((a.fy - b.fy).abs().maxCoeff(), kRoundingBound * scale);
  EXPECT_LT((a.fx - b.fx).abs().maxCoeff(), kRoundingBound * scale);
  for (double t : {0.0, 0.1234, 0.4999}) {
    const double angle = constant.speeds.inner * t;
    const BearingMotion m(constant.bearing.geometry, constant.speeds);
    const BearingMotion mp(constant.bearing.geometry, {}, {}, 1, profiled.speed_profile);
    EXPECT_NEAR(mp.PoseAt(t).cage_angle, m.PoseAt(t).cage_angle, kAngleTolerance * angle);
    EXPECT_EQ(mp.PoseAt(t).inner_ring_angle, m.PoseAt(t).inner_ring_angle);
  }
  EXPECT_NEAR(b.frequencies.bpfo_hz, a.frequencies.bpfo_hz, 1e-12 * a.frequencies.bpfo_hz);
}

// Roots t of θ_c(t) = target on the ramp, by the quadratic formula of the closed-form angle
// (independent of the engine's segment integration).
double RampCrossing(double c0, double c1, double duration, double target) {
  const double a = (c1 - c0) / (2 * duration);  // θ = a t² + c0 t
  return (-c0 + std::sqrt(c0 * c0 + 4 * a * target)) / (2 * a);
}

TEST(SpeedProfile, SpallDipsOccurWhenTheIntegratedCageAngleCrossesTheSpall) {
  ForceProfileSpec spec = OuterSpallCase();
  const double w0 = 600 * kRpm, w1 = 1200 * kRpm;
  spec.speed_profile = SpeedProfile::Ramp(w0, w1, spec.duration);
  ForceProfileSpec healthy = spec;
  healthy.bearing.defects.clear();
  const ForceProfile p = CalcForceProfile(spec), h = CalcForceProfile(healthy);
  const BearingGeometry& g = spec.bearing.geometry;
  const double half = 0.5 * (1 - Gamma(g));  // θ_c = θ_in (1 − γ)/2
  const int n = g.rollers_per_row;
  // Expected: roller i (row 1, at 2π i/N + θ_c) centred on the spall at 3π/2.
  std::vector<double> expected;
  for (double turns = 0; turns < 20; ++turns) {
    for (int i = 0; i < n; ++i) {
      const double target = 1.5 * pi - 2 * pi * i / n + 2 * pi * turns;
      if (target <= 0) continue;
      const double t = RampCrossing(half * w0, half * w1, spec.duration, target);
      if (t > 0.01 && t < spec.duration - 0.01) expected.push_back(t);
    }
  }
  std::sort(expected.begin(), expected.end());
  // Found: the centre of every interval where the spall unloads the bearing (|ΔF| > 1 N).
  std::vector<double> found;
  int start = -1;
  for (int i = 0; i < p.sample_count; ++i) {
    const bool in = std::abs(p.fy(i) - h.fy(i)) > 1.0;
    if (in && start < 0) start = i;
    if (!in && start >= 0) {
      found.push_back(0.5 * (start + i - 1) / spec.sample_rate);
      start = -1;
    }
  }
  std::erase_if(found, [&](double t) { return t <= 0.01 || t >= spec.duration - 0.01; });
  ASSERT_EQ(found.size(), expected.size());
  // Each edge is found to one sample, so the centre to one sample; the speed changes by 0.3 %
  // across one dip (2 mm at ~5 m/s over 0.5 s of ramp), which moves the centre far less.
  const double tolerance = 1.0 / spec.sample_rate;
  for (size_t k = 0; k < found.size(); ++k) EXPECT_NEAR(found[k], expected[k], tolerance) << k;
}

TEST(SpeedProfile, ForceProfileRefusesSpeedEffectsWithAProfile) {
  ForceProfileSpec spec = OuterSpallCase();
  spec.speed_profile = SpeedProfile::Ramp(1, 2, 1);
  spec.bearing.speed_effects.centrifugal = true;
  try {
    CalcForceProfile(spec);
    FAIL() << "accepted";
  } catch (const InvalidParameter& e) {
    EXPECT_EQ(e.parameter(), "speed_profile");
  }
}

}  // namespace
}  // namespace srblab::engine
