#include <gtest/gtest.h>

#include "route_runs.h"
#include "srblab/api/service.h"

namespace srblab::api {
namespace {

using nlohmann::json;
using route_runs::RunRoute;

std::string RefusedField(const std::string& route, const json& body) {
  try {
    NormalizeRequest(route, body);
  } catch (const ApiError& e) {
    return e.field();
  }
  return "accepted";
}

const json kRamp = {{"ramp", {{"start_rpm", 600}, {"end_rpm", 1200}, {"duration_s", 0.5}}}};

TEST(SpeedProfileRoute, ForceProfileRampReportsItsSpeedsAndOrders) {
  const json r = RunRoute(
      "force-profile", {{"duration_s", 0.5}, {"speed_profile", kRamp}, {"include", json::array()}});
  const json constant =
      RunRoute("force-profile", {{"duration_s", 0.5}, {"include", json::array()}});
  // A linear ramp's mean is the mean of its ends: 900 rpm = 15 rev/s.
  constexpr double kRpmTolerance = 1e-9;
  EXPECT_NEAR(r["shaft_speed"]["start_rpm"].get<double>(), 600, kRpmTolerance);
  EXPECT_NEAR(r["shaft_speed"]["end_rpm"].get<double>(), 1200, kRpmTolerance);
  EXPECT_NEAR(r["shaft_speed"]["mean_rpm"].get<double>(), 900, kRpmTolerance);
  EXPECT_NEAR(r["frequencies"]["shaft_hz"].get<double>(), 15, 1e-9);
  // Orders are the speed's multiples and do not depend on it (docs/MODEL.md §3).
  const double bpfo_order = constant["frequencies"]["bpfo_hz"].get<double>() /
                            constant["frequencies"]["shaft_hz"].get<double>();
  EXPECT_NEAR(r["orders"]["bpfo"].get<double>(), bpfo_order, 1e-12 * bpfo_order);
  EXPECT_FALSE(constant.contains("shaft_speed"));
}

TEST(SpeedProfileRoute, BadProfilesNameTheirField) {
  EXPECT_EQ(
      RefusedField("force-profile",
                   {{"speed_profile",
                     {{"points", {{{"time_s", 0}, {"rpm", 600}}}}, {"ramp", kRamp["ramp"]}}}}),
      "speed_profile");
  EXPECT_EQ(RefusedField("force-profile", {{"speed_profile", json::object()}}), "speed_profile");
  EXPECT_EQ(
      RefusedField(
          "force-profile",
          {{"speed_profile",
            {{"points", {{{"time_s", 0.5}, {"rpm", 600}}, {{"time_s", 0.5}, {"rpm", 700}}}}}}}),
      "speed_profile.points[1].time_s");
  EXPECT_EQ(RefusedField("force-profile",
                         {{"speed_profile", {{"points", {{{"time_s", 0}, {"rpm", -1}}}}}}}),
            "speed_profile.points[0].rpm");
  EXPECT_EQ(RefusedField("force-profile", {{"speed_profile", kRamp}, {"load_N", {{"y", -10000}}}}),
            "speed_profile");
  EXPECT_EQ(RefusedField("force-profile",
                         {{"speed_profile", kRamp}, {"speed_effects", {{"centrifugal", true}}}}),
            "speed_profile");
  EXPECT_EQ(RefusedField("force-profile", {{"speed_profile", {{"ramp", {{"start_rpm", 600}}}}}}),
            "speed_profile.ramp.end_rpm");
  // A sweep over the constant speed changes nothing when the base follows a profile.
  EXPECT_EQ(
      RefusedField("sweeps", {{"base", {{"speed_profile", kRamp}}},
                              {"vary", {{"parameter", "speed_rpm"}, {"values", {600, 900}}}}}),
      "vary.parameter");
}

TEST(SpeedProfileRoute, TransientFollowsARampOverItsRecordedWindow) {
  const json r = RunRoute("transient", {{"duration_s", 0.05},
                                        {"run_in_s", 0.01},
                                        {"speed_profile", kRamp},
                                        {"include", json::array()}});
  ASSERT_EQ(r["summary"]["termination"], "completed");
  // The record spans t = 0.01 .. 0.06 s of the ramp: 612 to 672 rpm, mean 642 rpm.
  constexpr double kRpmTolerance = 1e-9;
  EXPECT_NEAR(r["shaft_speed"]["start_rpm"].get<double>(), 612, kRpmTolerance);
  EXPECT_NEAR(r["shaft_speed"]["end_rpm"].get<double>(), 672, kRpmTolerance);
  EXPECT_NEAR(r["shaft_speed"]["mean_rpm"].get<double>(), 642, kRpmTolerance);
  EXPECT_NEAR(r["bearings"][0]["frequencies"]["shaft_hz"].get<double>(), 642.0 / 60, 1e-9);
}

}  // namespace
}  // namespace srblab::api
