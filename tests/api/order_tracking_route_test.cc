// Order tracking through the diagnose route: a stored run-up's own speed profile, a tachometer
// channel in JSON and in a multichannel CSV body, the order spectrum's plot and table, and the
// refusals naming their field.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <sstream>

#include "srblab/api/service.h"
#include "srblab/api/units.h"
#include "srblab/engine/kinematics.h"

namespace srblab::api {
namespace {

using nlohmann::json;
using std::numbers::pi;

const json kOuterSpall = {
    {"race", "outer"}, {"semi_axis_a_mm", 10}, {"semi_axis_b_mm", 5}, {"depth_mm", 0.05}};
// 600 → 1200 rpm over the 2 s record: 30 revolutions.
const json kRunUp = {{"ramp", {{"start_rpm", 600}, {"end_rpm", 1200}, {"duration_s", 2}}}};
constexpr double kDuration = 2, kFs = 20000;

StoredRun RunOf(const std::string& route, const json& body) {
  const json request = NormalizeRequest(route, body);
  return {route, request, Compute(route, request)};
}

RunLookup LookupOf(const StoredRun& run) {
  return [run](const std::string&) -> StoredRun { return run; };
}

double BpfoOrder() {
  const auto f = engine::CalcCharacteristicFrequencies(engine::Bearing22216EK(), {.inner = 1});
  return f.bpfo_hz / f.shaft_hz;
}

// Once-per-revolution pulses of the ramp: high for the first tenth of every turn.
json Tachometer() {
  json tach = json::array();
  for (int i = 0; i < kDuration * kFs; ++i) {
    const double t = i / kFs, turns = 10 * t + 2.5 * t * t;  // ∫ (10 + 5 t) dt rev
    tach.push_back(turns - std::floor(turns) < 0.1 ? 1.0 : 0.0);
  }
  return tach;
}

const StoredRun& RunUp() {
  static const StoredRun run = RunOf("force-profile", {{"defects", {kOuterSpall}},
                                                       {"duration_s", kDuration},
                                                       {"speed_profile", kRunUp},
                                                       {"include", {"force"}}});
  return run;
}

json RunRoute(const json& signal, const json& tachometer) {
  return Compute("diagnose", NormalizeRequest("diagnose", {{"signal", signal},
                                                           {"sample_rate_hz", kFs},
                                                           {"tachometer", tachometer}}));
}

// speed_tolerance_rpm: from a profile the speeds are the angle's steps between samples, the
// speed half a sample off the record's ends: the ramp's 300 rpm/s over two samples, 0.03 rpm;
// a tachometer knows nothing before its first pulse or
// after its last and holds the speed there: off by up to the ramp's 300 rpm/s over one
// revolution (~0.1 s at the start, 0.05 s at the end), 30 rpm.
void ExpectOuterRaceInOrders(const json& r, double speed_tolerance_rpm = 0.03) {
  const json& o = r["diagnosis"]["order_tracking"];
  ASSERT_EQ(o["verdict"], "outer_race") << o["summary"];
  EXPECT_EQ(r["diagnosis"]["verdict"], "outer_race");
  // No slip in the simulation: the kinematic order, within a bin of the 30-revolution record.
  EXPECT_NEAR(o["faults"][0]["found_orders"].get<double>(), BpfoOrder(), 1 / 30.0);
  EXPECT_NEAR(o["shaft_speed"]["min_rpm"].get<double>(), 600, speed_tolerance_rpm);
  EXPECT_NEAR(o["shaft_speed"]["max_rpm"].get<double>(), 1200, speed_tolerance_rpm);
}

TEST(OrderTrackingRoute, AStoredRunUpIsDiagnosedInOrdersWithItsOwnProfile) {
  const json n = NormalizeRequest("diagnose", {{"source", {{"run_id", "00000000aaaaaaaa"}}}},
                                  LookupOf(RunUp()));
  ASSERT_TRUE(n.contains("speed_profile"));
  const json r = Compute("diagnose", n);
  ExpectOuterRaceInOrders(r);
  EXPECT_EQ(r["diagnosis"]["order_tracking"]["source"], "speed_profile");
  const auto plots = PlotNames("diagnose", r);
  ASSERT_NE(std::find(plots.begin(), plots.end(), "envelope_order_spectrum"), plots.end());
  EXPECT_NO_THROW(BuildPlot("diagnose", r, "envelope_order_spectrum"));
  EXPECT_EQ(BuildCsv("diagnose", r, "envelope_order_spectrum").rfind("order,amplitude", 0), 0u);
}

TEST(OrderTrackingRoute, ATachometerChannelTracksTheOrdersInJsonAndInCsv) {
  const json& force = RunUp().result["force"]["y_N"];
  const json tach = Tachometer();
  constexpr double kTachometerSpeedTolerance = 31;  // rpm, see ExpectOuterRaceInOrders
  ExpectOuterRaceInOrders(RunRoute(force, tach), kTachometerSpeedTolerance);
  std::ostringstream csv;
  csv << "force_N,tach\n";
  for (size_t i = 0; i < force.size(); ++i) csv << force[i].get<double>() << "," << tach[i] << "\n";
  const json body = SignalRequestFromBody(MediaType::kCsv, csv.str(),
                                          {{"tachometer_channel", 1}, {"sample_rate_hz", kFs}});
  ASSERT_EQ(body["tachometer"].size(), force.size());
  const json r = Compute("diagnose", NormalizeRequest("diagnose", body));
  EXPECT_EQ(r["diagnosis"]["order_tracking"]["source"], "tachometer");
  ExpectOuterRaceInOrders(r, kTachometerSpeedTolerance);
}

std::string RefusedField(const json& body) {
  try {
    Compute("diagnose", NormalizeRequest("diagnose", body));
  } catch (const ApiError& e) {
    return e.field();
  }
  return "accepted";
}

TEST(OrderTrackingRoute, RefusalsNameTheirField) {
  json signal = json::array();
  for (int i = 0; i < 4000; ++i) signal.push_back(std::sin(i * 0.3));
  EXPECT_EQ(RefusedField({{"signal", signal}, {"tachometer", json::array({1, 0})}}), "tachometer");
  EXPECT_EQ(RefusedField({{"signal", signal},
                          {"tachometer", json(std::vector<double>(4000, 0.0))},
                          {"speed_profile", kRunUp}}),
            "tachometer");
  // A flat channel has no pulses.
  EXPECT_EQ(
      RefusedField({{"signal", signal}, {"tachometer", json(std::vector<double>(4000, 0.0))}}),
      "tachometer");
  // 0.2 s at 600 rpm is 2 revolutions: too few to track.
  EXPECT_EQ(RefusedField({{"signal", signal}, {"speed_profile", kRunUp}}), "speed_profile");
}

}  // namespace
}  // namespace srblab::api
