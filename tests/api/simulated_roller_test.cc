// The model's own roller defects, through the sensor route (POST /v1/signal: force profile →
// housing mode → shaft harmonic → noise at 10 dB SNR), diagnosed by run id with the defaults:
// a rolling element fault, over a grid of spall sizes, record lengths and noise seeds. A tool
// whose simulator and diagnosis disagree on the same bearing cannot be trusted on either.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "srblab/api/service.h"

namespace srblab::api {
namespace {

using nlohmann::json;

StoredRun RunOf(const std::string& route, const json& body, const RunLookup& runs = nullptr) {
  const json request = NormalizeRequest(route, body, runs);
  return {route, request, Compute(route, request)};
}

constexpr char kRunId[] = "00000000bbbbbbbb";

struct RecordLength {
  const char* name;
  double duration_s, sample_rate_hz;
};
constexpr RecordLength kOneSecond{"1s_20kHz", 1, 20000};
constexpr RecordLength kTwoSeconds{"2s_40kHz", 2, 40000};

struct RollerCase {
  const char* name;
  json defect;  // on the roller, 0.05 mm deep
  RecordLength record;
  int seed;
};

json Rectangular(double length_mm) {
  return {
      {"race", "roller"}, {"shape", "rectangular"}, {"length_mm", length_mm}, {"depth_mm", 0.05}};
}
json Ellipse(double a_mm, double b_mm) {
  return {
      {"race", "roller"}, {"semi_axis_a_mm", a_mm}, {"semi_axis_b_mm", b_mm}, {"depth_mm", 0.05}};
}

// The signal of the runs: a 22216-EK at 750 rpm, a 3 kHz housing mode, a shaft harmonic,
// 10 dB SNR.
json SensorRequest(const RollerCase& c) {
  return {{"force_profile",
           {{"speed_rpm", 750},
            {"duration_s", c.record.duration_s},
            {"sample_rate_hz", c.record.sample_rate_hz},
            {"defects", json::array({c.defect})},
            {"include", json::array()}}},
          {"modes", {{{"frequency_hz", 3000}, {"damping_ratio", 0.05}, {"peak_gain", 1}}}},
          {"shaft_harmonics", {{{"order", 1}, {"amplitude_m_per_s2", 0.5}}}},
          {"snr_db", 10},
          {"seed", c.seed}};
}

json DiagnosisByRunId(const StoredRun& signal) {
  const RunLookup runs = [signal](const std::string& id) -> StoredRun {
    if (id == kRunId) return signal;
    throw ApiError(404, "unknown_run", "no run with id " + id, "id");
  };
  const json request = NormalizeRequest(
      "diagnose", {{"source", {{"run_id", kRunId}}}, {"include", json::array()}}, runs);
  return Compute("diagnose", request)["diagnosis"];
}

class SimulatedRollerDefect : public ::testing::TestWithParam<RollerCase> {};

TEST_P(SimulatedRollerDefect, IsARollingElementFaultWithTheDefaults) {
  const RollerCase& c = GetParam();
  const json d = DiagnosisByRunId(RunOf("signal", SensorRequest(c)));
  EXPECT_EQ(d["verdict"], "rolling_element") << d["summary"];
  EXPECT_EQ(d["prewhitening"] == "cepstral" || d["prewhitening"] == "autoregressive" ||
                d["prewhitening"] == "none",
            true);
  EXPECT_EQ(d["candidates"].size(), 9u) << d["summary"];
}

// A 1.5 mm spall on a 1 s record is at the edge of what it resolves: inconclusive is allowed
// (with the rolling element among the suspects), another part as the verdict never.
TEST(SimulatedRollerDefect, ASmallSpallOnAShortRecordNamesNoOtherPart) {
  for (int seed : {3, 4}) {
    const json d =
        DiagnosisByRunId(RunOf("signal", SensorRequest({"", Rectangular(1.5), kOneSecond, seed})));
    ASSERT_TRUE(d["verdict"] == "rolling_element" || d["verdict"] == "inconclusive")
        << d["summary"];
    if (d["verdict"] == "inconclusive") {
      const json& s = d["suspects"];
      EXPECT_NE(std::find(s.begin(), s.end(), json("rolling_element")), s.end()) << d["summary"];
    }
  }
}

std::vector<RollerCase> Grid() {
  std::vector<RollerCase> out;
  const std::vector<std::pair<const char*, json>> defects = {{"rect2mm", Rectangular(2)},
                                                             {"rect3mm", Rectangular(3)},
                                                             {"rect4mm", Rectangular(4)},
                                                             {"ellipse10x5", Ellipse(10, 5)},
                                                             {"ellipse20x10", Ellipse(20, 10)}};
  for (const auto& [name, defect] : defects) {
    for (const RecordLength& record : {kOneSecond, kTwoSeconds}) {
      for (int seed : {3, 4}) {
        // The 2 s records cost 4 × a 1 s one: one seed of them.
        if (record.duration_s > 1 && seed != 3) continue;
        out.push_back({name, defect, record, seed});
      }
    }
  }
  return out;
}

INSTANTIATE_TEST_SUITE_P(Grid, SimulatedRollerDefect, ::testing::ValuesIn(Grid()),
                         [](const auto& info) {
                           return std::string(info.param.name) + "_" + info.param.record.name +
                                  "_seed" + std::to_string(info.param.seed);
                         });

}  // namespace
}  // namespace srblab::api
