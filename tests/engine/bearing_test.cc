#include "srblab/engine/bearing.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace srblab::engine {
namespace {

using ::testing::HasSubstr;

std::string RefusalOf(const BearingGeometry& g) {
  try {
    ValidateGeometry(g);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(BearingGeometry, DefaultIsThePapers22216Ek) {
  const BearingGeometry g = Bearing22216EK();
  EXPECT_EQ(g.name, "22216-EK");
  EXPECT_DOUBLE_EQ(g.roller_diameter, 15.544e-3);
  EXPECT_DOUBLE_EQ(g.pitch_diameter, 132e-3);
  EXPECT_EQ(g.rollers_per_row, 21);
  EXPECT_NEAR(g.contact_angle * 180 / M_PI, 8.25, 1e-12);
  EXPECT_NO_THROW(ValidateGeometry(g));
}

TEST(BearingGeometry, DerivedQuantitiesFollowTheirDefinitions) {
  const BearingGeometry g = Bearing22216EK();
  const double c = std::cos(8.25 * M_PI / 180);
  EXPECT_NEAR(Gamma(g), 15.544 * c / 132, 1e-15);
  EXPECT_NEAR(InnerRollingRadius(g) + OuterRollingRadius(g), g.pitch_diameter, 1e-15);
  // A0 = 63.2 + 63.2 − 15.544 − 0.0205 mm.
  EXPECT_NEAR(CurvatureCentreDistance(g), 110.8355e-3, 1e-12);
}

TEST(BearingGeometry, RefusesImpossibleGeometryNamingTheParameter) {
  BearingGeometry g = Bearing22216EK();
  g.roller_diameter = -1e-3;
  EXPECT_THAT(RefusalOf(g), HasSubstr("roller_diameter"));

  g = Bearing22216EK();
  g.diametral_clearance = 20e-3;
  EXPECT_THAT(RefusalOf(g), HasSubstr("diametral_clearance"));
  EXPECT_THAT(RefusalOf(g), HasSubstr("smaller in magnitude than the roller diameter"));

  g = Bearing22216EK();
  g.rollers_per_row = 0;
  EXPECT_THAT(RefusalOf(g), HasSubstr("rollers_per_row"));

  g = Bearing22216EK();
  g.rollers_per_row = 40;  // 40 × 15.5 mm do not fit on a 415 mm pitch circle
  EXPECT_THAT(RefusalOf(g), HasSubstr("do not fit"));

  g = Bearing22216EK();
  g.inner_race_radius = 50e-3;  // more curved than the roller contour
  EXPECT_THAT(RefusalOf(g), HasSubstr("inner_race_radius"));

  g = Bearing22216EK();
  g.ring_material.poisson_ratio = 0.6;
  EXPECT_THAT(RefusalOf(g), HasSubstr("ring_material.poisson_ratio"));

  g = Bearing22216EK();
  g.pitch_diameter = std::nan("");
  EXPECT_THAT(RefusalOf(g), HasSubstr("pitch_diameter"));
}

TEST(BearingCatalog, FindsThePaperBearingAndRefusesUnknownNames) {
  EXPECT_EQ(FindCatalogBearing("22216-EK").rollers_per_row, 21);
  EXPECT_THROW(FindCatalogBearing("6205"), std::invalid_argument);
}

}  // namespace
}  // namespace srblab::engine
