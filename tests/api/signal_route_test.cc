// POST /v1/signal through the api (NormalizeRequest + Compute, as the server and `srblab run` call
// it): a simulated fault of each kind the engine models, recorded by the housing sensor with
// noise, comes back from POST /v1/diagnose (by the signal run's id) as that fault at its
// kinematic line, and a healthy bearing as healthy; the inputs (inline force profile, a stored
// run, a signal) and the refusals; the WAV file round trip through the project's own reader.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "srblab/api/service.h"
#include "srblab/api/units.h"
#include "srblab/engine/kinematics.h"

namespace srblab::api {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;

StoredRun RunOf(const std::string& route, const json& body, const RunLookup& runs = nullptr) {
  const json request = NormalizeRequest(route, body, runs);
  return {route, request, Compute(route, request)};
}

constexpr char kRunId[] = "00000000aaaaaaaa";

RunLookup LookupOf(const StoredRun& run) {
  return [run](const std::string& id) -> StoredRun {
    if (id == kRunId) return run;
    throw ApiError(404, "unknown_run", "no run with id " + id, "id");
  };
}

// A 2 mm spall with sharp edges: its entry and exit excite the housing mode. (The paper's smooth
// 20 mm ellipse hardly does on the outer race: docs/SIGNALS.md, "Limits".)
json Spall(const char* race) {
  return {{"race", race}, {"shape", "rectangular"}, {"length_mm", 2}, {"depth_mm", 0.05}};
}

// A sensor record at 10 dB SNR of a 22216-EK at 750 rpm, a 3 kHz housing mode, some shaft
// harmonics: the conditions a diagnosis meets on a test rig.
json SensorRequest(const json& defects) {
  return {{"force_profile", {{"speed_rpm", 750}, {"defects", defects}, {"include", json::array()}}},
          {"modes", {{{"frequency_hz", 3000}, {"damping_ratio", 0.05}, {"peak_gain", 1}}}},
          {"shaft_harmonics", {{{"order", 1}, {"amplitude_m_per_s2", 0.5}}}},
          {"snr_db", 10},
          {"seed", 3}};
}

json DiagnosisOf(const StoredRun& signal, const std::string& prewhitening = "cepstral") {
  const json request = NormalizeRequest("diagnose",
                                        {{"source", {{"run_id", kRunId}}},
                                         {"prewhitening", prewhitening},
                                         {"include", json::array()}},
                                        LookupOf(signal));
  EXPECT_EQ(request["source"]["channel"], "acceleration");
  EXPECT_EQ(request["signal"], signal.result["signal"]["acceleration_m_per_s2"]);
  return Compute("diagnose", request)["diagnosis"];
}

engine::CharacteristicFrequencies Kinematic22216(double rpm) {
  return engine::CalcCharacteristicFrequencies(engine::Bearing22216EK(),
                                               {.inner = units::RpmToRadS(rpm), .outer = 0});
}

struct FaultCase {
  const char* race;
  const char* verdict;
  double (*kinematic_hz)(const engine::CharacteristicFrequencies&);
  const char* prewhitening;
};

class SimulatedFault : public ::testing::TestWithParam<FaultCase> {};

TEST_P(SimulatedFault, IsDiagnosedFromTheSensorSignalByRunIdAtItsKinematicLine) {
  const FaultCase& c = GetParam();
  const StoredRun signal = RunOf("signal", SensorRequest(json::array({Spall(c.race)})));
  const json d = DiagnosisOf(signal, c.prewhitening);
  ASSERT_EQ(d["verdict"], c.verdict) << d["summary"];
  // No slip simulated: the found line is the kinematic one within a bin of the 1 s record.
  constexpr double kOneBinHz = 1;
  EXPECT_NEAR(d["faults"][0]["found_hz"].get<double>(), c.kinematic_hz(Kinematic22216(750)),
              kOneBinHz);
}

INSTANTIATE_TEST_SUITE_P(
    Races, SimulatedFault,
    ::testing::Values(
        FaultCase{"outer", "outer_race",
                  [](const engine::CharacteristicFrequencies& f) { return f.bpfo_hz; }, "cepstral"},
        FaultCase{"inner", "inner_race",
                  [](const engine::CharacteristicFrequencies& f) { return f.bpfi_hz; }, "cepstral"},
        FaultCase{"outer", "outer_race",
                  [](const engine::CharacteristicFrequencies& f) { return f.bpfo_hz; },
                  "autoregressive"},
        FaultCase{"inner", "inner_race",
                  [](const engine::CharacteristicFrequencies& f) { return f.bpfi_hz; },
                  "autoregressive"},
        // The cepstral prewhitening (diagnose's default) flattens the roller's comb of 2 × BSF
        // lines on this record; the autoregressive one keeps it (docs/SIGNALS.md, "Limits").
        FaultCase{"roller", "rolling_element",
                  [](const engine::CharacteristicFrequencies& f) { return 2 * f.bsf_hz; },
                  "autoregressive"}),
    [](const auto& info) { return std::string(info.param.race) + "_" + info.param.prewhitening; });

// A sensor record of a run-up (600 → 1200 rpm over the record) diagnosed by its run id: the
// signal run passes its force profile's speed profile on, so the diagnosis tracks orders.
TEST(SignalRoute, ARunUpsSensorRecordIsOrderTrackedByRunId) {
  json body = SensorRequest(json::array({Spall("outer")}));
  body["force_profile"]["duration_s"] = 2;
  body["force_profile"]["speed_profile"] = {
      {"ramp", {{"start_rpm", 600}, {"end_rpm", 1200}, {"duration_s", 2}}}};
  const StoredRun signal = RunOf("signal", body);
  const json request = NormalizeRequest(
      "diagnose", {{"source", {{"run_id", kRunId}}}, {"include", json::array()}}, LookupOf(signal));
  // The ramp as the table of its two ends (a linear ramp is the line between them).
  EXPECT_EQ(
      request["speed_profile"],
      json({{"points", {{{"rpm", 600.0}, {"time_s", 0.0}}, {{"rpm", 1200.0}, {"time_s", 2.0}}}}}));
  const json d = Compute("diagnose", request)["diagnosis"];
  ASSERT_TRUE(d.contains("order_tracking")) << d.dump().substr(0, 300);
  EXPECT_EQ(d["order_tracking"]["source"], "speed_profile");
  EXPECT_EQ(d["order_tracking"]["verdict"], "outer_race") << d["order_tracking"]["summary"];
}

TEST(SignalRoute, AHealthyBearingIsDiagnosedHealthy) {
  const StoredRun signal = RunOf("signal", SensorRequest(json::array()));
  for (const char* prewhitening : {"cepstral", "autoregressive"}) {
    const json d = DiagnosisOf(signal, prewhitening);
    EXPECT_EQ(d["verdict"], "healthy") << prewhitening << ": " << d["summary"];
  }
}

// The force profile's cage slip (an Ornstein-Uhlenbeck walk about its mean, seeded) slows the
// cage, so BPFO = Z · FTF moves down by the mean slip; the diagnosis finds it there.
TEST(SignalRoute, CageSlipMovesTheOuterRaceLineAndItsSeedRepeatsTheRecord) {
  constexpr double kMeanSlip = 0.02;
  json body = SensorRequest(json::array({Spall("outer")}));
  body["force_profile"]["cage_slip"] = {
      {"mean", kMeanSlip}, {"spread", 0.002}, {"correlation_time_s", 0.1}, {"seed", 7}};
  const StoredRun signal = RunOf("signal", body);
  const json d = DiagnosisOf(signal);
  ASSERT_EQ(d["verdict"], "outer_race") << d["summary"];
  const double bpfo = Kinematic22216(750).bpfo_hz;
  // Two bins of the 1 s record: the walk's excursions (spread 0.2 %, 0.23 Hz) smear the line.
  constexpr double kTwoBinsHz = 2;
  EXPECT_NEAR(d["faults"][0]["found_hz"].get<double>(), (1 - kMeanSlip) * bpfo, kTwoBinsHz);
  EXPECT_EQ(RunOf("signal", body).result["signal"], signal.result["signal"]);
  body["force_profile"]["cage_slip"]["seed"] = 8;
  EXPECT_NE(RunOf("signal", body).result["signal"], signal.result["signal"]);
}

// The noise is what snr_db says, relative to the noiseless record of the same request.
TEST(SignalRoute, NoiseRmsIsTheCleanRmsOverTheSnrAndTheSeedRepeatsIt) {
  json body = SensorRequest(json::array({Spall("outer")}));
  const json noisy = RunOf("signal", body).result;
  EXPECT_NEAR(noisy["noise_rms_m_per_s2"].get<double>(),
              noisy["clean_rms_m_per_s2"].get<double>() / std::sqrt(10.0), 1e-12);
  EXPECT_EQ(RunOf("signal", body).result["signal"], noisy["signal"]);
  body.erase("snr_db");
  const json clean = RunOf("signal", body).result;
  EXPECT_EQ(clean["noise_rms_m_per_s2"], 0);
  EXPECT_EQ(clean["clean_rms_m_per_s2"], noisy["clean_rms_m_per_s2"]);
}

// A stored force-profile run's channel gives the same record as the same profile inline.
TEST(SignalRoute, AStoredForceProfileRunGivesTheSameRecordAsItsRequestInline) {
  const json body = SensorRequest(json::array({Spall("outer")}));
  const StoredRun profile = RunOf("force-profile", body["force_profile"]);
  json by_id = body;
  by_id.erase("force_profile");
  by_id["source"] = {{"run_id", kRunId}, {"channel", "force.y"}};
  const StoredRun from_store = RunOf("signal", by_id, LookupOf(profile));
  EXPECT_EQ(from_store.request["bearing"], profile.request["bearing"]);
  EXPECT_EQ(from_store.request["speed_rpm"], 750);
  EXPECT_EQ(from_store.result["signal"], RunOf("signal", body).result["signal"]);
  EXPECT_EQ(from_store.result["input_unit"], "N");
}

// A transient's housing-side motion as the input: its acceleration (m/s²) through the mode.
TEST(SignalRoute, ATransientRunsAccelerationIsAnInputInItsUnit) {
  const StoredRun transient =
      RunOf("transient", {{"duration_s", 0.05}, {"run_in_s", 0.01}, {"include", json::array()}});
  const StoredRun signal =
      RunOf("signal", {{"source", {{"run_id", kRunId}, {"channel", "bearings[1].acceleration.x"}}}},
            LookupOf(transient));
  EXPECT_EQ(signal.request["signal_unit"], "m/s^2");
  EXPECT_EQ(signal.result["input_unit"], "m/s^2");
  EXPECT_EQ(signal.result["sample_rate_hz"], transient.result["sample_rate_hz"]);
  EXPECT_EQ(signal.result["signal"]["acceleration_m_per_s2"].size(),
            transient.result["signals"]["bearings"][1]["acceleration"]["x_m_per_s2"].size());
  EXPECT_GT(signal.result["clean_rms_m_per_s2"].get<double>(), 0);
}

TEST(SignalRoute, AFrfTableOfOneFlatBandPassesTheForceScaled) {
  json body = SensorRequest(json::array());
  body.erase("modes");
  body.erase("snr_db");
  body.erase("shaft_harmonics");
  body["frf"] = {{"f_hz", json::array({0, 10000})}, {"magnitude", json::array({0.01, 0.01})}};
  const StoredRun signal = RunOf("signal", body);
  const StoredRun profile = RunOf("force-profile", body["force_profile"]);
  const json& force = profile.result["force"]["y_N"];
  const json& y = signal.result["signal"]["acceleration_m_per_s2"];
  double mean = 0;
  for (const json& f : force) mean += f.get<double>();
  mean /= static_cast<double>(force.size());
  constexpr double kTolerance = 1e-9;  // FFT rounding of a 20 000-point record of kN forces
  for (std::size_t i = 0; i < y.size(); i += 101) {
    EXPECT_NEAR(y[i].get<double>(), 0.01 * (force[i].get<double>() - mean), kTolerance) << i;
  }
}

TEST(SignalRoute, RefusesMissingOrConflictingInputsAndBadModesNamingTheField) {
  auto refusal = [](const json& body) {
    try {
      NormalizeRequest("signal", body);
    } catch (const ApiError& e) {
      return std::make_pair(e.status(), e.field());
    }
    return std::make_pair(0, std::string());
  };
  EXPECT_EQ(refusal(json::object()), std::make_pair(400, std::string("force_profile")));
  EXPECT_EQ(refusal({{"force_profile", json::object()}, {"signal", {1, 2, 3}}}),
            std::make_pair(400, std::string("force_profile")));
  EXPECT_EQ(refusal({{"force_profile", json::object()}, {"bearing", "22216-EK"}}),
            std::make_pair(400, std::string("bearing")));
  EXPECT_EQ(refusal({{"force_profile", json::object()}, {"modes", {{{"frequency_hz", 12000}}}}}),
            std::make_pair(400, std::string("modes[0].frequency_hz")));
  EXPECT_EQ(refusal({{"force_profile", json::object()},
                     {"modes", {{{"frequency_hz", 1000}, {"damping_ratio", 1}}}}}),
            std::make_pair(400, std::string("modes[0].damping_ratio")));
  EXPECT_EQ(
      refusal({{"force_profile", json::object()}, {"frf", {{"f_hz", {1, 2}}, {"magnitude", {1}}}}}),
      std::make_pair(400, std::string("frf.magnitude")));
  EXPECT_EQ(refusal({{"force_profile", {{"duration_s", -1}}}}),
            std::make_pair(400, std::string("force_profile.duration_s")));
  EXPECT_EQ(refusal({{"force_profile", {{"defects", {{{"race", "outer"}, {"depth_mm", 99}}}}}}}),
            std::make_pair(422, std::string("force_profile.defects[0].depth_mm")));
}

TEST(SignalPlots, OfferTheTimeTraceTheSpectrumAndTheEnvelopeSpectrum) {
  const StoredRun signal = RunOf("signal", SensorRequest(json::array({Spall("outer")})));
  EXPECT_THAT(PlotNames("signal", signal.result),
              ::testing::ElementsAre("spectrum", "signal", "envelope_spectrum"));
  for (const std::string& name : PlotNames("signal", signal.result)) {
    EXPECT_FALSE(BuildPlot("signal", signal.result, name).panels.empty()) << name;
  }
  const std::string csv = BuildCsv("signal", signal.result, "signal");
  EXPECT_THAT(csv.substr(0, csv.find('\n')), HasSubstr("t_s,acceleration_m_per_s2"));
}

}  // namespace
}  // namespace srblab::api

namespace srblab::api {
namespace {

// The WAV download loads back through the project's own reader (ReadAudioSignal, the one that
// takes a recorder's file): float as stored, to float rounding; 24-bit PCM as fractions of its
// full scale (the record's peak), to half a step of 2⁻²³ plus the reader's rounding.
TEST(SignalWav, RoundTripsThroughTheProjectsReaderInFloatAndPcm24) {
  const StoredRun signal = RunOf("signal", SensorRequest(json::array({Spall("outer")})));
  EXPECT_EQ(AudioNames("signal", signal.result), std::vector<std::string>{"signal"});
  const std::vector<double> x = signal.result["signal"]["acceleration_m_per_s2"];
  const AudioSignal f = ReadAudioSignal(
      BuildWav("signal", signal.result, "signal", WavEncoding::kFloat), MediaType::kWav, 0);
  EXPECT_EQ(f.encoding, "float");
  EXPECT_EQ(f.sample_rate_hz, 20000);
  EXPECT_EQ(f.channels, 1);
  ASSERT_EQ(f.samples.size(), x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    ASSERT_EQ(f.samples[i], static_cast<double>(static_cast<float>(x[i]))) << i;
  }
  const AudioSignal p = ReadAudioSignal(
      BuildWav("signal", signal.result, "signal", WavEncoding::kPcm24), MediaType::kWav, 0);
  EXPECT_EQ(p.encoding, "pcm_24");
  ASSERT_EQ(p.samples.size(), x.size());
  const double full_scale = WavFullScale(x);
  constexpr double kStep = 1.0 / (1 << 23);
  double largest = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    ASSERT_NEAR(p.samples[i], x[i] / full_scale, kStep) << i;
    largest = std::max(largest, std::abs(p.samples[i]));
  }
  EXPECT_NEAR(largest, 1, kStep);
}

TEST(SignalWav, RefusesARateThatIsNotAWholeNumberOfHz) {
  try {
    WriteWavSignal(std::vector<double>{0.1, 0.2}, 20000.5, WavEncoding::kFloat);
    FAIL();
  } catch (const ApiError& e) {
    EXPECT_EQ(e.status(), 409);
    EXPECT_EQ(e.field(), "sample_rate_hz");
  }
}

}  // namespace
}  // namespace srblab::api
