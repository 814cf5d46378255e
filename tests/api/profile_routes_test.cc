#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <sstream>

#include "route_runs.h"
#include "srblab/api/service.h"
#include "srblab/api/units.h"
#include "srblab/engine/kinematics.h"

namespace srblab::api {
namespace {

using nlohmann::json;
using route_runs::RefusalOf;
using route_runs::RunRoute;

const json kOuterDefect = {{"race", "outer"},
                           {"position_deg", 270},
                           {"semi_axis_a_mm", 10},
                           {"semi_axis_b_mm", 5},
                           {"depth_mm", 0.05}};

TEST(ForceProfileRoute, OuterDefectPeaksAtBpfoWithFullArraysAndDownloads) {
  const json r = RunRoute("force-profile", {{"defects", {kOuterDefect}}});
  ASSERT_EQ(r["force"]["y_N"].size(), 20000u);
  ASSERT_EQ(r["spectrum"]["f_hz"].size(), 10000u);
  EXPECT_DOUBLE_EQ(r["spectrum"]["resolution_hz"].get<double>(), 1.0);
  ASSERT_FALSE(r["peaks"].empty());
  EXPECT_EQ(r["peaks"][0]["label"], "BPFO");
  // The force carries the ~9 kN mean of the paper's displacement (docs/MODEL.md §4).
  EXPECT_NEAR(r["mean_force_N"]["y"].get<double>(), 9000, 1000);
  std::istringstream csv(BuildCsv("force-profile", r, "force"));
  std::string line;
  int lines = 0;
  while (std::getline(csv, line)) ++lines;
  EXPECT_EQ(lines, 20001);
  const auto plots = PlotNames("force-profile", r);
  EXPECT_EQ(plots.front(), FindRoute("force-profile").main_plot);
  EXPECT_NO_THROW(BuildPlot("force-profile", r, "spectrum"));
}

TEST(ForceProfileRoute, ByDefaultTheBigArraysAreTrimmedAndTheSummaryKept) {
  const json n = NormalizeRequest("force-profile", {{"duration_s", 0.1}});
  EXPECT_EQ(n["include"], json::array());
  const json r = Compute("force-profile", n);
  const json trimmed = TrimResult("force-profile", r, n);
  for (const char* big : {"force", "spectrum", "envelope_spectrum", "roller_loads"}) {
    EXPECT_FALSE(trimmed.contains(big)) << big;
  }
  for (const char* kept : {"peaks", "envelope_peaks", "frequencies", "warnings", "mean_force_N"}) {
    EXPECT_TRUE(trimmed.contains(kept)) << kept;
  }
}

TEST(ForceProfileRoute, IncludeAllReturnsEveryArrayComputedAndNamesAddTheirOwn) {
  const json all = NormalizeRequest("force-profile", {{"duration_s", 0.1}, {"include", {"all"}}});
  const json r = Compute("force-profile", all);
  EXPECT_EQ(TrimResult("force-profile", r, all), r) << "all: nothing dropped";
  EXPECT_FALSE(r.contains("roller_loads")) << "roller_loads is computed only when named";
  const json named = NormalizeRequest("force-profile",
                                      {{"duration_s", 0.1}, {"include", {"all", "roller_loads"}}});
  EXPECT_TRUE(
      TrimResult("force-profile", Compute("force-profile", named), named).contains("roller_loads"));
  const json one = NormalizeRequest("force-profile", {{"duration_s", 0.1}, {"include", {"force"}}});
  const json only_force = TrimResult("force-profile", r, one);
  EXPECT_TRUE(only_force.contains("force"));
  EXPECT_FALSE(only_force.contains("spectrum"));
}

TEST(ForceProfileRoute, LoadInsteadOfDisplacementIsSolvedOnce) {
  const json r = RunRoute("force-profile", {{"load_N", {{"y", -9000}}}, {"duration_s", 0.05}});
  EXPECT_EQ(r["equilibrium"]["status"], "converged");
  // With no defect the bearing carries the load on average (varying compliance aside).
  EXPECT_NEAR(r["mean_force_N"]["y"].get<double>(), 9000, 50);
}

TEST(ForceProfileRoute, RefusesBadRequestsBeforeWork) {
  EXPECT_EQ(RefusalOf("force-profile", {{"load_N", {{"y", -1}}}, {"displacement_um", {{"y", -30}}}})
                .code(),
            "conflicting_fields");
  const ApiError big = RefusalOf("force-profile", {{"duration_s", 60}, {"sample_rate_hz", 1e6}});
  EXPECT_EQ(big.status(), 413);
  EXPECT_EQ(big.field(), "duration_s");
  // a²/b = 1²/5 mm < d_r/2: the roller cannot follow the defect surface.
  const ApiError sharp =
      RefusalOf("force-profile", {{"defects", {{{"semi_axis_a_mm", 1}, {"semi_axis_b_mm", 5}}}}});
  EXPECT_EQ(sharp.status(), 422);
  EXPECT_EQ(sharp.field(), "defects[0]");
  const ApiError deep = RefusalOf(
      "force-profile",
      {{"defects", {{{"semi_axis_b_mm", 0.1}, {"semi_axis_a_mm", 10}, {"depth_mm", 0.2}}}}});
  EXPECT_EQ(deep.status(), 422);
  EXPECT_EQ(RefusalOf("force-profile", {{"defects", {{{"length_mm", 3}}}}}).field(),
            "defects[0].length_mm");
  EXPECT_EQ(RefusalOf("force-profile", {{"defects", {{{"race", "middle"}}}}}).field(),
            "defects[0].race");
  EXPECT_EQ(RefusalOf("force-profile", {{"envelope", {{"band_high_hz", 15000}}}}).field(),
            "envelope.band_high_hz");
}

TEST(SweepsRoute, BpfoAmplitudeGrowsWithDepth) {
  const json r = RunRoute(
      "sweeps", {{"base", {{"duration_s", 0.5}, {"defects", {kOuterDefect}}}},
                 {"vary", {{"parameter", "defects[0].depth_mm"}, {"values", {0.05, 0.10, 0.15}}}}});
  ASSERT_EQ(r["cases"].size(), 3u);
  const double a = r["cases"][0]["bpfo_amplitude_N"], b = r["cases"][1]["bpfo_amplitude_N"],
               c = r["cases"][2]["bpfo_amplitude_N"];
  EXPECT_LT(a, b);
  EXPECT_LT(b, c);
  EXPECT_NO_THROW(BuildPlot("sweeps", r, "spectra"));
  EXPECT_NO_THROW(BuildPlot("sweeps", r, "trend"));
}

TEST(SweepsRoute, RefusesBadPathsAndBadValuesBeforeQueueing) {
  EXPECT_EQ(RefusalOf("sweeps", {{"vary", {{"parameter", "defects[3].depth_mm"}}}}).code(),
            "bad_path");
  EXPECT_EQ(RefusalOf("sweeps", {{"vary", {{"parameter", "../etc"}}}}).code(), "bad_path");
  EXPECT_EQ(RefusalOf("sweeps", {{"vary", {{"parameter", "window"}}}}).code(), "bad_path");
  const ApiError e =
      RefusalOf("sweeps", {{"vary", {{"parameter", "speed_rpm"}, {"values", {750, -5}}}}});
  EXPECT_EQ(e.status(), 400);
  EXPECT_EQ(e.field(), "base.speed_rpm");
}

TEST(SweepsRoute, NormalizedRequestIsStable) {
  const json once = NormalizeRequest("sweeps", json::object());
  EXPECT_EQ(NormalizeRequest("sweeps", once), once);
}

}  // namespace
}  // namespace srblab::api
