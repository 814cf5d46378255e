// Roller length and contact truncation (docs/MODEL.md §10): the ellipse against the roller, the
// line contact beyond, the static capacity on the same geometry, and the warning that says so.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

#include "srblab/engine/contact.h"
#include "srblab/engine/equilibrium.h"

namespace srblab::engine {
namespace {

using std::numbers::pi;

// Closed forms evaluated once: rounding.
constexpr double kClosedForm = 1e-12;  // relative

TEST(ContactEllipse, SemiAxesAreHarrisAndGiveThePeakPressure) {
  const BearingGeometry g = Bearing22216EK();
  const ContactStiffness s = CalcContactStiffness(g);
  const double e_eff = EffectiveModulus(g.roller_material, g.ring_material);
  const double q = 2000;
  const ContactEllipse e = CalcContactEllipse(s.inner, e_eff, q);
  // a³ = 6 κ² ℰ Q R / (π E'), b³ = 6 ℰ Q R / (π κ E'), R = 1/Σρ: a/b = κ and a b² = 6 ℰ Q R/(π E').
  EXPECT_NEAR(e.semi_axis_along_roller / e.semi_axis_rolling, s.inner.ellipticity,
              kClosedForm * s.inner.ellipticity);
  const double ab2 = e.semi_axis_along_roller * e.semi_axis_rolling * e.semi_axis_rolling;
  const double expected = 6 * s.inner.elliptic_second * q / (pi * e_eff * s.inner.curvature_sum);
  EXPECT_NEAR(ab2, expected, kClosedForm * expected);
  EXPECT_NEAR(CalcMaxContactPressure(s.inner, e_eff, q),
              3 * q / (2 * pi * e.semi_axis_along_roller * e.semi_axis_rolling), 1e-3);
  // 22216-EK at 2 kN: the ellipse is 11.7 mm long on a 13.2 mm roller.
  EXPECT_NEAR(2 * e.semi_axis_along_roller, 11.67e-3, 0.01e-3);
}

TEST(ContactTruncation, AtTheTruncationLoadTheEllipseIsAsLongAsTheRoller) {
  const BearingGeometry g = Bearing22216EK();
  const ContactStiffness s = CalcContactStiffness(g);
  const double e_eff = EffectiveModulus(g.roller_material, g.ring_material);
  for (const PointContact* p : {&s.inner, &s.outer}) {
    const double q = CalcTruncationLoad(*p, e_eff, g.roller_length);
    EXPECT_NEAR(2 * CalcContactEllipse(*p, e_eff, q).semi_axis_along_roller, g.roller_length,
                kClosedForm * g.roller_length);
    // Below it the pressure is Hertz's alone.
    EXPECT_EQ(CalcRollerContactPressure(*p, e_eff, 0.99 * q, g.roller_length),
              CalcMaxContactPressure(*p, e_eff, 0.99 * q));
  }
}

TEST(ContactTruncation, TheLineContactIsJohnsons) {
  // Johnson (Contact Mechanics, eq. 4.45): p0 = sqrt(P' E* / (π R)) per unit length P' = Q/l,
  // with 1/E* = (1 − ν1²)/E1 + (1 − ν2²)/E2 = 2/E'.
  const BearingGeometry g = Bearing22216EK();
  const ContactStiffness s = CalcContactStiffness(g);
  const double e_star = 206e9 / (2 * (1 - 0.09));
  const double q = 40000, l = g.roller_length;
  const double expected = std::sqrt(q / l * e_star / (pi * s.outer.radius_x));
  EXPECT_NEAR(CalcLineContactPressure(s.outer, EffectiveModulus({}, {}), q, l), expected,
              kClosedForm * expected);
  // At 40 kN the line contact over the roller presses harder than the (longer) Hertz ellipse.
  EXPECT_GT(CalcRollerContactPressure(s.outer, EffectiveModulus({}, {}), q, l),
            CalcMaxContactPressure(s.outer, EffectiveModulus({}, {}), q));
}

TEST(ContactTruncation, StaticCapacityLoadIsWhereThePressureReachesTheLimit) {
  // Second method: bisection of the (monotone) pressure of both contacts.
  const BearingGeometry g = Bearing22216EK();
  const ContactStiffness s = CalcContactStiffness(g);
  const double e_eff = EffectiveModulus(g.roller_material, g.ring_material);
  const auto peak = [&](double q) {
    return std::max(CalcRollerContactPressure(s.inner, e_eff, q, g.roller_length),
                    CalcRollerContactPressure(s.outer, e_eff, q, g.roller_length));
  };
  double lo = 1, hi = 1e7;
  for (int i = 0; i < 200; ++i) {
    const double mid = std::sqrt(lo * hi);
    (peak(mid) <= kIso76RollerPressureLimit ? lo : hi) = mid;
  }
  const double capacity = CalcStaticCapacityLoad(s, e_eff, g.roller_length);
  EXPECT_NEAR(capacity, lo, 1e-12 * lo);
  // The truncated line contact sets it (~40 kN), half the untruncated Hertz value (~82 kN).
  const double hertz =
      std::min(std::pow(kIso76RollerPressureLimit / CalcMaxContactPressure(s.inner, e_eff, 1), 3),
               std::pow(kIso76RollerPressureLimit / CalcMaxContactPressure(s.outer, e_eff, 1), 3));
  EXPECT_LT(capacity, 0.6 * hertz);
  // A roller as long as the 40 mm ellipse it would need is not truncated: Hertz alone.
  EXPECT_NEAR(CalcStaticCapacityLoad(s, e_eff, 50e-3), hertz, 1e-12 * hertz);
}

TEST(ContactTruncation, AHeavyLoadIsWarnedAboutNamingTheRollerAndItsLoad) {
  const BearingForceModel model{BearingSetup{}};
  const EquilibriumResult light = SolveStaticEquilibrium(model, {0, -9000, 0});
  EXPECT_TRUE(light.warnings.empty());
  const EquilibriumResult heavy = SolveStaticEquilibrium(model, {0, -40000, 0});
  ASSERT_EQ(heavy.status, EquilibriumStatus::kConverged) << heavy.message;
  ASSERT_EQ(heavy.warnings.size(), 1u);
  // The most loaded roller sits at the bottom: roller 0 of either row is at 0°, the bottom
  // (270°) is between rollers 15 and 16 (257.1° and 274.3°): roller 16 of row 1.
  int worst = 0;
  heavy.rollers.load.maxCoeff(&worst);
  const std::string& w = heavy.warnings[0];
  EXPECT_NE(
      w.find("roller " + std::to_string(worst % 21) + " of row " + std::to_string(worst / 21 + 1)),
      std::string::npos)
      << w;
  EXPECT_NE(w.find("Hertz"), std::string::npos);
  std::ostringstream load;
  load.precision(4);
  load << heavy.rollers.load(worst) << " N";
  EXPECT_NE(w.find(load.str()), std::string::npos) << w;
}

}  // namespace
}  // namespace srblab::engine
