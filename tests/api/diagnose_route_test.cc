// POST /v1/diagnose through the api (NormalizeRequest + Compute, as the server and `srblab run`
// call it): the four measured records of tests/testdata/measured/ give their known verdicts at
// their true lines; the request fields do what they say; a stored run's signal (`source`) is
// diagnosed; the plots and tables show the diagnosis. The server-level tests (media types,
// status codes of the store) are tests/http/diagnose_test.cc and
// tests/http/measured_records_test.py.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <numeric>
#include <sstream>
#include <string>

#include "srblab/api/service.h"
#include "srblab/api/units.h"
#include "srblab/engine/kinematics.h"

namespace srblab::api {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;

// The found line within 1 % of the true one: the diagnosis's acceptance (docs/DIAGNOSIS.md).
constexpr double kFoundLineTolerance = 0.01;

// tests/testdata/measured/README.md: the bearings by their published kinematic dimensions (the
// other dimensions, which the fault frequencies do not depend on, stay the 22216-EK's).
const json kZa2115 = {{"name", "Rexnord ZA-2115"},  {"rows", 2},
                      {"rollers_per_row", 16},      {"roller_diameter_mm", 8.407},
                      {"pitch_diameter_mm", 71.50}, {"contact_angle_deg", 15.17}};
const json kSkf6205 = {{"name", "SKF 6205-2RS JEM"}, {"rows", 1},
                       {"rollers_per_row", 9},       {"roller_diameter_mm", 7.94},
                       {"pitch_diameter_mm", 39.04}, {"contact_angle_deg", 0}};

json ReadRecord(const std::string& name) {
  std::ifstream in(std::string(SRBLAB_TESTDATA_DIR) + "/measured/" + name);
  json x = json::array();
  double v;
  while (in >> v) x.push_back(v);
  return x;
}

struct MeasuredCase {
  const char* name;  // test name
  const char* file;
  double sample_rate_hz, speed_rpm;
  json bearing;
  const char* verdict;
  double line_hz;  // the known fault line (README), 0 for healthy
};

const MeasuredCase kMeasured[] = {
    {"ImsOuterRace", "ims_test3_outer_20k_2000rpm.csv", 20000, 2000, kZa2115, "outer_race", 230.5},
    {"ImsHealthy", "ims_test3_healthy_20k_2000rpm.csv", 20000, 2000, kZa2115, "healthy", 0},
    {"Cwru130OuterRace", "cwru_130_outer_12k_1796rpm.csv", 12000, 1796, kSkf6205, "outer_race",
     107.6},
    {"Cwru105InnerRace", "cwru_105_inner_12k_1797rpm.csv", 12000, 1797, kSkf6205, "inner_race",
     161.7},
};

json MeasuredBody(const MeasuredCase& c) {
  return {{"signal", ReadRecord(c.file)},
          {"sample_rate_hz", c.sample_rate_hz},
          {"speed_rpm", c.speed_rpm},
          {"signal_unit", "g"},
          {"bearing", c.bearing}};
}

// Each record is diagnosed once per test binary.
const json& MeasuredResult(const MeasuredCase& c) {
  static std::map<std::string, json> results;
  auto it = results.find(c.name);
  if (it == results.end()) {
    it = results.emplace(c.name, Compute("diagnose", NormalizeRequest("diagnose", MeasuredBody(c))))
             .first;
  }
  return it->second;
}

const MeasuredCase& Measured(const std::string& name) {
  for (const MeasuredCase& c : kMeasured) {
    if (name == c.name) return c;
  }
  throw std::logic_error("no measured case " + name);
}

ApiError RefusalOf(const json& body, const RunLookup& runs = nullptr) {
  try {
    NormalizeRequest("diagnose", body, runs);
  } catch (const ApiError& e) {
    return e;
  }
  return ApiError(0, "", "");
}

class DiagnoseMeasuredRecord : public ::testing::TestWithParam<MeasuredCase> {};

TEST_P(DiagnoseMeasuredRecord, GivesItsKnownVerdictAtItsTrueLine) {
  const MeasuredCase& c = GetParam();
  const json& d = MeasuredResult(c)["diagnosis"];
  EXPECT_EQ(d["verdict"], c.verdict) << d["summary"];
  EXPECT_FALSE(d["summary"].get<std::string>().empty());
  if (c.line_hz == 0) {
    EXPECT_TRUE(d["faults"].empty()) << d["summary"];
    return;
  }
  ASSERT_FALSE(d["faults"].empty());
  const json& top = d["faults"][0];
  EXPECT_EQ(top["type"], c.verdict);
  EXPECT_NEAR(top["found_hz"].get<double>(), c.line_hz, kFoundLineTolerance * c.line_hz);
  EXPECT_EQ(top["status"], "clear");
}

INSTANTIATE_TEST_SUITE_P(Records, DiagnoseMeasuredRecord, ::testing::ValuesIn(kMeasured),
                         [](const auto& info) { return std::string(info.param.name); });

// Labelled on the kinematic BPFO, the IMS lines 230.5, 461, 691 Hz read BPFI-2xfR, 4xBSF-3xfR...
TEST(DiagnoseRoute, LabelsFollowTheSlippedLine) {
  const json& r = MeasuredResult(Measured("ImsOuterRace"));
  std::map<int, std::string> labels;  // harmonic order → the label of the peak there
  const double found = r["diagnosis"]["faults"][0]["found_hz"];
  for (const json& p : r["envelope_peaks"]) {
    const double order = p["f_hz"].get<double>() / found;
    if (std::abs(order - std::round(order)) < 0.01) labels[std::lround(order)] = p["label"];
  }
  EXPECT_EQ(labels[1], "BPFO");
  EXPECT_EQ(labels[2], "2xBPFO");
  EXPECT_EQ(labels[3], "3xBPFO");
  // The labels' fundamental is the found one; the kinematic one stays reported beside it.
  EXPECT_EQ(r["found_frequencies"]["bpfo_hz"], found);
  EXPECT_NEAR(r["frequencies"]["bpfo_hz"].get<double>(), 236.40, 0.01);
}

TEST(DiagnoseRoute, FaultsAreTheClearFamiliesInTheVerdictsWordsSortedByScore) {
  const json& d = MeasuredResult(Measured("Cwru105InnerRace"))["diagnosis"];
  ASSERT_EQ(d["families"].size(), 4u);
  for (std::size_t i = 1; i < d["families"].size(); ++i) {
    EXPECT_GE(d["families"][i - 1]["score"].get<double>(), d["families"][i]["score"].get<double>());
  }
  std::size_t clear = 0;
  for (const json& f : d["families"]) {
    clear += f["status"] == "clear";
    // slip_percent is the found fundamental's offset from the kinematic one.
    EXPECT_NEAR(f["slip_percent"].get<double>(),
                100 * (f["found_hz"].get<double>() / f["kinematic_hz"].get<double>() - 1), 1e-9);
  }
  EXPECT_EQ(d["faults"].size(), clear);
  const json& inner = d["faults"][0];
  EXPECT_EQ(inner["type"], d["verdict"]);
  EXPECT_FALSE(inner["sidebands"].empty());  // an inner race fault is modulated at f_R
  for (const json& h : inner["harmonics"]) {
    EXPECT_NEAR(
        h["f_hz"].get<double>(), h["order"].get<int>() * inner["found_hz"].get<double>(),
        2 * MeasuredResult(Measured("Cwru105InnerRace"))["envelope_spectrum"]["resolution_hz"]
                .get<double>());
    EXPECT_GT(h["above_background_dB"].get<double>(), 0);
  }
  EXPECT_EQ(d["thresholds"]["family_score"], 3.0);
  EXPECT_EQ(d["band"]["chosen_by"], "kurtogram");
  EXPECT_FALSE(d["band"]["reason"].get<std::string>().empty());
  const double lo = d["band_hz"][0], hi = d["band_hz"][1];
  EXPECT_LT(lo, hi);
  EXPECT_LE(hi, 6000);
}

// (1 + μ cos 2π f_m t) sin 2π f_c t: |x_a|² = 1 + μ²/2 + 2μ cos 2π f_m t + (μ²/2) cos 4π f_m t, a
// squared-envelope line of 2μ at f_m (Hann window, between bins: within its 1.42 dB scallop).
TEST(DiagnoseRoute, SquaredEnvelopeOfAModulatedCarrierHasItsClosedFormLine) {
  const double fs = 20000, mu = 0.25;
  const double bpfo = engine::CalcCharacteristicFrequencies(
                          engine::Bearing22216EK(), {.inner = units::RpmToRadS(750), .outer = 0})
                          .bpfo_hz;
  json signal = json::array();
  for (int i = 0; i < 20000; ++i) {
    const double t = i / fs;
    signal.push_back((1 + mu * std::cos(2 * M_PI * bpfo * t)) * std::sin(2 * M_PI * 3000 * t));
  }
  const json r = Compute("diagnose", NormalizeRequest("diagnose", {{"signal", signal},
                                                                   {"sample_rate_hz", fs},
                                                                   {"band_hz", {2000, 4000}},
                                                                   {"prewhitening", "none"}}));
  ASSERT_FALSE(r["envelope_peaks"].empty());
  const json& top = r["envelope_peaks"][0];
  EXPECT_EQ(top["label"], "BPFO");
  constexpr double kHannScallopDb = 1.42;
  EXPECT_GT(top["amplitude"].get<double>(), 2 * mu * std::pow(10, -kHannScallopDb / 20) * 0.99);
  EXPECT_LT(top["amplitude"].get<double>(), 2 * mu * 1.01);
  EXPECT_EQ(r["diagnosis"]["band"]["chosen_by"], "request");
  EXPECT_EQ(r["diagnosis"]["band_hz"], json({2000.0, 4000.0}));
  // RMS of the AM carrier: sqrt((1 + μ²/2) / 2).
  EXPECT_NEAR(r["statistics"]["rms"].get<double>(), std::sqrt((1 + mu * mu / 2) / 2), 0.01);
}

// The IMS line sits 2.3 % under the kinematic BPFO: a slip band narrower than that misses it.
TEST(DiagnoseRoute, TheSlipBandBoundsTheSearch) {
  json body = MeasuredBody(Measured("ImsOuterRace"));
  body["slip_band_percent"] = 1;
  const json narrow = Compute("diagnose", NormalizeRequest("diagnose", body));
  EXPECT_NE(narrow["diagnosis"]["verdict"], "outer_race") << narrow["diagnosis"]["summary"];
  EXPECT_EQ(narrow["diagnosis"]["slip_band_percent"], 1.0);
  EXPECT_EQ(MeasuredResult(Measured("ImsOuterRace"))["diagnosis"]["slip_band_percent"], 3.0);
}

TEST(DiagnoseRoute, ThePrewhiteningIsTheRequestsAndTheVerdictHolds) {
  for (const char* p : {"none", "autoregressive"}) {
    json body = MeasuredBody(Measured("Cwru130OuterRace"));
    body["prewhitening"] = p;
    const json d = Compute("diagnose", NormalizeRequest("diagnose", body))["diagnosis"];
    EXPECT_EQ(d["prewhitening"], p);
    EXPECT_EQ(d["verdict"], "outer_race") << p;
    EXPECT_EQ(d.contains("ar_order"), std::string(p) == "autoregressive");
  }
}

TEST(DiagnoseRoute, RefusesBadFieldsNamingThem) {
  json body = MeasuredBody(Measured("ImsHealthy"));
  auto with = [&](const char* key, json value) {
    json b = body;
    b[key] = std::move(value);
    return RefusalOf(b);
  };
  EXPECT_EQ(with("band_hz", {5000, 12000}).field(), "band_hz");  // above half of 20 kHz
  EXPECT_EQ(with("band_hz", {5000, 4000}).field(), "band_hz");
  EXPECT_EQ(with("band_hz", {5000, 5001}).field(), "band_hz");  // two bins are 1.95 Hz
  EXPECT_EQ(with("band_hz", {5000}).code(), "too_few_items");
  EXPECT_EQ(with("slip_band_percent", 25).code(), "out_of_range");
  EXPECT_EQ(with("prewhitening", "wiener").code(), "not_allowed");
  const ApiError envelope = with("envelope", {{"band_low_hz", 2000}});
  EXPECT_EQ(envelope.field(), "envelope");
  EXPECT_THAT(envelope.what(), HasSubstr("band_hz"));
  EXPECT_EQ(with("signal", json::array({1, 2, 3})).code(), "too_few_items");
  const ApiError nothing = RefusalOf(json::object());
  EXPECT_EQ(nothing.code(), "missing_field");
  EXPECT_THAT(nothing.what(), HasSubstr("source"));
  // Both rings at the same speed: nothing rolls, there are no fault frequencies.
  json still = body;
  still["outer_speed_rpm"] = 2000;
  const json n = NormalizeRequest("diagnose", still);
  try {
    Compute("diagnose", n);
    ADD_FAILURE() << "a bearing that does not roll was diagnosed";
  } catch (const ApiError& e) {
    EXPECT_EQ(e.status(), 422);
    EXPECT_EQ(e.field(), "speed_rpm");
  }
}

// --- A stored run's signal (source) -------------------------------------------------------------

StoredRun RunOf(const std::string& route, const json& body) {
  const json request = NormalizeRequest(route, body);
  return {route, request, Compute(route, request)};
}

RunLookup LookupOf(const StoredRun& run) {
  return [run](const std::string& id) -> StoredRun {
    if (id == "00000000aaaaaaaa") return run;
    if (id == "00000000bbbbbbbb") throw ApiError(409, "run_not_done", "run is running", "id");
    if (id == "00000000cccccccc") throw ApiError(410, "run_evicted", "run was evicted", "id");
    throw ApiError(404, "unknown_run", "no run with id " + id, "id");
  };
}

const json kOuterSpall = {
    {"race", "outer"}, {"semi_axis_a_mm", 10}, {"semi_axis_b_mm", 5}, {"depth_mm", 0.05}};

double Bpfo22216(double rpm) {
  return engine::CalcCharacteristicFrequencies(engine::Bearing22216EK(),
                                               {.inner = units::RpmToRadS(rpm), .outer = 0})
      .bpfo_hz;
}

TEST(DiagnoseSource, ASimulatedOuterRaceSpallIsAnOuterRaceFaultAtBpfo) {
  const StoredRun profile =
      RunOf("force-profile", {{"defects", {kOuterSpall}}, {"include", json::array()}});
  const json n = NormalizeRequest(
      "diagnose", {{"source", {{"run_id", "00000000AAAAAAAA"}}}, {"include", json::array()}},
      LookupOf(profile));
  EXPECT_EQ(n["source"], json({{"run_id", "00000000aaaaaaaa"}, {"channel", "force.y"}}));
  EXPECT_EQ(n["signal"], profile.result["force"]["y_N"]);
  EXPECT_EQ(n["sample_rate_hz"], profile.request["sample_rate_hz"]);
  EXPECT_EQ(n["bearing"], profile.request["bearing"]);
  const json r = Compute("diagnose", n);
  EXPECT_EQ(r["signal_unit"], "N");
  EXPECT_EQ(r["source"], n["source"]);
  const json& d = r["diagnosis"];
  ASSERT_EQ(d["verdict"], "outer_race") << d["summary"];
  // The simulation has no slip: the line is the kinematic BPFO, within one bin of the record.
  const double resolution = 1 / profile.request["duration_s"].get<double>();
  EXPECT_NEAR(d["faults"][0]["found_hz"].get<double>(), Bpfo22216(750), resolution);
}

// Cage slip (docs/MODEL.md §12) slows the cage, and with it the rate at which rollers pass an
// outer race defect: BPFO = N f_c moves by the slip itself, the shaft stays at speed. The
// diagnosis is told the shaft speed only (from the run) and must find the line where it moved.
TEST(DiagnoseSource, AnOuterRaceSpallWithTwoPercentCageSlipIsFoundAtTheSlippedBpfo) {
  constexpr double kSlip = 0.02;
  const StoredRun profile = RunOf(
      "force-profile",
      {{"defects", {kOuterSpall}}, {"cage_slip", {{"mean", kSlip}}}, {"include", json::array()}});
  const json r = Compute("diagnose", NormalizeRequest("diagnose",
                                                      {{"source", {{"run_id", "00000000aaaaaaaa"}}},
                                                       {"include", json::array()}},
                                                      LookupOf(profile)));
  const json& d = r["diagnosis"];
  ASSERT_EQ(d["verdict"], "outer_race") << d["summary"];
  const json& outer = d["faults"][0];
  constexpr double kTolerance = 0.001;  // a twentieth of the slip, a fifth of a bin at 114 Hz
  EXPECT_NEAR(outer["found_hz"].get<double>(), (1 - kSlip) * Bpfo22216(750),
              kTolerance * Bpfo22216(750));
  EXPECT_NEAR(outer["slip_percent"].get<double>(), -100 * kSlip, 100 * kTolerance);
  EXPECT_NEAR(outer["kinematic_hz"].get<double>(), Bpfo22216(750), 1e-9);
}

TEST(DiagnoseSource, ATransientChannelIsThatBearingsSignalOnThatBearing) {
  const StoredRun transient =
      RunOf("transient", {{"duration_s", 0.05}, {"run_in_s", 0.01}, {"include", json::array()}});
  const json n = NormalizeRequest(
      "diagnose",
      {{"source", {{"run_id", "00000000aaaaaaaa"}, {"channel", "bearings[1].force.x"}}}},
      LookupOf(transient));
  EXPECT_EQ(n["signal"], transient.result["signals"]["bearings"][1]["force"]["x_N"]);
  EXPECT_EQ(n["sample_rate_hz"], transient.result["sample_rate_hz"]);
  EXPECT_EQ(n["bearing"], transient.request["bearings"][1]["bearing"]);
  EXPECT_EQ(n["speed_rpm"], transient.request["speed_rpm"]);
  EXPECT_EQ(n["signal_unit"], "N");
  const json a = NormalizeRequest("diagnose", {{"source", {{"run_id", "00000000aaaaaaaa"}}}},
                                  LookupOf(transient));
  EXPECT_EQ(a["source"]["channel"], "bearings[0].acceleration.y");
  EXPECT_EQ(a["signal"], transient.result["signals"]["bearings"][0]["acceleration"]["y_m_per_s2"]);
  EXPECT_EQ(a["signal_unit"], "m/s^2");
}

TEST(DiagnoseSource, RefusalsNameTheSourceField) {
  const StoredRun profile =
      RunOf("force-profile", {{"duration_s", 0.1}, {"include", json::array()}});
  const RunLookup runs = LookupOf(profile);
  auto source = [](const char* id, json more = json::object()) {
    json s = {{"run_id", id}};
    s.update(more);
    return json{{"source", s}};
  };
  const ApiError channel = RefusalOf(source("00000000aaaaaaaa", {{"channel", "force.w"}}), runs);
  EXPECT_EQ(channel.status(), 400);
  EXPECT_EQ(channel.field(), "source.channel");
  EXPECT_THAT(channel.what(), HasSubstr("force.x, force.y, force.z"));
  for (const auto& [id, status] : std::map<std::string, int>{
           {"00000000bbbbbbbb", 409}, {"00000000cccccccc", 410}, {"00000000dddddddd", 404}}) {
    const ApiError e = RefusalOf(source(id.c_str()), runs);
    EXPECT_EQ(e.status(), status) << id;
    EXPECT_EQ(e.field(), "source.run_id") << id;
  }
  EXPECT_EQ(RefusalOf(source("not-hex!"), runs).code(), "invalid_run_id");
  EXPECT_EQ(RefusalOf(source("00000000aaaaaaaa")).code(), "no_run_store");
  json both = source("00000000aaaaaaaa");
  both["signal"] = json::array();
  EXPECT_EQ(RefusalOf(both, runs).code(), "conflicting_fields");
  json rate = source("00000000aaaaaaaa");
  rate["sample_rate_hz"] = 10000;  // the run is sampled at 20 kHz
  EXPECT_EQ(RefusalOf(rate, runs).field(), "sample_rate_hz");
  const ApiError equilibrium =
      RefusalOf(source("00000000aaaaaaaa"), LookupOf(RunOf("equilibrium", json::object())));
  EXPECT_EQ(equilibrium.status(), 422);
  EXPECT_EQ(equilibrium.code(), "unusable_source");
  StoredRun broken = profile;
  broken.result.erase("force");
  EXPECT_EQ(RefusalOf(source("00000000aaaaaaaa"), LookupOf(broken)).status(), 409);
}

// --- Plots and tables ------------------------------------------------------------------------

TEST(DiagnosePlots, TheEnvelopeSpectrumShowsTheFoundCombAndTheVerdict) {
  const json& r = MeasuredResult(Measured("Cwru130OuterRace"));
  const render::Figure fig = BuildPlot("diagnose", r, "envelope_spectrum");
  EXPECT_THAT(fig.title, HasSubstr("outer race"));
  EXPECT_THAT(fig.title, HasSubstr("BPFO"));
  ASSERT_EQ(fig.panels.size(), 1u);
  const render::Panel& p = fig.panels[0];
  ASSERT_EQ(p.series.size(), 2u);  // the SES and its background
  for (const json& h : r["diagnosis"]["faults"][0]["harmonics"]) {
    const std::string label =
        h["order"] == 1 ? "BPFO" : std::to_string(h["order"].get<int>()) + "xBPFO";
    bool cursor = false;
    for (const render::Marker& m : p.markers) {
      cursor = cursor || (m.label == label && m.x == h["f_hz"].get<double>());
    }
    EXPECT_TRUE(cursor) << label;
  }
  const json& healthy = MeasuredResult(Measured("ImsHealthy"));
  EXPECT_THAT(BuildPlot("diagnose", healthy, "envelope_spectrum").title, HasSubstr("healthy"));
}

// Row r of the kurtogram has N_r = 2^k or 3·2^(k−1) bands of (f_s/2)/N_r; every cell of the heat
// map under band i of row r holds that band's kurtosis.
TEST(DiagnosePlots, TheKurtogramIsALevelByFrequencyHeatMapOfItsBands) {
  const json& r = MeasuredResult(Measured("ImsOuterRace"));
  const json& k = r["kurtogram"];
  const render::Figure fig = BuildPlot("diagnose", r, "kurtogram");
  ASSERT_EQ(fig.panels.size(), 1u);
  ASSERT_TRUE(fig.panels[0].heat_map);
  const render::HeatMap& map = *fig.panels[0].heat_map;
  ASSERT_EQ(map.rows, static_cast<int>(k["levels"].size()));
  EXPECT_EQ(map.x_max, 10000);
  for (int row = 0; row < map.rows; ++row) {
    const json& bands = k["kurtosis"][row];
    const double level = k["levels"][row];
    const int whole = static_cast<int>(std::floor(level + 1e-9));
    const bool third = level - whole > 0.5;  // level k + log2(3) − 1
    const std::size_t expected_bands =
        third ? std::size_t{3} << (whole - 1) : std::size_t{1} << whole;
    EXPECT_EQ(bands.size(), expected_bands) << "level " << level;
    ASSERT_EQ(map.columns % bands.size(), 0u);
    const std::size_t span = map.columns / bands.size();
    for (int c = 0; c < map.columns; ++c) {
      ASSERT_EQ(map.values[row * map.columns + c], bands[c / span].get<double>());
    }
    EXPECT_LT(map.y_edges[row], level);
    EXPECT_GT(map.y_edges[row + 1], level);
  }
  // The demodulation band is outlined.
  ASSERT_FALSE(fig.panels[0].series.empty());
  const render::Series& outline = fig.panels[0].series[0];
  EXPECT_EQ(*std::min_element(outline.x.begin(), outline.x.end()),
            r["diagnosis"]["band_hz"][0].get<double>());
  EXPECT_EQ(*std::max_element(outline.x.begin(), outline.x.end()),
            r["diagnosis"]["band_hz"][1].get<double>());
}

int Lines(const std::string& csv) {
  std::istringstream in(csv);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) ++n;
  return n;
}

TEST(DiagnoseTables, TheEnvelopeSpectrumKurtogramAndFamilyLinesAreDownloadable) {
  const json& r = MeasuredResult(Measured("Cwru105InnerRace"));
  const std::string ses = BuildCsv("diagnose", r, "envelope_spectrum");
  EXPECT_EQ(ses.substr(0, ses.find('\n')), "f_hz,amplitude,background");
  EXPECT_EQ(Lines(ses), 1 + static_cast<int>(r["envelope_spectrum"]["f_hz"].size()));
  const std::string kurtogram = BuildCsv("diagnose", r, "kurtogram");
  EXPECT_EQ(kurtogram.substr(0, kurtogram.find('\n')), "level,low_hz,high_hz,kurtosis");
  int bands = 0;
  for (const json& row : r["kurtogram"]["kurtosis"]) bands += static_cast<int>(row.size());
  EXPECT_EQ(Lines(kurtogram), 1 + bands);
  const std::string lines = BuildCsv("diagnose", r, "family_lines");
  int found = 0;
  for (const json& f : r["diagnosis"]["families"]) {
    found += static_cast<int>(f["harmonics"].size() + f["sidebands"].size());
  }
  EXPECT_EQ(Lines(lines), 1 + found);
  EXPECT_THAT(lines, HasSubstr("\"inner_race\",\"clear\""));
}

}  // namespace
}  // namespace srblab::api
