// A defect on a rolling element (docs/MODEL.md §5, "Rolling element defect"): where it is, the
// force against a second method, when it strikes, what it leaves alone and the spectrum it makes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <span>
#include <variant>
#include <vector>

#include "srblab/engine/bearing_force.h"
#include "srblab/engine/defect.h"
#include "srblab/engine/errors.h"
#include "srblab/engine/force_profile.h"
#include "srblab/engine/spectrum.h"

namespace srblab::engine {
namespace {

using std::numbers::pi;

constexpr double kDeg = pi / 180;
constexpr double kPaperDisplacementY = -32.4e-6;    // m, the paper's case
constexpr double kPaperShaftSpeed = 2 * pi * 12.5;  // 750 rpm, in rad/s
// k_con,D and cos ψ come from 257-point tables (as for race defects, defect_test.cc).
constexpr double kTableInterpolation = 1e-7;  // relative
// δ = A − (r_out + r_in − d_r) loses ~5 digits to cancellation (docs/MODEL.md §4).
constexpr double kDeflectionRounding = 1e-12;  // m

// The paper's 10 × 5 mm ellipse, 0.05 mm deep, on roller 16 of row 1: at t = 0 it sits at 270°,
// the bottom of the bearing, and faces the outer race (χ0 = 0).
Defect RollerDefect(double surface_angle = 0, int roller = 16) {
  return {.location = DefectLocation::kRollingElement,
          .shape = EllipticalConcavity{.semi_axis_a = 10e-3, .semi_axis_b = 5e-3, .depth = 0.05e-3},
          .rows = DefectRows::kRow1,
          .position_angle = surface_angle,
          .roller = roller};
}

// Roller 16 of 21 at β = 2π·16/21 + θ_c; this cage angle puts it at 270°.
constexpr double kCageAtBottom = 270 * kDeg - 2 * pi * 16 / 21;

// The spin angle the roller has turned through for the cage at cage_angle and a stationary outer
// ring, written out: rolling without slip on the outer race, (d_r/2) dχ = −R_out dθ_c.
double SpinAngle(const BearingGeometry& g, double cage_angle) {
  const double r_out = (g.pitch_diameter + g.roller_diameter * std::cos(g.contact_angle)) / 2;
  return -r_out / (g.roller_diameter / 2) * cage_angle;
}

// Second method: eqs. 2–12 per roller with trigonometry, the roller defect placed by SpinAngle,
// its curvature 2/d_r − 1/R_D(s) in place of the roller's 2/d_r at the contact it is under, a
// fresh Hertz stiffness (no tables).
Eigen::Vector3d ScalarForceWithRollerDefect(const BearingSetup& setup, const Eigen::Vector3d& e,
                                            const BearingPose& pose) {
  const BearingGeometry& g = setup.geometry;
  const Defect& d = setup.defects.at(0);
  const auto& ellipse = std::get<EllipticalConcavity>(d.shape);
  const double a = ellipse.semi_axis_a, b = ellipse.semi_axis_b;
  const ContactStiffness healthy = CalcContactStiffness(g);
  const double e_eff = EffectiveModulus(g.roller_material, g.ring_material);
  const double a0 =
      g.outer_race_radius + g.inner_race_radius - g.roller_diameter - g.diametral_clearance / 2;
  const double r = g.roller_diameter / 2;
  const double chi = d.position_angle + SpinAngle(g, pose.cage_angle);
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  for (int j = 0; j < g.rows; ++j) {
    const double sign = j == 0 ? -1.0 : 1.0;
    for (int i = 0; i < g.rollers_per_row; ++i) {
      const double beta = 2 * pi * i / g.rollers_per_row + pose.cage_angle;
      const double dz = sign * a0 * std::sin(g.contact_angle) + e.z();
      const double dr =
          a0 * std::cos(g.contact_angle) + e.x() * std::cos(beta) + e.y() * std::sin(beta);
      double delta =
          g.roller_diameter - (g.outer_race_radius + g.inner_race_radius - std::hypot(dz, dr));
      double k[2] = {healthy.inner.stiffness, healthy.outer.stiffness}, cos_psi = 1;
      if (j == 0 && i == d.roller) {
        // The outer contact faces χ = 0, the inner one χ = π.
        const double contact_angle[2] = {pi, 0};
        for (int c = 0; c < 2; ++c) {
          const double s = r * std::remainder(contact_angle[c] - chi, 2 * pi);
          const double h = b * std::sqrt(std::max(0.0, 1 - s * s / (a * a))) - (b - ellipse.depth);
          if (h <= 0) continue;
          delta -= h;
          ContactCurvatures curv = c == 0 ? InnerContactCurvatures(g) : OuterContactCurvatures(g);
          const double r_d =
              std::pow(a * a * a * a - (a * a - b * b) * s * s, 1.5) / (a * a * a * a * b);
          curv.body_a_x = 2 / g.roller_diameter - 1 / r_d;
          k[c] = CalcPointContact(curv, e_eff, ContactModel::kHamrockBrewe).stiffness;
          cos_psi *=
              std::cos(std::atan(b * std::abs(s) / (a * a * std::sqrt(1 - s * s / (a * a)))));
        }
      }
      if (delta <= 0) continue;
      const double load = SeriesStiffness(k[0], k[1]) * std::pow(delta, 1.5) * cos_psi;
      const double phi = std::atan(dz / dr);
      f -= load * Eigen::Vector3d(std::cos(phi) * std::cos(beta), std::cos(phi) * std::sin(beta),
                                  std::sin(phi));
    }
  }
  return f;
}

TEST(RollerDefectGeometry, RollsOnTheRollerWithTheRaceAsCounterBody) {
  const BearingGeometry g = Bearing22216EK();
  const DefectGeometry dg = CalcDefectGeometry(RollerDefect(), g);
  EXPECT_NEAR(dg.surface_radius, 7.772e-3, 1e-15);  // d_r/2
  // Chord 2.821347 mm (as on a race) over the roller radius: 0.3630143 rad.
  EXPECT_NEAR(dg.angular_width, 2.821347e-3 / 7.772e-3, 1e-6);
  ASSERT_EQ(dg.contacts.size(), 2u);
  EXPECT_EQ(dg.contacts[0].contact, RollerContact::kInnerRace);
  EXPECT_EQ(dg.contacts[1].contact, RollerContact::kOuterRace);
  // What rolls over it is the contact's relative radius 1/(2/d_r + ρ_Bx), ρ_Bx = ±cos φ0 / R:
  // 6.866 mm at the inner race (R_in = 58.308 mm), 8.678 mm at the outer (R_out = 73.692 mm).
  const double cos0 = std::cos(8.25 * kDeg);
  EXPECT_NEAR(dg.contacts[0].counter_radius, 1 / (2 / 15.544e-3 + cos0 / 58.30843e-3), 1e-9);
  EXPECT_NEAR(dg.contacts[1].counter_radius, 1 / (2 / 15.544e-3 - cos0 / 73.69157e-3), 1e-9);
  // At the bottom of the defect the roller's 1/7.772 mm loses the defect's a²/b = 1/20 mm: a
  // more conforming, stiffer contact at both races.
  for (int c = 0; c < 2; ++c) {
    ContactCurvatures curv = c == 0 ? InnerContactCurvatures(g) : OuterContactCurvatures(g);
    curv.body_a_x = 2 / 15.544e-3 - 1 / 20e-3;
    const double expected =
        CalcPointContact(curv, EffectiveModulus({}, {}), ContactModel::kHamrockBrewe).stiffness;
    EXPECT_NEAR(dg.contacts[c].contact_stiffness.front(), expected, 1e-12 * expected);
  }
  EXPECT_GT(dg.contacts[0].contact_stiffness.front(), CalcContactStiffness(g).inner.stiffness);
  EXPECT_TRUE(dg.warnings.empty());
}

TEST(RollerDefectGeometry, RefusesADefectTheRaceCannotFollow) {
  // a²/b = 8 mm < 8.687 mm: the outer race would have to be more curved than it is to reach the
  // bottom of the dip (ρx ≤ 0 at the outer contact).
  Defect d = RollerDefect();
  d.shape = EllipticalConcavity{.semi_axis_a = 4e-3, .semi_axis_b = 2e-3, .depth = 0.02e-3};
  try {
    CalcDefectGeometry(d, Bearing22216EK());
    ADD_FAILURE() << "accepted a²/b = 8 mm on a roller";
  } catch (const InvalidParameter& error) {
    EXPECT_EQ(error.parameter(), "min_curvature_radius");
  }
}

TEST(RollerDefectForce, MatchesTheScalarSecondMethodAcrossBothStrikes) {
  BearingSetup setup;
  setup.defects = {RollerDefect(0.1)};
  const BearingForceModel model(setup);
  const BearingForceModel healthy(BearingSetup{});
  const Eigen::Vector3d e(1e-6, kPaperDisplacementY, 0.5e-6);
  const BearingGeometry& g = setup.geometry;
  // χ = 0.1 + SpinAngle: the outer strike at χ = 0, the inner at χ = π; the spin turns 9.48 rad
  // per rad of cage, so a strike lasts a few mrad of cage angle around these.
  const double per_cage = -SpinAngle(g, 1.0);
  int changed = 0, checked = 0;
  for (double target : {0.0, pi}) {
    // χ(θ) = 0.1 − per_cage θ = target − 2π n, for the θ nearest the bottom of the load zone.
    const double n = std::round((per_cage * kCageAtBottom - 0.1 + target) / (2 * pi));
    const double cage0 = (0.1 - target + 2 * pi * n) / per_cage;
    for (int k = -30; k <= 30; ++k) {
      const BearingPose pose{.cage_angle = cage0 + k * 0.0006};
      const Eigen::Vector3d expected = ScalarForceWithRollerDefect(setup, e, pose);
      const Eigen::Vector3d f = model.CalcForce(e, pose);
      EXPECT_LT((f - expected).norm(), kTableInterpolation * expected.norm()) << pose.cage_angle;
      if ((f - healthy.CalcForce(e, pose)).norm() > 1) ++changed;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 122);
  EXPECT_GT(changed, 40);  // both strikes acted
}

TEST(RollerDefectForce, TheRollerDropsByTheDepthWhenItsDefectFacesARace) {
  BearingSetup setup;
  setup.defects = {RollerDefect(0)};  // facing the outer race at t = 0
  const BearingForceModel model(setup);
  const BearingForceModel healthy(BearingSetup{});
  const Eigen::Vector3d e(0, kPaperDisplacementY, 0);
  const BearingGeometry& g = setup.geometry;
  // Cage at the bottom with the defect at the outer contact (χ = 0) and at the inner (χ = π):
  // SpinAngle(θ) = −2π n and −π (mod 2π), solved for the θ nearest kCageAtBottom.
  const double per_cage = -SpinAngle(g, 1.0);
  for (double chi : {0.0, pi}) {
    const double n = std::round((kCageAtBottom * per_cage - chi) / (2 * pi));
    const BearingPose pose{.cage_angle = (2 * pi * n + chi) / per_cage};
    RollerLoads with, without;
    model.CalcForce(e, pose, &with);
    healthy.CalcForce(e, pose, &without);
    EXPECT_GT(without.load(16), 1000.0);  // in the load zone, ~12 µm compressed
    EXPECT_NEAR(with.deflection(16), without.deflection(16) - 0.05e-3, kDeflectionRounding);
    EXPECT_EQ(with.load(16), 0.0);  // the 50 µm dip is deeper than the compression
    EXPECT_EQ(with.load(15), without.load(15));
    EXPECT_EQ(with.load(21 + 16), without.load(21 + 16));  // row 2's roller 16 is healthy
  }
}

// The instants at which the defect of RollerDefect(χ0) faces a race, from the kinematics alone:
// χ(t) = χ0 − 2π BSF t (the roller spins clockwise at BSF relative to the cage for an inner ring
// turning counter-clockwise) crosses a multiple of π.
std::vector<double> StrikeInstants(double chi0, double bsf_hz, double duration) {
  std::vector<double> t;
  for (int n = -1000; n <= 1000; ++n) {
    const double instant = (chi0 - n * pi) / (2 * pi * bsf_hz);
    if (instant >= 0 && instant < duration) t.push_back(instant);
  }
  std::sort(t.begin(), t.end());
  return t;
}

TEST(RollerDefectProfile, StrikesAtTheInstantsTheKinematicsPredict) {
  ForceProfileSpec spec;
  spec.speeds.inner = kPaperShaftSpeed;
  spec.displacement = {0, kPaperDisplacementY, 0};
  spec.duration = 0.2;
  spec.sample_rate = 50000;
  spec.keep_roller_loads = true;
  ForceProfileSpec healthy_spec = spec;
  spec.bearing.defects = {RollerDefect(0.7)};
  const ForceProfile p = CalcForceProfile(spec);
  const ForceProfile healthy = CalcForceProfile(healthy_spec);
  const CharacteristicFrequencies f = p.frequencies;
  const std::vector<double> strikes = StrikeInstants(0.7, f.bsf_hz, spec.duration);
  ASSERT_EQ(strikes.size(), 21u);  // 2 × 52.35 Hz × 0.2 s = 20.9
  // A strike lasts while |s| < w/2: (w/2)/(d_r/2) rad of spin, 0.55 ms at 2π BSF = 329 rad/s.
  const double half_strike = (2.821347e-3 / 2) / 7.772e-3 / (2 * pi * f.bsf_hz);
  const double sample = 1 / spec.sample_rate;
  const double cage_speed = 2 * pi * f.ftf_hz;
  int struck_in_zone = 0;
  for (int i = 0; i < p.sample_count; ++i) {
    const double t = i * sample;
    const bool changed = p.roller_loads(i, 16) != healthy.roller_loads(i, 16);
    const auto nearest = std::min_element(strikes.begin(), strikes.end(), [t](double x, double y) {
      return std::abs(x - t) < std::abs(y - t);
    });
    const bool during_strike = std::abs(*nearest - t) <= half_strike + sample;
    if (changed) {
      EXPECT_TRUE(during_strike) << "roller 16 changed at t = " << t;
    }
    // The roller is at β(t) = 2π·16/21 + ω_c t; within ±40° of the bottom it carries load, and
    // a sample within a quarter strike of a predicted instant must show the defect.
    const double beta = std::remainder(2 * pi * 16 / 21 + cage_speed * t - 270 * kDeg, 2 * pi);
    if (std::abs(beta) < 40 * kDeg && std::abs(*nearest - t) < 0.25 * half_strike) {
      EXPECT_TRUE(changed) << "no strike at t = " << t << " (predicted " << *nearest << ")";
      EXPECT_LT(p.roller_loads(i, 16), healthy.roller_loads(i, 16));
      ++struck_in_zone;
    }
  }
  EXPECT_GT(struck_in_zone, 10);
  // Every other roller is untouched.
  EXPECT_TRUE((p.roller_loads.col(15).array() == healthy.roller_loads.col(15).array()).all());
}

TEST(RollerDefectProfile, ADefectOnTheUnloadedRowChangesNothing) {
  // An axial push e_z = 0.2 mm compresses row 2 by e_z sin φ0 − c_d/2 ≈ 8 µm and opens row 1's
  // clearance: a roller of row 1 never touches both races, so its defect can take nothing away.
  ForceProfileSpec spec;
  spec.speeds.inner = kPaperShaftSpeed;
  spec.displacement = {0, 0, 0.2e-3};
  spec.duration = 0.5;
  spec.sample_rate = 10000;
  const ForceProfile healthy = CalcForceProfile(spec);
  spec.bearing.defects = {RollerDefect(0.3, 4)};
  const ForceProfile p = CalcForceProfile(spec);
  ASSERT_GT(std::abs(healthy.fz.mean()), 1000.0);  // row 2 does carry load
  EXPECT_TRUE((p.fx == healthy.fx).all());
  EXPECT_TRUE((p.fy == healthy.fy).all());
  EXPECT_TRUE((p.fz == healthy.fz).all());
  // The same defect on row 2 does change it: the limit case is not vacuous.
  spec.bearing.defects[0].rows = DefectRows::kRow2;
  EXPECT_FALSE((CalcForceProfile(spec).fz == healthy.fz).all());
}

TEST(RollerDefectProfile, SpectrumShowsTwiceTheSpinFrequencyWithCageSidebands) {
  ForceProfileSpec spec;
  spec.speeds.inner = kPaperShaftSpeed;
  spec.displacement = {0, kPaperDisplacementY, 0};
  spec.duration = 4;  // 0.25 Hz bins: the 5.52 Hz cage sidebands are 22 bins apart
  spec.sample_rate = 10000;
  const ForceProfile healthy = CalcForceProfile(spec);
  spec.bearing.defects = {RollerDefect(0.3)};
  const ForceProfile p = CalcForceProfile(spec);
  const auto spectrum = [](const ForceProfile& profile) {
    return CalcAmplitudeSpectrum(std::span<const double>(profile.fy.data(), profile.fy.size()),
                                 profile.sample_rate, Window::kHann);
  };
  const Spectrum s = spectrum(p), h = spectrum(healthy);
  const double bsf = p.frequencies.bsf_hz, ftf = p.frequencies.ftf_hz;
  // The lines 2 BSF + k FTF stand above the healthy spectrum and above the midpoints between
  // them (where an impulse train at 2 BSF modulated at FTF has nothing). 2 BSF + 2 FTF =
  // 115.74 Hz is within a bin of the healthy bearing's own BPFO = 21 FTF: left out.
  for (int k = -3; k <= 1; ++k) {
    const double line = 2 * bsf + k * ftf;
    const double at_line = AmplitudeAt(s, line);
    EXPECT_GT(at_line, 10 * AmplitudeAt(h, line)) << k;
    EXPECT_GT(at_line, 3 * AmplitudeAt(s, line + 0.5 * ftf, 0)) << k;
    EXPECT_GT(at_line, 1.0) << k;  // newtons: a roller losing ~1.8 kN for 1 ms in 10
  }
}

}  // namespace
}  // namespace srblab::engine
