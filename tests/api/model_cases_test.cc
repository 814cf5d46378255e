// The model's cases beyond the paper through the API (docs/MODEL.md §5 rolling element, §9–12):
// their request fields, what the results report, and their refusals naming the field.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "route_runs.h"
#include "srblab/api/service.h"
#include "srblab/engine/bearing_force.h"
#include "srblab/engine/kinematics.h"

namespace srblab::api {
namespace {

using nlohmann::json;
using route_runs::RefusalOf;
using route_runs::RunRoute;

const json kRollerDefect = {{"race", "roller"}, {"roller_index", 16}, {"position_deg", 0}};

TEST(RollerDefectRequest, RunsAndReportsItsRoller) {
  const json r =
      RunRoute("force-profile", {{"defects", {kRollerDefect}}, {"include", json::array()}});
  ASSERT_EQ(r["defects"].size(), 1u);
  EXPECT_EQ(r["defects"][0]["race"], "roller");
  EXPECT_EQ(r["defects"][0]["roller_index"], 16);
  EXPECT_NEAR(r["defects"][0]["race_radius_mm"].get<double>(), 7.772, 1e-12);
  const json healthy = RunRoute("force-profile", {{"include", json::array()}});
  EXPECT_NE(r["peak_to_peak_force_N"]["y"], healthy["peak_to_peak_force_N"]["y"]);
  // A race defect's request stays as it was: no roller_index appears.
  const json normalized = NormalizeRequest("force-profile", {{"defects", {{{"race", "outer"}}}}});
  EXPECT_FALSE(normalized["defects"][0].contains("roller_index"));
  EXPECT_EQ(NormalizeRequest("force-profile",
                             {{"defects", {{{"race", "roller"}}}}})["defects"][0]["roller_index"],
            0);
}

TEST(RollerDefectRequest, RefusalsNameTheField) {
  ApiError e =
      RefusalOf("force-profile", {{"defects", {{{"race", "outer"}, {"roller_index", 2}}}}});
  EXPECT_EQ(e.status(), 400);
  EXPECT_EQ(e.field(), "defects[0].roller_index");
  e = RefusalOf("force-profile", {{"defects", {{{"race", "roller"}, {"roller_index", 21}}}}});
  EXPECT_EQ(e.status(), 422);
  EXPECT_EQ(e.field(), "defects[0].roller_index");
  e = RefusalOf("force-profile", {{"defects", {{{"race", "roller"}, {"rows", {1, 2}}}}}});
  EXPECT_EQ(e.status(), 422);
  EXPECT_EQ(e.field(), "defects[0].rows");
}

TEST(RollerDefectRequest, SweepsAndTransientsTakeIt) {
  const json sweep = RunRoute(
      "sweeps", {{"base", {{"defects", {kRollerDefect}}}},
                 {"vary", {{"parameter", "defects[0].depth_mm"}, {"values", {0.02, 0.05}}}}});
  ASSERT_EQ(sweep["cases"].size(), 2u);
  const json transient = NormalizeRequest("transient", {{"defects", {kRollerDefect}}});
  EXPECT_EQ(transient["bearings"][0]["defects"][0]["race"], "roller");
}

TEST(PreloadRequest, NegativeClearanceDownToTheBound) {
  const json r =
      RunRoute("equilibrium", {{"bearing", {{"clearance_um", -20}}}, {"load_N", {{"y", 0}}}});
  EXPECT_EQ(r["status"], "converged");
  EXPECT_EQ(r["displacement_um"]["y"], 0.0);
  EXPECT_EQ(r["loaded_rollers"], 42);
  EXPECT_DOUBLE_EQ(r["operating_clearance"]["operating_um"].get<double>(), -20);
  const double bound = r["operating_clearance"]["preload_bound_um"].get<double>();
  EXPECT_LT(bound, -150);
  const ApiError e = RefusalOf("equilibrium", {{"bearing", {{"clearance_um", bound * 1.01}}}});
  EXPECT_EQ(e.status(), 422);
  EXPECT_EQ(e.field(), "bearing.clearance_um");
}

TEST(MountingRequest, TheResponseReportsTheOperatingClearance) {
  const json r = RunRoute(
      "force-profile", {{"mounting", {{"sleeve_drive_up_mm", 0.5}}}, {"include", json::array()}});
  const json& c = r["operating_clearance"];
  // SKF's 1:12 drive-up: 1/16 of the axial drive-up off the diametral clearance.
  EXPECT_DOUBLE_EQ(c["drive_up_um"].get<double>(), 31.25);
  EXPECT_DOUBLE_EQ(c["operating_um"].get<double>(), 41 - 31.25);
  EXPECT_DOUBLE_EQ(c["nominal_um"].get<double>(), 41);
  // Less clearance at the same displacement: every loaded roller is compressed 15.6 µm more,
  // and the bearing pushes the inner ring up harder (9.0 kN nominal).
  const json nominal = RunRoute("force-profile", {{"include", json::array()}});
  EXPECT_GT(r["mean_force_N"]["y"].get<double>(), 2 * nominal["mean_force_N"]["y"].get<double>());
  // Absent, the request is the paper's.
  EXPECT_FALSE(NormalizeRequest("force-profile", json::object()).contains("mounting"));
}

TEST(MountingRequest, RefusalsNameTheField) {
  ApiError e = RefusalOf("force-profile", {{"mounting", {{"shaft_bore_mm", 85}}}});
  EXPECT_EQ(e.status(), 422);
  EXPECT_EQ(e.field(), "mounting.shaft_bore_mm");
  e = RefusalOf("force-profile", {{"mounting", {{"sleeve_drive_up_mm", 9}}}});  // −0.52 mm
  EXPECT_EQ(e.status(), 422);
  EXPECT_EQ(e.field(), "mounting");
  e = RefusalOf("transient",
                {{"bearings",
                  {json::object(),
                   {{"mounting", {{"shaft_interference_um", 10}, {"sleeve_drive_up_mm", 0.2}}}}}}});
  EXPECT_EQ(e.status(), 422);
  EXPECT_EQ(e.field(), "bearings[1].mounting.sleeve_drive_up_mm");
  e = RefusalOf("force-profile", {{"mounting", {{"press_fit", 1}}}});
  EXPECT_EQ(e.status(), 400);
  EXPECT_EQ(e.code(), "unknown_field");
}

TEST(SpeedEffectsRequest, TheEquilibriumAtSpeedReportsBothContacts) {
  const ApiError e = RefusalOf("equilibrium", {{"speed_effects", {{"centrifugal", true}}}});
  EXPECT_EQ(e.status(), 400);
  EXPECT_EQ(e.field(), "speed_rpm");
  const json r =
      RunRoute("equilibrium", {{"speed_effects", {{"centrifugal", true}}}, {"speed_rpm", 8000}});
  EXPECT_EQ(r["status"], "converged");
  engine::BearingSetup setup;
  setup.speed_effects.centrifugal = true;
  const engine::BearingForceModel model(setup, {.inner = 8000 * 2 * M_PI / 60, .outer = 0});
  EXPECT_NEAR(r["centrifugal_force_N"].get<double>(), model.centrifugal_force(), 1e-9);
  EXPECT_GT(model.centrifugal_force(), 100);
  const json& rollers = r["rollers"];
  for (std::size_t k = 0; k < rollers["load_N"].size(); ++k) {
    EXPECT_GT(rollers["outer_load_N"][k].get<double>(), rollers["load_N"][k].get<double>()) << k;
  }
  // Without them the two contacts carry one load.
  const json paper = RunRoute("equilibrium", json::object());
  EXPECT_EQ(paper["rollers"]["outer_load_N"], paper["rollers"]["load_N"]);
  EXPECT_EQ(paper["centrifugal_force_N"], 0.0);
}

TEST(CageSlipRequest, TheBpfoLineAndTheReportFollowTheSlip) {
  const json body = {{"defects", {{{"race", "outer"}}}},
                     {"duration_s", 4},
                     {"sample_rate_hz", 10000},
                     {"cage_slip", {{"mean", 0.025}}},
                     {"include", json::array()}};
  const json r = RunRoute("force-profile", body);
  const double kinematic = r["frequencies"]["bpfo_hz"].get<double>();
  EXPECT_NEAR(r["realised_frequencies"]["bpfo_hz"].get<double>(), 0.975 * kinematic,
              1e-12 * kinematic);
  EXPECT_NEAR(r["cage_speed"]["mean_slip"].get<double>(), 0.025, 1e-12);
  EXPECT_EQ(r["cage_speed"]["spread_hz"], 0.0);
  ASSERT_FALSE(r["peaks"].empty());
  EXPECT_EQ(r["peaks"][0]["label"], "BPFO");
  EXPECT_NEAR(r["peaks"][0]["f_hz"].get<double>(), 0.975 * kinematic, 0.25);
}

TEST(CageSlipRequest, AWalkIsReproducibleAndReportsItsSpread) {
  json body = {{"cage_slip", {{"mean", 0.01}, {"spread", 0.004}, {"correlation_time_s", 0.05}}},
               {"include", json::array()}};
  const json a = RunRoute("force-profile", body), b = RunRoute("force-profile", body);
  EXPECT_EQ(a["peak_to_peak_force_N"], b["peak_to_peak_force_N"]);
  EXPECT_GT(a["cage_speed"]["spread_slip"].get<double>(), 0.001);
  EXPECT_LT(a["cage_speed"]["spread_slip"].get<double>(), 0.01);
  body["cage_slip"]["seed"] = 2;
  EXPECT_NE(RunRoute("force-profile", body)["cage_speed"]["mean_hz"], a["cage_speed"]["mean_hz"]);
  const ApiError e = RefusalOf("force-profile", {{"cage_slip", {{"mean", 0.3}, {"spread", 0.1}}}});
  EXPECT_EQ(e.status(), 422);
  EXPECT_EQ(e.field(), "cage_slip.mean");
}

TEST(CageSlipRequest, EachTransientBearingReportsItsCage) {
  const json r =
      RunRoute("transient", {{"bearings", {{{"cage_slip", {{"mean", 0.03}}}}, json::object()}},
                             {"duration_s", 0.2},
                             {"sample_rate_hz", 5000},
                             {"include", json::array()}});
  EXPECT_NEAR(r["bearings"][0]["cage_speed"]["mean_slip"].get<double>(), 0.03, 1e-12);
  EXPECT_EQ(r["bearings"][1]["cage_speed"]["mean_slip"], 0.0);
  EXPECT_NEAR(r["bearings"][0]["realised_frequencies"]["bpfo_hz"].get<double>(),
              0.97 * r["bearings"][0]["frequencies"]["bpfo_hz"].get<double>(), 1e-9);
  EXPECT_DOUBLE_EQ(r["bearings"][1]["operating_clearance"]["operating_um"].get<double>(), 41);
}

TEST(RollerLengthRequest, CatalogueEstimateAndTruncationWarning) {
  const json bearing = NormalizeRequest("equilibrium", json::object())["bearing"];
  EXPECT_DOUBLE_EQ(bearing["roller_length_mm"].get<double>(), 0.4 * 33);
  // A new width without a roller length takes the estimate of that width.
  const json wider = NormalizeRequest("equilibrium", {{"bearing", {{"width_mm", 40}}}})["bearing"];
  EXPECT_DOUBLE_EQ(wider["roller_length_mm"].get<double>(), 16);
  const json heavy = RunRoute("equilibrium", {{"load_N", {{"y", -40000}}}});
  ASSERT_EQ(heavy["warnings"].size(), 1u);
  EXPECT_NE(heavy["warnings"][0].get<std::string>().find("longer than the roller"),
            std::string::npos);
  EXPECT_TRUE(RunRoute("equilibrium", json::object())["warnings"].empty());
}

}  // namespace
}  // namespace srblab::api
