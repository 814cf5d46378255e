// The operating clearance (docs/MODEL.md §9): fits against Lamé's thick cylinders written out,
// the catalogue's drive-up, the ring temperatures, the preload bound and the preloaded bearing.
#include "srblab/engine/mounting.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "srblab/engine/bearing_force.h"
#include "srblab/engine/equilibrium.h"
#include "srblab/engine/errors.h"

namespace srblab::engine {
namespace {

// The fit formulas are closed forms evaluated once: rounding, ~1e-16 relative, allow 1e4×.
constexpr double kClosedForm = 1e-12;  // relative
// δ = A − (r_out + r_in − d_r) loses ~5 digits (docs/MODEL.md §4): forces agree to ~1e-12.
constexpr double kForceRounding = 1e-10;  // relative

const double kE = 206e9, kNu = 0.3;

// Lamé's thick cylinders with both Poisson terms kept (they cancel for one material): the radial
// displacement of radius r of a cylinder a ≤ r ≤ b under inner pressure p_a and outer p_b
// (Timoshenko, Strength of Materials II, §44),
//   u(r) = [(p_a a² − p_b b²) (1 − ν) r + (p_a − p_b) a² b² (1 + ν) / r] / (E (b² − a²)).
double LameDisplacement(double a, double b, double p_a, double p_b, double r) {
  return ((p_a * a * a - p_b * b * b) * (1 - kNu) * r +
          (p_a - p_b) * a * a * b * b * (1 + kNu) / r) /
         (kE * (b * b - a * a));
}

// Raceway growth of a ring (bore ring_in, raceway ring_out) pressed by interference i onto a shaft
// (bore shaft_in): the contact pressure p closes the gap, u_ring(a) − u_shaft(a) = i/2.
double ShaftFitByLame(double shaft_in, double ring_in, double ring_out, double i) {
  const double a = ring_in / 2;
  const double per_pressure =
      LameDisplacement(a, ring_out / 2, 1, 0, a) - LameDisplacement(shaft_in / 2, a, 0, 1, a);
  const double p = i / 2 / per_pressure;
  return 2 * LameDisplacement(a, ring_out / 2, p, 0, ring_out / 2);
}

// Raceway shrinkage of an outer ring (raceway ring_in, outer diameter ring_out) in a housing of
// outer diameter housing_out.
double HousingFitByLame(double ring_in, double ring_out, double housing_out, double i) {
  const double b = ring_out / 2;
  const double per_pressure =
      LameDisplacement(b, housing_out / 2, 1, 0, b) - LameDisplacement(ring_in / 2, b, 0, 1, b);
  const double p = i / 2 / per_pressure;
  return -2 * LameDisplacement(ring_in / 2, b, 0, p, ring_in / 2);
}

// 22216-EK: d = 80 mm, D = 140 mm, d_m = 110 mm, d_r cos φ0 = 15.383 mm.
const double kCos0 = std::cos(8.25 * M_PI / 180);
const double kInnerRaceway = 110e-3 - 15.544e-3 * kCos0;  // 94.617 mm
const double kOuterRaceway = 110e-3 + 15.544e-3 * kCos0;  // 125.383 mm

OperatingClearance ClearanceOf(const Mounting& m, const BearingGeometry& g = Bearing22216EK()) {
  return CalcOperatingClearance(g, m, CalcContactStiffness(g));
}

TEST(OperatingClearance, RingSectionsLieBetweenBoreAndOuterDiameter) {
  const BearingGeometry g = Bearing22216EK();
  EXPECT_NEAR(InnerRingRacewayDiameter(g), kInnerRaceway, 1e-15);
  EXPECT_NEAR(OuterRingRacewayDiameter(g), kOuterRaceway, 1e-15);
}

TEST(OperatingClearance, ShaftFitsFollowLamesThickCylinders) {
  for (double shaft_bore : {0.0, 40e-3, 70e-3}) {
    const Mounting m{.shaft_interference = 30e-6, .shaft_bore = shaft_bore};
    const OperatingClearance c = ClearanceOf(m);
    const double expected = ShaftFitByLame(shaft_bore, 80e-3, kInnerRaceway, 30e-6);
    EXPECT_NEAR(c.shaft_fit, expected, kClosedForm * expected) << shaft_bore;
    EXPECT_NEAR(c.operating, 41e-6 - expected, kClosedForm * 41e-6);
  }
  // A solid shaft passes on d/D_i = 84.55 % of the interference (25.365 µm of 30).
  EXPECT_NEAR(ClearanceOf({.shaft_interference = 30e-6}).shaft_fit, 30e-6 * 80e-3 / kInnerRaceway,
              kClosedForm * 30e-6);
}

TEST(OperatingClearance, HousingFitsFollowLamesThickCylinders) {
  for (double housing : {160e-3, 200e-3, 400e-3}) {
    const Mounting m{.housing_interference = 20e-6, .housing_outer_diameter = housing};
    const double expected = HousingFitByLame(kOuterRaceway, 140e-3, housing, 20e-6);
    EXPECT_NEAR(ClearanceOf(m).housing_fit, expected, kClosedForm * expected) << housing;
  }
  // A housing much larger than the ring: D_o/D of the interference (89.56 %); Lamé tends to it.
  const double rigid = ClearanceOf({.housing_interference = 20e-6}).housing_fit;
  EXPECT_NEAR(rigid, 20e-6 * kOuterRaceway / 140e-3, kClosedForm * 20e-6);
  EXPECT_NEAR(HousingFitByLame(kOuterRaceway, 140e-3, 1e4, 20e-6), rigid, 1e-9 * rigid);
}

TEST(OperatingClearance, DriveUpFollowsTheCataloguesTable) {
  // SKF's drive-up data for bores over 80 up to 100 mm: 0.66–0.79 mm of drive-up on a 1:12 taper
  // take 0.040–0.050 mm of radial internal clearance.
  EXPECT_GE(ClearanceOf({.sleeve_drive_up = 0.66e-3}).drive_up, 0.040e-3);
  EXPECT_LE(ClearanceOf({.sleeve_drive_up = 0.66e-3}).drive_up, 0.050e-3);
  EXPECT_GE(ClearanceOf({.sleeve_drive_up = 0.79e-3}).drive_up, 0.040e-3);
  EXPECT_LE(ClearanceOf({.sleeve_drive_up = 0.79e-3}).drive_up, 0.050e-3);
  EXPECT_NEAR(ClearanceOf({.sleeve_drive_up = 0.8e-3}).operating, 41e-6 - 0.05e-3, 1e-18);
}

TEST(OperatingClearance, AWarmerInnerRingTakesClearanceByItsExpansion) {
  // α ΔT D_i = 12e-6 /K · 10 K · 94.617 mm = 11.354 µm; a colder inner ring gives it back.
  EXPECT_NEAR(ClearanceOf({.ring_temperature_difference = 10}).thermal, 12e-6 * 10 * kInnerRaceway,
              kClosedForm * 11e-6);
  EXPECT_NEAR(ClearanceOf({.ring_temperature_difference = -10}).operating,
              41e-6 + 12e-6 * 10 * kInnerRaceway, kClosedForm * 41e-6);
}

TEST(OperatingClearance, TheEffectsAddUp) {
  const Mounting m{
      .housing_interference = 10e-6, .sleeve_drive_up = 0.4e-3, .ring_temperature_difference = 5};
  const OperatingClearance c = ClearanceOf(m);
  EXPECT_NEAR(c.operating, 41e-6 - c.housing_fit - c.drive_up - c.thermal, 1e-20);
  EXPECT_GT(c.housing_fit, 0);
  EXPECT_GT(c.thermal, 0);
}

TEST(PreloadBound, IsTheClearanceWhosePreloadReachesTheStaticLimitAtZeroLoad) {
  const BearingGeometry g = Bearing22216EK();
  const ContactStiffness s = CalcContactStiffness(g);
  const double e_eff = EffectiveModulus(g.roller_material, g.ring_material);
  const double c_min = CalcMinimumClearance(g, s);
  // At zero load every roller is compressed by −c/2 and carries k_tot (−c/2)^1.5.
  const double q = s.total * std::pow(-c_min / 2, 1.5);
  const double peak = std::max(CalcRollerContactPressure(s.inner, e_eff, q, g.roller_length),
                               CalcRollerContactPressure(s.outer, e_eff, q, g.roller_length));
  EXPECT_NEAR(peak, kIso76RollerPressureLimit, 1e-9 * kIso76RollerPressureLimit);
  // For 22216-EK the truncated line contact sets it: about −0.21 mm.
  EXPECT_LT(c_min, -0.15e-3);
  EXPECT_GT(c_min, -0.3e-3);
  EXPECT_GT(q, CalcTruncationLoad(s.inner, e_eff, g.roller_length));

  BearingSetup setup;
  setup.geometry.diametral_clearance = c_min * 0.999;
  EXPECT_NO_THROW(ValidateBearingSetup(setup));
  setup.geometry.diametral_clearance = c_min * 1.001;
  try {
    ValidateBearingSetup(setup);
    ADD_FAILURE() << "accepted a preload beyond the bound";
  } catch (const InvalidParameter& e) {
    EXPECT_EQ(e.parameter(), "geometry.diametral_clearance");
  }
  // Through mounting the same bound names the mounting.
  setup.geometry.diametral_clearance = 0;
  setup.mounting.sleeve_drive_up = -c_min * 1.001 * 16;
  try {
    ValidateBearingSetup(setup);
    ADD_FAILURE() << "accepted a drive-up beyond the bound";
  } catch (const InvalidParameter& e) {
    EXPECT_EQ(e.parameter(), "mounting");
  }
}

TEST(PreloadedBearing, AtZeroLoadSitsCentredWithEveryRollerCompressedByHalfThePreload) {
  BearingSetup setup;
  setup.geometry.diametral_clearance = -20e-6;
  const BearingForceModel model(setup);
  const EquilibriumResult r = SolveStaticEquilibrium(model, Eigen::Vector3d::Zero());
  EXPECT_EQ(r.status, EquilibriumStatus::kConverged);
  EXPECT_EQ(r.displacement, Eigen::Vector3d::Zero());
  const double q = model.contact_stiffness().total * std::pow(10e-6, 1.5);
  for (int k = 0; k < model.roller_count(); ++k) {
    EXPECT_NEAR(r.rollers.load(k), q, kForceRounding * q) << k;
    EXPECT_NEAR(r.rollers.deflection(k), 10e-6, 1e-15) << k;
  }
  EXPECT_LT(r.bearing_force.norm(), kForceRounding * q * model.roller_count());
  // Every roller works: the radial stiffness is far above the clearance bearing's at a light
  // load, where only a few rollers carry it.
  const BearingForceModel loose{BearingSetup{}};
  const EquilibriumResult light = SolveStaticEquilibrium(loose, {0, -500, 0});
  EXPECT_GT(r.stiffness(1, 1), 2 * light.stiffness(1, 1));
}

TEST(PreloadedBearing, MountingGivesTheSameModelAsItsOperatingClearance) {
  BearingSetup mounted, equivalent;
  mounted.mounting = {.shaft_interference = 40e-6, .ring_temperature_difference = 8};
  const BearingForceModel model(mounted);
  const double c_op = model.operating_clearance().operating;
  EXPECT_LT(c_op, 41e-6 - 40e-6 * 0.8);
  equivalent.geometry.diametral_clearance = c_op;
  const BearingForceModel reference(equivalent);
  for (const Eigen::Vector3d& e :
       {Eigen::Vector3d(0, -20e-6, 0), Eigen::Vector3d(3e-6, -8e-6, 9e-6)}) {
    const Eigen::Vector3d f = model.CalcForce(e, {.cage_angle = 0.1});
    const Eigen::Vector3d expected = reference.CalcForce(e, {.cage_angle = 0.1});
    EXPECT_LT((f - expected).norm(), kForceRounding * expected.norm());
  }
}

TEST(Mounting, RefusesWhatNoMountingIsNamingTheField) {
  const auto refusal = [](const Mounting& m) {
    BearingSetup setup;
    setup.mounting = m;
    try {
      ValidateBearingSetup(setup);
    } catch (const InvalidParameter& e) {
      return e.parameter();
    }
    return std::string("accepted");
  };
  EXPECT_EQ(refusal({.shaft_interference = -1e-6}), "mounting.shaft_interference");
  EXPECT_EQ(refusal({.shaft_bore = 80e-3}), "mounting.shaft_bore");
  EXPECT_EQ(refusal({.housing_outer_diameter = 140e-3}), "mounting.housing_outer_diameter");
  EXPECT_EQ(refusal({.shaft_interference = 5e-6, .sleeve_drive_up = 0.3e-3}),
            "mounting.sleeve_drive_up");
  EXPECT_EQ(refusal({.ring_temperature_difference = 250}), "mounting.ring_temperature_difference");
  EXPECT_EQ(refusal({.sleeve_drive_up = std::nan("")}), "mounting.sleeve_drive_up");
  EXPECT_EQ(refusal({.sleeve_drive_up = 0.5e-3}), "accepted");
}

}  // namespace
}  // namespace srblab::engine
