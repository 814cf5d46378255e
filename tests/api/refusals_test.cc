// Engine refusals reach the client naming the JSON field the client sent: the engine names its
// own SI parameter (engine/errors.h) and api/ renames it through one table, never by reading the
// message. The status codes are those of every model refusal: 422.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "route_runs.h"
#include "srblab/api/service.h"

namespace srblab::api {
namespace {

using nlohmann::json;
using route_runs::RefusalOf;
using ::testing::HasSubstr;

TEST(EngineRefusals, ADefectDeeperThanItsEllipseNamesItsDepth) {
  const ApiError e = RefusalOf(
      "force-profile",
      {{"defects", {{{"semi_axis_b_mm", 0.1}, {"semi_axis_a_mm", 10}, {"depth_mm", 0.2}}}}});
  EXPECT_EQ(e.status(), 422);
  EXPECT_EQ(e.code(), "model_refused");
  EXPECT_EQ(e.field(), "defects[0].depth_mm");
  // The engine's own words, in its one format: parameter = value: reason (SI).
  EXPECT_THAT(e.what(), HasSubstr("depth = 0.0002: must not exceed semi_axis_b"));
}

TEST(EngineRefusals, ARowTheBearingLacksNamesTheDefectsRows) {
  const ApiError e =
      RefusalOf("force-profile", {{"bearing", {{"rows", 1}}}, {"defects", {{{"rows", {2}}}}}});
  EXPECT_EQ(e.status(), 422);
  EXPECT_EQ(e.field(), "defects[0].rows");
}

TEST(EngineRefusals, ATransientBearingsDefectNamesItsBearing) {
  const ApiError e = RefusalOf(
      "transient",
      {{"bearings",
        {json::object(), {{"defects", {{{"shape", "rectangular"}, {"length_mm", 400}}}}}}}});
  EXPECT_EQ(e.status(), 422);
  // Longer than half the outer race: not a localized defect (a derived quantity, so the defect).
  EXPECT_EQ(e.field(), "bearings[1].defects[0]");
  EXPECT_THAT(e.what(), HasSubstr("angular_width"));
}

TEST(EngineRefusals, ATransientBearingsGeometryNamesItsBearingField) {
  const ApiError e = RefusalOf(
      "transient", {{"bearings", {{{"bearing", {{"roller_diameter_mm", 0.03}}}}, json::object()}}});
  EXPECT_EQ(e.status(), 422);
  EXPECT_EQ(e.field(), "bearings[0].bearing.clearance_um");
}

TEST(EngineRefusals, ARotorSegmentNamesItsJsonField) {
  const ApiError e = RefusalOf(
      "transient",
      {{"rotor",
        {{"segments",
          {{{"length_mm", 600}, {"outer_diameter_mm", 80}, {"inner_diameter_mm", 90}}}}}}});
  EXPECT_EQ(e.status(), 422);
  EXPECT_EQ(e.field(), "rotor.segments[0].inner_diameter_mm");
}

TEST(EngineRefusals, ALoadWithoutEquilibriumNamesTheLoad) {
  const ApiError e = RefusalOf("force-profile", {{"load_N", {{"y", 0}}}, {"duration_s", 0.01}});
  EXPECT_EQ(e.status(), 422);
  EXPECT_EQ(e.field(), "load_N");
}

TEST(EngineRefusals, AnEmptyEnvelopeBandKeepsItsOwnCode) {
  // Only the low edge given, above the default high edge 0.45 × 20 kHz = 9 kHz.
  const ApiError e =
      RefusalOf("force-profile", {{"duration_s", 0.05}, {"envelope", {{"band_low_hz", 9500}}}});
  EXPECT_EQ(e.status(), 422);
  EXPECT_EQ(e.code(), "bad_band");
  EXPECT_EQ(e.field(), "envelope");
}

}  // namespace
}  // namespace srblab::api
