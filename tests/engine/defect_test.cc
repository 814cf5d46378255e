#include "srblab/engine/defect.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <variant>

#include "srblab/engine/bearing_force.h"
#include "srblab/engine/errors.h"

namespace srblab::engine {
namespace {

using std::numbers::pi;

constexpr double kDeg = pi / 180;
// The paper's case: inner ring 32.4 µm below the outer ring centre.
constexpr double kPaperDisplacementY = -32.4e-6;  // m
// Hand-computed reference values below are written to 7 significant digits.
constexpr double kHandRounding = 1e-6;  // relative
// k_con,D and cos ψ are interpolated linearly on 257 points over half the chord; both vary by
// under 1 % across the defect, so the error is ~(Δs/w)²·1 % ≈ 1e-8 (observed: ≤ 1.1e-8 for
// cos ψ at the chord edge, 7e-9 for k); allow 10×.
constexpr double kTableInterpolation = 1e-7;  // relative
// Sums of ~15 roller forces of ~5 kN in another order, one of them removed and re-added: a few
// ulps of 5 kN each, ~1e-15 of the total; allow 1000×.
constexpr double kSummationOrder = 1e-12;  // relative

Defect PapersOuterDefect() {
  return {.location = DefectLocation::kOuterRace,
          .shape = EllipticalConcavity{.semi_axis_a = 10e-3, .semi_axis_b = 5e-3, .depth = 0.05e-3},
          .rows = DefectRows::kRow1,
          .position_angle = 270 * kDeg};
}

EllipticalConcavity& Ellipse(Defect& d) { return std::get<EllipticalConcavity>(d.shape); }

// w = 2a sqrt(1 − (1 − D/b)²) = 20 mm · sqrt(1 − 0.99²) = 20 mm · sqrt(0.0199) = 2.821347 mm.
// R_out = (132 + 15.544 cos 8.25°)/2 mm = 73.69157 mm, R_in = 58.30843 mm.
TEST(DefectGeometry, ChordAndAngularWidthMatchHandComputation) {
  const BearingGeometry g = Bearing22216EK();
  const DefectGeometry outer = CalcDefectGeometry(PapersOuterDefect(), g);
  EXPECT_NEAR(outer.chord_width, 2.821347e-3, 2.821347e-3 * kHandRounding);
  EXPECT_NEAR(outer.surface_radius, 73.69157e-3, 73.69157e-3 * kHandRounding);
  EXPECT_NEAR(outer.angular_width, 0.03828589, 0.03828589 * kHandRounding);  // 2.82/73.69
  Defect inner_defect = PapersOuterDefect();
  inner_defect.location = DefectLocation::kInnerRace;
  const DefectGeometry inner = CalcDefectGeometry(inner_defect, g);
  EXPECT_NEAR(inner.chord_width, 2.821347e-3, 2.821347e-3 * kHandRounding);
  EXPECT_NEAR(inner.angular_width, 0.04838661, 0.04838661 * kHandRounding);  // 2.82/58.31
  EXPECT_TRUE(outer.warnings.empty());  // 2.19° is far below the 17.14° roller spacing
}

// h(s) = b sqrt(1 − s²/a²) − (b − D): h(0) = D; h(1 mm) = 5 sqrt(0.99) − 4.95 mm = 0.02493719 mm.
// R_D(0) = a²/b = 20 mm; R_D(w/2) = (a⁴ − (a² − b²) w²/4)^1.5 / (a⁴ b) = 19.55392 mm.
// ψ(1 mm) = atan(b s / (a² sqrt(1 − s²/a²))) = atan(0.05/sqrt(0.99)) = 0.05020966 rad.
TEST(DefectGeometry, DepthCurvatureAndTiltProfilesMatchHandComputation) {
  const DefectGeometry dg = CalcDefectGeometry(PapersOuterDefect(), Bearing22216EK());
  EXPECT_NEAR(dg.DepthAt(0), 0.05e-3, 0.05e-3 * kHandRounding);
  EXPECT_NEAR(dg.DepthAt(1e-3), 0.02493719e-3, 0.02493719e-3 * kHandRounding);
  EXPECT_NEAR(dg.DepthAt(-1e-3), 0.02493719e-3, 0.02493719e-3 * kHandRounding);
  EXPECT_EQ(dg.DepthAt(1.5e-3), 0.0);  // beyond the half chord 1.4107 mm
  EXPECT_EQ(dg.DepthAt(12e-3), 0.0);   // beyond the semi-axis
  ASSERT_EQ(dg.contacts.size(), 1u);   // a race defect changes one contact of each roller
  const DefectContactLaw& law = dg.contacts[0];
  EXPECT_EQ(law.contact, RollerContact::kOuterRace);
  EXPECT_NEAR(law.curvature_radius.front(), 20e-3, 20e-3 * kHandRounding);
  EXPECT_NEAR(law.curvature_radius.back(), 19.55392e-3, 19.55392e-3 * kHandRounding);
  EXPECT_NEAR(dg.min_curvature_radius, 19.55392e-3, 19.55392e-3 * kHandRounding);
  // The table point nearest 1 mm, compared with the closed form at that point.
  const int i = static_cast<int>(std::lround(1e-3 / law.table_step));
  const double s = law.arc_length[i];
  EXPECT_NEAR(law.tilt[i], std::atan(5e-3 * s / (1e-4 * std::sqrt(1 - s * s / 1e-4))), 1e-15);
  EXPECT_NEAR(std::atan(5e-3 * 1e-3 / (1e-4 * std::sqrt(0.99))), 0.05020966, 1e-8);
  EXPECT_NEAR(law.CosTiltAt(1e-3), std::cos(0.05020966), kTableInterpolation);
}

class DefectStiffnessBothModels : public testing::TestWithParam<ContactModel> {};

// Inside the defect the outer race's ρ_Bx = −1/R_D (concave), in series with the healthy inner
// race.
TEST_P(DefectStiffnessBothModels, DefectStiffnessIsTheConcaveContactInSeriesWithTheOtherRace) {
  const BearingGeometry g = Bearing22216EK();
  const DefectGeometry dg = CalcDefectGeometry(PapersOuterDefect(), g, GetParam());
  const double e_eff = EffectiveModulus(g.roller_material, g.ring_material);
  const double k_inner = CalcContactStiffness(g, GetParam()).inner.stiffness;
  for (double s : {0.0, 0.3e-3, 0.77e-3, 1.2e-3}) {
    ContactCurvatures c = OuterContactCurvatures(g);
    const double a = 10e-3, b = 5e-3;
    c.body_b_x =
        -1.0 / (std::pow(a * a * a * a - (a * a - b * b) * s * s, 1.5) / (a * a * a * a * b));
    const double k_race = CalcPointContact(c, e_eff, GetParam()).stiffness;
    EXPECT_NEAR(dg.contacts[0].ContactStiffnessAt(s), k_race, k_race * kTableInterpolation) << s;
    const double k_total = SeriesStiffness(k_race, k_inner);
    EXPECT_NEAR(dg.contacts[0].StiffnessAt(s), k_total, k_total * kTableInterpolation) << s;
  }
  // A concave race conforms better than the healthy convex-in-concave contact: stiffer.
  EXPECT_GT(dg.contacts[0].StiffnessAt(0), dg.healthy_stiffness);
}

INSTANTIATE_TEST_SUITE_P(ContactModels, DefectStiffnessBothModels,
                         testing::Values(ContactModel::kHamrockBrewe, ContactModel::kExact));

// r = d_r/2 = 7.772 mm: r − sqrt(r² − (L/2)²) = 0.01610005 mm for L = 1 mm (bridges the edges,
// shallower than the 0.05 mm spall) and 0.06460 mm for L = 2 mm (> D: it reaches the bottom).
TEST(DefectGeometry, RectangularSpallIsBridgedByTheRoller) {
  Defect d{.shape = RectangularSpall{.length = 1e-3, .depth = 0.05e-3}};
  const DefectGeometry bridged = CalcDefectGeometry(d, Bearing22216EK());
  EXPECT_NEAR(bridged.DepthAt(0.2e-3), 0.01610005e-3, 0.01610005e-3 * kHandRounding);
  EXPECT_EQ(bridged.DepthAt(0.6e-3), 0.0);
  EXPECT_NEAR(bridged.chord_width, 1e-3, 1e-18);
  EXPECT_EQ(bridged.contacts[0].CosTiltAt(0.1e-3), 1.0);
  std::get<RectangularSpall>(d.shape).length = 2e-3;
  const DefectGeometry bottomed = CalcDefectGeometry(d, Bearing22216EK());
  EXPECT_EQ(bottomed.DepthAt(-0.9e-3), 0.05e-3);
  EXPECT_DOUBLE_EQ(bottomed.contacts[0].StiffnessAt(0), bottomed.healthy_stiffness);
}

// The contract of every shape (defect_shape.h): Depth is Profile's depth, exactly, and both are 0
// beyond the half width; the profile is symmetric in s.
TEST(DefectShapes, DepthIsTheProfilesDepthAndVanishesBeyondTheHalfWidth) {
  const double r = 0.5 * Bearing22216EK().roller_diameter;
  const std::vector<DefectShape> shapes = {
      EllipticalConcavity{}, EllipticalConcavity{.semi_axis_a = 3e-3, .semi_axis_b = 20e-3},
      RectangularSpall{}, RectangularSpall{.length = 30e-3, .depth = 0.2e-3}};
  for (const DefectShape& shape : shapes) {
    std::visit(
        [r](const auto& s) {
          const double w = s.HalfWidth();
          for (int i = -40; i <= 40; ++i) {
            const double at = 1.2 * w * i / 40;
            EXPECT_EQ(s.Depth(at, r), s.Profile(at, r).depth) << s.kName << " at " << at;
            EXPECT_EQ(s.Profile(at, r).depth, s.Profile(-at, r).depth) << s.kName;
            EXPECT_EQ(s.Profile(at, r).tilt, s.Profile(-at, r).tilt) << s.kName;
            if (std::abs(at) > w) {
              EXPECT_EQ(s.Depth(at, r), 0.0) << s.kName << " at " << at;
            }
          }
          EXPECT_GT(s.Depth(0, r), 0.0) << s.kName;
          // The ellipse's b − (b − D_d) rounds to D_d within an ulp or two of b.
          constexpr double kRounding = 1e-12;
          EXPECT_LE(s.Depth(0, r), s.depth * (1 + kRounding)) << s.kName;
        },
        shape);
  }
}

void ExpectRefusal(const Defect& d, const std::string& field, const BearingGeometry& g = {}) {
  try {
    ValidateDefect(d, g);
    ADD_FAILURE() << "accepted a defect with a bad " << field;
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find(field), std::string::npos) << error.what();
  }
}

TEST(DefectValidation, RefusesImpossibleDefectsNamingTheFieldAndNumbers) {
  Defect d = PapersOuterDefect();
  Ellipse(d).depth = 6e-3;  // deeper than b = 5 mm
  ExpectRefusal(d, "depth = 0.006");
  Ellipse(d).depth = 0;
  ExpectRefusal(d, "depth");
  Ellipse(d).depth = std::nan("");
  ExpectRefusal(d, "depth");
  d = PapersOuterDefect();
  Ellipse(d).semi_axis_a = -1e-3;
  ExpectRefusal(d, "semi_axis_a");
  d = PapersOuterDefect();
  d.position_angle = INFINITY;
  ExpectRefusal(d, "position_angle");
  // a²/b = 4 mm < d_r/2 = 7.772 mm: the roller cannot follow the bottom.
  d = PapersOuterDefect();
  d.shape = EllipticalConcavity{.semi_axis_a = 2e-3, .semi_axis_b = 1e-3, .depth = 0.05e-3};
  ExpectRefusal(d, "a^2/b = 0.004");
  // a²/b = 9 mm passes, but at full depth the chord edge has R_D = b²/a = 0.33 mm.
  d.shape = EllipticalConcavity{.semi_axis_a = 3e-3, .semi_axis_b = 1e-3, .depth = 1e-3};
  ExpectRefusal(d, "min_curvature_radius = 0.000333");
  d = PapersOuterDefect();
  d.shape = RectangularSpall{.length = 0};
  ExpectRefusal(d, "length");
  BearingGeometry single_row = Bearing22216EK();
  single_row.rows = 1;
  d = PapersOuterDefect();
  d.rows = DefectRows::kRow2;
  ExpectRefusal(d, "rows = row2", single_row);
  EXPECT_NO_THROW(ValidateDefect(PapersOuterDefect(), single_row));
}

TEST(DefectValidation, RefusalsAreTypedWithTheDefectField) {
  Defect d = PapersOuterDefect();
  Ellipse(d).depth = 6e-3;
  try {
    ValidateDefect(d, Bearing22216EK());
    ADD_FAILURE() << "accepted a defect deeper than its ellipse";
  } catch (const InvalidParameter& error) {
    EXPECT_EQ(error.parameter(), "depth");
    EXPECT_EQ(error.value(), "0.006");
    EXPECT_NE(error.reason().find("semi_axis_b"), std::string::npos) << error.reason();
  }
}

TEST(DefectValidation, RollingElementDefectsNeedOneRowAndAnExistingRoller) {
  Defect d = PapersOuterDefect();
  d.location = DefectLocation::kRollingElement;
  EXPECT_NO_THROW(ValidateDefect(d, Bearing22216EK()));
  const auto refusal = [](const Defect& defect) {
    try {
      ValidateDefect(defect, Bearing22216EK());
    } catch (const InvalidParameter& error) {
      return error.parameter();
    }
    return std::string("accepted");
  };
  d.rows = DefectRows::kBoth;  // a roller rolls in one row
  EXPECT_EQ(refusal(d), "rows");
  d.rows = DefectRows::kRow2;
  d.roller = 21;  // 22216-EK has rollers 0..20 per row
  EXPECT_EQ(refusal(d), "roller");
  d.roller = -1;
  EXPECT_EQ(refusal(d), "roller");
  BearingSetup setup;
  d.roller = 21;
  setup.defects = {PapersOuterDefect(), d};
  try {
    BearingForceModel model(setup);
    ADD_FAILURE() << "accepted roller 21";
  } catch (const InvalidParameter& error) {
    EXPECT_EQ(error.parameter(), "defects[1].roller");
  }
}

TEST(DefectValidation, ModelNamesTheDefectIndex) {
  BearingSetup setup;
  setup.defects = {PapersOuterDefect(), PapersOuterDefect()};
  Ellipse(setup.defects[1]).depth = -1;
  try {
    BearingForceModel model(setup);
    ADD_FAILURE() << "accepted a negative depth";
  } catch (const InvalidParameter& error) {
    EXPECT_EQ(error.parameter(), "defects[1].depth");
    EXPECT_EQ(std::string(error.what()).rfind("defects[1].depth = -1: ", 0), 0u) << error.what();
  }
}

TEST(DefectGeometry, WarnsWhenWiderThanTheRollerSpacing) {
  Defect d = PapersOuterDefect();
  // w = 120 mm · sqrt(1 − (25/30)²) = 66.3 mm: 51.6° on R_out.
  d.shape = EllipticalConcavity{.semi_axis_a = 60e-3, .semi_axis_b = 30e-3, .depth = 5e-3};
  const DefectGeometry dg = CalcDefectGeometry(d, Bearing22216EK());
  ASSERT_EQ(dg.warnings.size(), 1u);
  EXPECT_NE(dg.warnings[0].find("roller spacing"), std::string::npos) << dg.warnings[0];
}

// Second method: eqs. 2–12 roller by roller with trigonometric angles, closed-form depth, tilt and
// curvature radius, and a fresh Hertz stiffness per roller (no tables).
Eigen::Vector3d ScalarForceWithDefects(const BearingSetup& setup, const Eigen::Vector3d& e,
                                       const BearingPose& pose) {
  const BearingGeometry& g = setup.geometry;
  const ContactStiffness healthy = CalcContactStiffness(g, setup.contact_model);
  const double e_eff = EffectiveModulus(g.roller_material, g.ring_material);
  const double a0 =
      g.outer_race_radius + g.inner_race_radius - g.roller_diameter - g.diametral_clearance / 2;
  const double cos0 = std::cos(g.contact_angle);
  const double r_in = (g.pitch_diameter - g.roller_diameter * cos0) / 2;
  const double r_out = (g.pitch_diameter + g.roller_diameter * cos0) / 2;
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  for (int j = 0; j < g.rows; ++j) {
    const double sign = j == 0 ? -1.0 : 1.0;
    for (int i = 0; i < g.rollers_per_row; ++i) {
      const double beta = 2 * pi * i / g.rollers_per_row + pose.cage_angle + setup.roller0_angle +
                          sign * setup.row_stagger;
      const double dz = sign * a0 * std::sin(g.contact_angle) + e.z();
      const double dr = a0 * cos0 + e.x() * std::cos(beta) + e.y() * std::sin(beta);
      double delta =
          g.roller_diameter - (g.outer_race_radius + g.inner_race_radius - std::hypot(dz, dr));
      double k_in = healthy.inner.stiffness, k_out = healthy.outer.stiffness, cos_psi = 1;
      for (const Defect& d : setup.defects) {
        const bool on_row =
            d.rows == DefectRows::kBoth || (d.rows == DefectRows::kRow1) == (j == 0);
        if (!on_row) continue;
        const bool inner = d.location == DefectLocation::kInnerRace;
        const double phi =
            d.position_angle + (inner ? pose.inner_ring_angle : pose.outer_ring_angle);
        const double s = (inner ? r_in : r_out) * std::remainder(beta - phi, 2 * pi);
        const auto& ellipse = std::get<EllipticalConcavity>(d.shape);
        const double a = ellipse.semi_axis_a, b = ellipse.semi_axis_b;
        const double h = b * std::sqrt(std::max(0.0, 1 - s * s / (a * a))) - (b - ellipse.depth);
        if (h <= 0) continue;
        delta -= h;
        ContactCurvatures c = inner ? InnerContactCurvatures(g) : OuterContactCurvatures(g);
        const double r_d =
            std::pow(a * a * a * a - (a * a - b * b) * s * s, 1.5) / (a * a * a * a * b);
        c.body_b_x = -1 / r_d;
        (inner ? k_in : k_out) = CalcPointContact(c, e_eff, setup.contact_model).stiffness;
        cos_psi *= std::cos(std::atan(b * std::abs(s) / (a * a * std::sqrt(1 - s * s / (a * a)))));
      }
      if (delta <= 0) continue;
      const double load = SeriesStiffness(k_in, k_out) * std::pow(delta, 1.5) * cos_psi;
      const double phi = std::atan(dz / dr);
      f -= load * Eigen::Vector3d(std::cos(phi) * std::cos(beta), std::cos(phi) * std::sin(beta),
                                  std::sin(phi));
    }
  }
  return f;
}

// Cage angles that carry roller `i` across the defect at angle φ (and a little beyond).
std::vector<double> CageAnglesAcross(double phi, double half_width, int i, int rollers) {
  std::vector<double> angles;
  for (int k = -20; k <= 20; ++k) {
    angles.push_back(phi - 2 * pi * i / rollers + 1.3 * half_width * k / 20.0);
  }
  return angles;
}

TEST(BearingForceWithDefects, OuterDefectMatchesScalarSecondMethod) {
  BearingSetup setup;
  setup.defects = {PapersOuterDefect()};
  const BearingForceModel model(setup);
  const BearingForceModel healthy(BearingSetup{});
  const Eigen::Vector3d e(2e-6, kPaperDisplacementY, 1e-6);
  const double half_width = model.defect_geometry()[0].angular_width / 2;
  int changed = 0;
  for (double cage : CageAnglesAcross(270 * kDeg, half_width, 16, 21)) {
    const BearingPose pose{.cage_angle = cage};
    const Eigen::Vector3d expected = ScalarForceWithDefects(setup, e, pose);
    const Eigen::Vector3d f = model.CalcForce(e, pose);
    EXPECT_LT((f - expected).norm(), kTableInterpolation * expected.norm()) << cage;
    // The three overloads sum the same roller forces in different orders.
    RollerLoads rollers;
    EXPECT_LT((model.CalcForce(e, pose, &rollers) - f).norm(), kSummationOrder * f.norm());
    RollerArray loads;
    EXPECT_LT((model.CalcForceAndRollerLoads(e, pose, &loads) - f).norm(),
              kSummationOrder * f.norm());
    EXPECT_TRUE((loads == rollers.load).all());
    if ((f - healthy.CalcForce(e, pose)).norm() > 1) ++changed;
  }
  EXPECT_GT(changed, 20);  // the defect really acted on most of the poses
}

TEST(BearingForceWithDefects, SeveralDefectsOnBothRacesAndRowsMatchScalarSecondMethod) {
  BearingSetup setup;
  setup.row_stagger = 0.02;
  setup.roller0_angle = 0.1;
  Defect outer = PapersOuterDefect();
  outer.rows = DefectRows::kBoth;
  outer.position_angle = 265 * kDeg;
  Defect inner = PapersOuterDefect();
  inner.location = DefectLocation::kInnerRace;
  inner.shape = EllipticalConcavity{.semi_axis_a = 20e-3, .semi_axis_b = 10e-3, .depth = 0.02e-3};
  inner.position_angle = 200 * kDeg;
  inner.rows = DefectRows::kRow2;
  setup.defects = {outer, inner};
  const BearingForceModel model(setup);
  const Eigen::Vector3d e(-3e-6, kPaperDisplacementY, -2e-6);
  // The inner defect sits under the outer one when the inner ring has turned by 65°.
  const double inner_angle = 65 * kDeg;
  int checked = 0;
  for (double cage : CageAnglesAcross(265 * kDeg, 0.03, 15, 21)) {
    const BearingPose pose{.cage_angle = cage, .inner_ring_angle = inner_angle};
    const Eigen::Vector3d expected = ScalarForceWithDefects(setup, e, pose);
    EXPECT_LT((model.CalcForce(e, pose) - expected).norm(), kTableInterpolation * expected.norm())
        << cage;
    ++checked;
  }
  EXPECT_EQ(checked, 41);
}

TEST(BearingForceWithDefects, DefectOutsideTheLoadZoneChangesNothing) {
  BearingSetup setup;
  Defect top = PapersOuterDefect();
  top.position_angle = 90 * kDeg;  // top of the bearing: rollers there are in their clearance
  top.rows = DefectRows::kBoth;
  setup.defects = {top};
  const BearingForceModel model(setup);
  const BearingForceModel healthy(BearingSetup{});
  const Eigen::Vector3d e(0, kPaperDisplacementY, 0);
  for (double cage = 0; cage < 2 * pi; cage += 0.001) {
    EXPECT_EQ(model.CalcForce(e, {.cage_angle = cage}), healthy.CalcForce(e, {.cage_angle = cage}));
  }
}

TEST(BearingForceWithDefects, InnerDefectTurnsWithTheInnerRing) {
  BearingSetup turned, placed;
  Defect d = PapersOuterDefect();
  d.location = DefectLocation::kInnerRace;
  d.position_angle = 200 * kDeg;
  turned.defects = {d};
  d.position_angle = 270 * kDeg;
  placed.defects = {d};
  const BearingForceModel model_turned(turned), model_placed(placed);
  const Eigen::Vector3d e(0, kPaperDisplacementY, 0);
  for (double cage = 0; cage < 0.3; cage += 0.002) {
    const Eigen::Vector3d f =
        model_turned.CalcForce(e, {.cage_angle = cage, .inner_ring_angle = 70 * kDeg});
    const Eigen::Vector3d g = model_placed.CalcForce(e, {.cage_angle = cage});
    EXPECT_LT((f - g).norm(), 1e-9 * g.norm()) << cage;  // angles agree to rounding
  }
}

TEST(BearingForceWithDefects, RollerInTheDefectCarriesLessLoad) {
  BearingSetup setup;
  setup.defects = {PapersOuterDefect()};
  const BearingForceModel model(setup);
  const BearingForceModel healthy(BearingSetup{});
  // Roller 16 of row 1 at 270°: the 0.05 mm defect is deeper than its 11.9 µm compression.
  const BearingPose pose{.cage_angle = 270 * kDeg - 2 * pi * 16 / 21};
  RollerLoads with, without;
  model.CalcForce({0, kPaperDisplacementY, 0}, pose, &with);
  healthy.CalcForce({0, kPaperDisplacementY, 0}, pose, &without);
  EXPECT_GT(without.load(16), 1000.0);
  EXPECT_EQ(with.load(16), 0.0);
  EXPECT_NEAR(with.deflection(16), without.deflection(16) - 0.05e-3, 1e-12);
  EXPECT_EQ(with.load(21 + 16), without.load(21 + 16));  // row 2 is healthy
}

}  // namespace
}  // namespace srblab::engine
