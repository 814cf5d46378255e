#include <gtest/gtest.h>

#include "srblab/api/service.h"

namespace srblab::api {
namespace {

using nlohmann::json;

TEST(TransientRoute, DefaultsAreThePapersRotorAndOuterDefectShowsBpfo) {
  const json n = NormalizeRequest(
      "transient",
      {{"duration_s", 0.5},
       {"run_in_s", 0.05},
       {"defects",
        {{{"race", "outer"}, {"semi_axis_a_mm", 30}, {"semi_axis_b_mm", 15}, {"depth_mm", 0.1}}}}});
  EXPECT_DOUBLE_EQ(n["bearings"][0]["position_mm"].get<double>(), 130.0);
  EXPECT_DOUBLE_EQ(n["bearings"][1]["position_mm"].get<double>(), 470.0);
  EXPECT_EQ(n["bearings"][0]["defects"].size(), 1u);
  int calls = 0;
  double last = -1;
  const json r = Compute("transient", n,
                         {.progress =
                              [&](double f) {
                                ++calls;
                                EXPECT_GE(f, last);
                                last = f;
                              },
                          .cancelled = [] { return false; }});
  EXPECT_GT(calls, 20);
  EXPECT_EQ(r["summary"]["termination"], "completed");
  ASSERT_FALSE(r["bearings"][0]["displacement_peaks"].empty());
  EXPECT_EQ(r["bearings"][0]["displacement_peaks"][0]["label"], "BPFO");
  EXPECT_EQ(r["signals"]["t_s"].size(), 10000u);
  for (const auto& name : PlotNames("transient", r))
    EXPECT_NO_THROW(BuildPlot("transient", r, name)) << name;
  EXPECT_FALSE(TrimResult("transient", r, n).contains("signals"));
}

TEST(TransientRoute, CancelStopsTheJob) {
  const json n = NormalizeRequest("transient", {{"duration_s", 2.0}});
  EXPECT_THROW(Compute("transient", n, {.progress = {}, .cancelled = [] { return true; }}),
               Cancelled);
}

TEST(TransientRoute, RefusesConflictingDefectsAndUnorderedBearings) {
  const json both = {{"defects", {json::object()}},
                     {"bearings", {{{"defects", {json::object()}}}, json::object()}}};
  EXPECT_THROW(NormalizeRequest("transient", both), ApiError);
  try {
    NormalizeRequest("transient", {{"bearings", {{{"position_mm", 400}}, {{"position_mm", 100}}}}});
    FAIL();
  } catch (const ApiError& e) {
    EXPECT_EQ(e.status(), 422);
  }
  try {
    NormalizeRequest("transient", {{"bearings", {json::object()}}});
    FAIL();
  } catch (const ApiError& e) {
    EXPECT_EQ(e.code(), "too_few_items");
  }
}

TEST(TransientRoute, StaticLoadsAreCheckedBeforeTheJobAndNamedByTheirField) {
  const json n = NormalizeRequest(
      "transient", {{"loads", {{{"position_mm", 300}, {"force_N", {{"y", -2000}}}}}}});
  ASSERT_EQ(n["loads"].size(), 1u);
  EXPECT_EQ(n["loads"][0]["force_N"]["x"], 0.0);  // absent components default to 0
  try {
    NormalizeRequest("transient", {{"loads", {{{"position_mm", 700}, {"force_N", {{"y", -1}}}}}}});
    FAIL() << "a load beyond the 600 mm shaft was accepted";
  } catch (const ApiError& e) {
    EXPECT_EQ(e.status(), 422);
    EXPECT_EQ(e.field(), "loads[0].position_mm");
  }
  try {
    NormalizeRequest("transient", {{"loads", {{{"position_mm", 300}}}}});
    FAIL() << "a load without a force was accepted";
  } catch (const ApiError& e) {
    EXPECT_EQ(e.status(), 400);
    EXPECT_EQ(e.field(), "loads[0].force_N");
  }
}

TEST(TransientRoute, ALoadOnTheRotorRaisesTheStaticBearingLoads) {
  const json base = {{"duration_s", 0.02}, {"run_in_s", 0.0}, {"sample_rate_hz", 5000}};
  json loaded = base;
  loaded["loads"] = {{{"position_mm", 300}, {"force_N", {{"y", -3000}}}}};
  const json a = Compute("transient", NormalizeRequest("transient", base));
  const json b = Compute("transient", NormalizeRequest("transient", loaded));
  // The symmetric rotor shares a central 3000 N load equally: 1500 N more on each bearing.
  for (int k = 0; k < 2; ++k) {
    const double fa = a["initial_equilibrium"]["bearing_force_N"][k]["y"].get<double>();
    const double fb = b["initial_equilibrium"]["bearing_force_N"][k]["y"].get<double>();
    EXPECT_NEAR(fb - fa, 1500, 1e-6 * 1500) << "bearing " << k;
  }
}

}  // namespace
}  // namespace srblab::api
