// Speed effects (docs/MODEL.md §11): the centrifugal roller force, its closed forms, the paper's
// model as its zero-speed limit, and the roller that settles with separate contact angles.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "srblab/engine/bearing_force.h"
#include "srblab/engine/equilibrium.h"
#include "srblab/engine/kinematics.h"

namespace srblab::engine {
namespace {

using std::numbers::pi;

constexpr double kPaperDisplacementY = -32.4e-6;  // m
// Simpson's rule on 2000 intervals of a smooth barrel profile: error ~h⁴, far below 1e-12.
constexpr double kQuadrature = 1e-12;  // relative
// δ = A − (r_out + r_in − d_r) loses ~5 digits to cancellation, and each roller's loads come
// from a Newton solve stopped at rounding: forces and loads agree to ~1e-12 of their size.
constexpr double kSolveRounding = 1e-9;  // relative
// A central difference with step h on loads ∝ δ^1.5: truncation ~h²/δ² ≈ 1e-6 (h = 1e-9 m,
// δ ≈ 10 µm), rounding ~1e-12 · F / h ≈ 1e-6 of the stiffness.
constexpr double kFiniteDifference = 1e-4;  // relative

RingSpeeds AtRpm(double rpm) { return {.inner = rpm * 2 * pi / 60, .outer = 0}; }

// The barrel's volume by Simpson's rule on its profile ρ(y) = d_r/2 − (r_r − sqrt(r_r² − y²)).
double BarrelVolumeBySimpson(const BearingGeometry& g) {
  const int n = 2000;
  const double h = g.roller_length / n, r = g.roller_contour_radius;
  double sum = 0;
  for (int i = 0; i <= n; ++i) {
    const double y = -g.roller_length / 2 + i * h;
    const double rho = g.roller_diameter / 2 - (r - std::sqrt(r * r - y * y));
    sum += (i == 0 || i == n ? 1 : (i % 2 ? 4 : 2)) * pi * rho * rho;
  }
  return sum * h / 3;
}

BearingSetup WithCentrifugal(bool separate = false) {
  BearingSetup setup;
  setup.speed_effects = {.centrifugal = true, .separate_contact_angles = separate};
  return setup;
}

TEST(RollerMass, IsTheBarrelsVolumeTimesItsDensity) {
  const BearingGeometry g = Bearing22216EK();
  const double expected = g.roller_material.density * BarrelVolumeBySimpson(g);
  EXPECT_NEAR(RollerMass(g), expected, kQuadrature * expected);
  // 22216-EK: l = 13.2 mm of a 15.544 mm roller crowned to 61.49 mm: 19.1 g, 3 % under the
  // cylinder's ρ π d_r²/4 l = 19.66 g.
  EXPECT_NEAR(RollerMass(g), 0.0191, 0.0005);
  // A flat crown R = 10 m: the cylinder less, to first order in l²/R, the crown's sagitta
  // y²/(2R) over the length, a fraction l² / (6 R d_r) = 1.87e-4 of the cylinder.
  BearingGeometry flat = g;
  flat.roller_contour_radius = 10;
  const double cylinder =
      g.roller_material.density * pi / 4 * g.roller_diameter * g.roller_diameter * g.roller_length;
  const double deficit = g.roller_length * g.roller_length / (6 * 10 * g.roller_diameter);
  EXPECT_NEAR(1 - RollerMass(flat) / cylinder, deficit, 0.01 * deficit);
}

TEST(CentrifugalForce, IsRollerMassTimesCageSpeedSquaredTimesPitchRadius) {
  const BearingGeometry g = Bearing22216EK();
  for (double rpm : {750.0, 3000.0, 10000.0}) {
    const BearingForceModel model(WithCentrifugal(), AtRpm(rpm));
    const double cage = 2 * pi * CalcCharacteristicFrequencies(g, AtRpm(rpm)).ftf_hz;
    const double expected =
        g.roller_material.density * BarrelVolumeBySimpson(g) * cage * cage * g.pitch_diameter / 2;
    EXPECT_NEAR(model.centrifugal_force(), expected, kQuadrature * expected) << rpm;
  }
  // Off by default, whatever the speed.
  EXPECT_EQ(BearingForceModel(BearingSetup{}, AtRpm(10000)).centrifugal_force(), 0);
}

TEST(CentrifugalForce, UnloadedBearingAtSpeedPressesEveryRollerOnTheOuterRaceOnly) {
  // At e = 0 every roller lies in its clearance; along its line of centres (contact angle φ0)
  // the outer race carries F_c cos φ0 and is compressed by (F_c cos φ0 / k_out)^(2/3).
  const BearingForceModel model(WithCentrifugal(), AtRpm(10000));
  RollerLoads rollers;
  const Eigen::Vector3d f = model.CalcForce(Eigen::Vector3d::Zero(), {}, &rollers);
  const double along = model.centrifugal_force() * std::cos(8.25 * pi / 180);
  const double deflection = std::pow(along / model.contact_stiffness().outer.stiffness, 2.0 / 3.0);
  ASSERT_GT(model.centrifugal_force(), 250.0);  // 19 g at 4400 rpm of cage on a 66 mm radius
  EXPECT_EQ(f, Eigen::Vector3d::Zero());
  for (int k = 0; k < model.roller_count(); ++k) {
    EXPECT_EQ(rollers.load(k), 0) << k;
    EXPECT_NEAR(rollers.outer_load(k), along, kSolveRounding * along) << k;
    EXPECT_NEAR(rollers.outer_deflection(k), deflection, kSolveRounding * deflection) << k;
    // The gap to the inner race grows by what the outer contact takes: −c_d/2 − δ_out.
    EXPECT_NEAR(rollers.deflection(k), -20.5e-6, 1e-15) << k;
  }
}

TEST(CentrifugalForce, LoadedRollersSplitTheApproachBetweenTheirContacts) {
  const BearingForceModel model(WithCentrifugal(), AtRpm(6000));
  const BearingForceModel paper{BearingSetup{}};
  const Eigen::Vector3d e(0, kPaperDisplacementY, 2e-6);
  RollerLoads rollers, without;
  model.CalcForce(e, {.cage_angle = 0.05}, &rollers);
  paper.CalcForce(e, {.cage_angle = 0.05}, &without);
  const double k_in = model.contact_stiffness().inner.stiffness;
  const double k_out = model.contact_stiffness().outer.stiffness;
  int loaded = 0;
  for (int k = 0; k < model.roller_count(); ++k) {
    if (!(rollers.load(k) > 0)) continue;
    ++loaded;
    // The approach is the geometry's (the paper's δ) and splits as the two Hertz laws say.
    EXPECT_NEAR(rollers.deflection(k), without.deflection(k), 1e-15) << k;
    const double split = std::pow(rollers.load(k) / k_in, 2.0 / 3.0) +
                         std::pow(rollers.outer_load(k) / k_out, 2.0 / 3.0);
    EXPECT_NEAR(split, without.deflection(k), kSolveRounding * without.deflection(k)) << k;
    EXPECT_NEAR(rollers.outer_load(k) - rollers.load(k),
                model.centrifugal_force() * std::cos(without.contact_angle(k)),
                kSolveRounding * rollers.outer_load(k))
        << k;
    EXPECT_LT(rollers.load(k), without.load(k));  // the inner contact gives up some of it
  }
  EXPECT_GE(loaded, 10);
}

TEST(CentrifugalForce, AtZeroSpeedBothModelsAreThePapers) {
  const Eigen::Vector3d e(1e-6, kPaperDisplacementY, 3e-6);
  const BearingForceModel paper{BearingSetup{}};
  for (bool separate : {false, true}) {
    const BearingForceModel model(WithCentrifugal(separate), AtRpm(0));
    for (double cage : {0.0, 0.1, 0.2}) {
      RollerLoads a, b;
      const Eigen::Vector3d f = model.CalcForce(e, {.cage_angle = cage}, &a);
      const Eigen::Vector3d expected = paper.CalcForce(e, {.cage_angle = cage}, &b);
      EXPECT_LT((f - expected).norm(), kSolveRounding * expected.norm()) << separate;
      for (int k = 0; k < model.roller_count(); ++k) {
        EXPECT_NEAR(a.load(k), b.load(k), kSolveRounding * b.load.maxCoeff()) << k;
        EXPECT_NEAR(a.contact_angle(k), b.contact_angle(k), 1e-9) << k;
      }
    }
  }
}

TEST(CentrifugalForce, AtThePapersSpeedItMovesTheForceByLessThanAThousandth) {
  // F_c = 1.56 N at 750 rpm against roller loads of ~1.8 kN: why it is off by default and why
  // the paper could leave it out.
  const Eigen::Vector3d e(0, kPaperDisplacementY, 0);
  const Eigen::Vector3d f = BearingForceModel(WithCentrifugal(), AtRpm(750)).CalcForce(e, {});
  const Eigen::Vector3d paper = BearingForceModel(BearingSetup{}).CalcForce(e, {});
  EXPECT_LT((f - paper).norm(), 1e-3 * paper.norm());
  EXPECT_GT((f - paper).norm(), 1e-6 * paper.norm());
}

TEST(SeparateContactAngles, EachRollerBalancesItsForcesAndSitsBetweenItsRaces) {
  // Under an axial push at 10 000 rpm. n_o (ρ_o + δ_o) runs from O to the roller's centre and
  // n_i (ρ_i + δ_i) from there to I = (δr, δz): their sum is I, and the roller is in equilibrium.
  BearingSetup setup = WithCentrifugal(true);
  const BearingForceModel model(setup, AtRpm(10000));
  const BearingGeometry& g = setup.geometry;
  const Eigen::Vector3d e(0, -10e-6, 40e-6);
  RollerLoads rollers;
  model.CalcForce(e, {}, &rollers);
  const double a0 = CurvatureCentreDistance(g), rho_o = g.outer_race_radius - g.roller_diameter / 2,
               rho_i = g.inner_race_radius - g.roller_diameter / 2, fc = model.centrifugal_force();
  int differing = 0;
  for (int k = 0; k < model.roller_count(); ++k) {
    const int row = k / g.rollers_per_row;
    const double beta = rollers.angle(k);
    const Eigen::Vector2d centre(a0 * std::cos(g.contact_angle) + e.y() * std::sin(beta),
                                 RowSign(row) * a0 * std::sin(g.contact_angle) + e.z());
    const double ao = rollers.outer_contact_angle(k), ai = rollers.contact_angle(k);
    const Eigen::Vector2d n_o(std::cos(ao), std::sin(ao)), n_i(std::cos(ai), std::sin(ai));
    const double inner_deflection = rollers.deflection(k) - rollers.outer_deflection(k);
    const Eigen::Vector2d reached =
        n_o * (rho_o + rollers.outer_deflection(k)) + n_i * (rho_i + inner_deflection);
    EXPECT_LT((reached - centre).norm(), 1e-13) << k;
    const Eigen::Vector2d balance =
        rollers.load(k) * n_i - rollers.outer_load(k) * n_o + fc * Eigen::Vector2d::UnitX();
    EXPECT_LT(balance.norm(), kSolveRounding * (rollers.outer_load(k) + fc)) << k;
    // Centrifugal force turns the outer contact towards the radial plane, the inner away from
    // it (as in an angular-contact ball bearing at speed, Harris §3).
    if (rollers.load(k) > 0 && std::abs(ai) > std::abs(ao) + 1e-4) ++differing;
  }
  EXPECT_EQ(differing, model.roller_count());
}

TEST(SeparateContactAngles, RadialContactsNeedNoSeparateAngle) {
  // A single-row bearing with φ0 = 0 and no axial load has every line of centres radial: F_c
  // acts along it and the roller has no reason to leave it.
  BearingSetup shared = WithCentrifugal(false), separate = WithCentrifugal(true);
  for (BearingSetup* s : {&shared, &separate}) {
    s->geometry.rows = 1;
    s->geometry.contact_angle = 0;
  }
  const BearingForceModel a(shared, AtRpm(8000)), b(separate, AtRpm(8000));
  const Eigen::Vector3d e(2e-6, -25e-6, 0);
  const Eigen::Vector3d fa = a.CalcForce(e, {.cage_angle = 0.3});
  EXPECT_LT((b.CalcForce(e, {.cage_angle = 0.3}) - fa).norm(), kSolveRounding * fa.norm());
}

class SpeedJacobian : public ::testing::TestWithParam<bool> {};

TEST_P(SpeedJacobian, MatchesCentralDifferencesOfTheForce) {
  const BearingForceModel model(WithCentrifugal(GetParam()), AtRpm(8000));
  const Eigen::Vector3d e(3e-6, -30e-6, 15e-6);
  const BearingPose pose{.cage_angle = 0.07};
  Eigen::Matrix3d jacobian;
  const Eigen::Vector3d f = model.CalcForceAndJacobian(e, pose, &jacobian);
  EXPECT_LT((f - model.CalcForce(e, pose)).norm(), kSolveRounding * f.norm());
  constexpr double kStep = 1e-9;  // m
  for (int c = 0; c < 3; ++c) {
    const Eigen::Vector3d h = Eigen::Vector3d::Unit(c) * kStep;
    const Eigen::Vector3d column =
        (model.CalcForce(e + h, pose) - model.CalcForce(e - h, pose)) / (2 * kStep);
    EXPECT_LT((jacobian.col(c) - column).norm(), kFiniteDifference * jacobian.norm()) << c;
  }
}

INSTANTIATE_TEST_SUITE_P(SharedAndSeparate, SpeedJacobian, ::testing::Bool());

TEST(CentrifugalForce, StaticEquilibriumAtSpeedBalancesTheLoad) {
  for (bool separate : {false, true}) {
    const BearingForceModel model(WithCentrifugal(separate), AtRpm(8000));
    const Eigen::Vector3d w(0, -8000, 1000);
    const EquilibriumResult r = SolveStaticEquilibrium(model, w);
    ASSERT_EQ(r.status, EquilibriumStatus::kConverged) << r.message;
    EXPECT_LT((model.CalcForce(r.displacement, {}) + w).norm(), 1e-8 * w.norm());
    // The outer contacts carry the load plus F_c, the inner ones the load.
    EXPECT_GT(r.rollers.outer_load.maxCoeff(), r.rollers.load.maxCoeff());
  }
}

}  // namespace
}  // namespace srblab::engine
