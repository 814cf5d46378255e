#include "internal/sensor_json.h"

#include <cmath>
#include <numbers>
#include <string>

#include "internal/convert.h"
#include "internal/force_profile_json.h"
#include "internal/schema.h"
#include "internal/signal_source.h"
#include "srblab/api/service.h"
#include "srblab/api/units.h"
#include "srblab/engine/errors.h"

namespace srblab::api::internal {

using nlohmann::json;

namespace {

// A housing mode of a mid-size bearing block: a few kHz, a few per cent of critical damping
// (Randall and Antoni 2011, "Rolling element bearing diagnostics — A tutorial", §2: resonances
// excited by the impacts lie in the kHz range). Gain 1 (m/s²)/N at resonance: the accelerance
// 1/(2ζm) of a 10 kg housing at ζ = 0.05.
constexpr double kDefaultModeHz = 3000;
constexpr double kDefaultDampingRatio = 0.05;
constexpr double kDefaultPeakGain = 1;
constexpr std::size_t kMaxModes = 8;
constexpr std::size_t kMaxFrfPoints = 4096;
constexpr std::size_t kMaxHarmonics = 16;
constexpr int kMaxHarmonicOrder = 100;
// SNR range: −40 dB buries any signal; 200 dB is noise below double rounding.
constexpr double kMinSnrDb = -40, kMaxSnrDb = 200;
// The noise seed is an integer JSON carries exactly (2⁵³).
constexpr double kMaxSeed = 9007199254740992.0;
constexpr double kMaxGain = 1e9;
// A given signal's defaults: the force profile's.
constexpr double kDefaultSampleRateHz = 20000;
constexpr double kDefaultSpeedRpm = 750;
constexpr double kMaxAmplitude = 1e9;  // m/s², far past any sensor's range

json ModeSchema() {
  return {{"type", "object"},
          {"required", {"frequency_hz"}},
          {"properties",
           {{"frequency_hz", Range(NumberField(kDefaultModeHz,
                                               "natural frequency in Hz (below half the sample "
                                               "rate)"),
                                   0, Limits::kMaxSampleRateHz, true)},
            {"damping_ratio",
             {{"type", "number"},
              {"exclusiveMinimum", true},
              {"minimum", 0},
              {"exclusiveMaximum", true},
              {"maximum", 1},
              {"default", kDefaultDampingRatio},
              {"description", "fraction of critical damping"}}},
            {"peak_gain",
             Range(NumberField(kDefaultPeakGain,
                               "sensor output in m/s^2 per input unit at the natural frequency "
                               "(per N of a force, per m/s^2 of an acceleration)"),
                   -kMaxGain, kMaxGain)}}}};
}

json NumberArray(std::size_t min_items, std::size_t max_items, const std::string& description) {
  return {{"type", "array"},
          {"items", {{"type", "number"}}},
          {"minItems", min_items},
          {"maxItems", max_items},
          {"description", description}};
}

json FrfSchema() {
  return {{"type", "object"},
          {"required", {"f_hz", "magnitude"}},
          {"description",
           "a measured frequency response (replaces modes): linear in magnitude and phase between "
           "points, zero outside them"},
          {"properties",
           {{"f_hz", NumberArray(2, kMaxFrfPoints, "frequencies in Hz, strictly ascending, >= 0")},
            {"magnitude",
             NumberArray(2, kMaxFrfPoints, "m/s^2 per input unit at each frequency, >= 0")},
            {"phase_deg",
             NumberArray(2, kMaxFrfPoints,
                         "phase in degrees at each frequency, unwrapped (default all 0)")}}}};
}

json HarmonicSchema() {
  return {{"type", "object"},
          {"required", {"order", "amplitude_m_per_s2"}},
          {"properties",
           {{"order", {{"type", "integer"}, {"minimum", 1}, {"maximum", kMaxHarmonicOrder}}},
            {"amplitude_m_per_s2",
             Range(NumberField(0, "amplitude in m/s^2"), -kMaxAmplitude, kMaxAmplitude)},
            {"phase_deg", Range(NumberField(0, "phase at t = 0 in degrees"), -360, 360)}}}};
}

json WithoutDefault(json field) {
  field.erase("default");
  return field;
}

// Top-level fields that describe a given signal; an inline force profile carries its own.
const char* const kSignalFields[] = {"signal",  "sample_rate_hz", "signal_unit",
                                     "bearing", "speed_rpm",      "outer_speed_rpm"};

[[noreturn]] void Refuse(const std::string& field, const std::string& message) {
  throw ApiError(400, "out_of_range", field + ": " + message, field);
}

double SampleRateOf(const json& request) {
  return request.contains("force_profile")
             ? request["force_profile"]["sample_rate_hz"].get<double>()
             : request["sample_rate_hz"].get<double>();
}

void CheckModes(const json& request, double fs) {
  for (std::size_t k = 0; k < request["modes"].size(); ++k) {
    const double f = request["modes"][k]["frequency_hz"];
    if (!(f < 0.5 * fs)) {
      Refuse("modes[" + std::to_string(k) + "].frequency_hz",
             std::to_string(f) + " Hz must lie below half the sample rate, " +
                 std::to_string(0.5 * fs) + " Hz");
    }
  }
}

void CheckFrf(const json& frf) {
  const std::size_t n = frf["f_hz"].size();
  if (frf["magnitude"].size() != n || (frf.contains("phase_deg") && frf["phase_deg"].size() != n)) {
    throw ApiError(400, "length_mismatch",
                   "frf: f_hz, magnitude and phase_deg must have the same length", "frf");
  }
  for (std::size_t i = 0; i < n; ++i) {
    const double f = frf["f_hz"][i];
    if (f < 0 || (i > 0 && !(f > frf["f_hz"][i - 1].get<double>()))) {
      Refuse("frf.f_hz[" + std::to_string(i) + "]", "must be >= 0 and strictly ascending");
    }
    if (frf["magnitude"][i].get<double>() < 0) {
      Refuse("frf.magnitude[" + std::to_string(i) + "]", "must be >= 0");
    }
  }
}

// Errors of the inline force profile name their field within it.
json CompleteInlineProfile(const json& profile) {
  try {
    return CompleteForceProfile(profile);
  } catch (const ApiError& e) {
    throw ApiError(e.status(), e.code(), std::string("force_profile.") + e.what(),
                   JoinPath("force_profile", e.field()));
  }
}

engine::SensorSpec SensorSpecFromJson(const json& request) {
  engine::SensorSpec spec;
  for (const json& m : request.value("modes", json::array())) {
    spec.modes.push_back({.frequency = m["frequency_hz"].get<double>(),
                          .damping_ratio = m["damping_ratio"].get<double>(),
                          .peak_gain = m["peak_gain"].get<double>()});
  }
  if (request.contains("frf")) {
    const json& frf = request["frf"];
    engine::FrequencyResponseTable t;
    t.frequency = frf["f_hz"].get<std::vector<double>>();
    t.magnitude = frf["magnitude"].get<std::vector<double>>();
    t.phase.assign(t.frequency.size(), 0.0);
    if (frf.contains("phase_deg")) {
      for (std::size_t i = 0; i < t.phase.size(); ++i) {
        t.phase[i] = units::DegToRad(frf["phase_deg"][i].get<double>());
      }
    }
    spec.frf = std::move(t);
  }
  for (const json& h : request["shaft_harmonics"]) {
    spec.shaft_harmonics.push_back({.order = h["order"].get<int>(),
                                    .amplitude = h["amplitude_m_per_s2"].get<double>(),
                                    .phase = units::DegToRad(h["phase_deg"].get<double>())});
  }
  if (request.contains("snr_db")) spec.snr_db = request["snr_db"].get<double>();
  spec.seed = request["seed"].get<std::uint64_t>();
  return spec;
}

}  // namespace

json SignalSchema() {
  json props = {
      {"force_profile",
       [] {
         json fp = ForceProfileSchema();
         fp["description"] =
             "a force-profile request (POST /v1/force-profile) whose bearing force excites the "
             "structure";
         return fp;
       }()},
      {"force_channel",
       {{"type", "string"},
        {"enum", {"x", "y", "z"}},
        {"default", "y"},
        {"description", "component of the inline force profile's bearing force the sensor sees"}}},
      {"source", SignalSourceSchema()},
      {"signal",
       {{"type", "array"},
        {"items", {{"type", "number"}}},
        {"minItems", 2},
        {"maxItems", Limits::kMaxArrayLength},
        {"description", "an input signal (bearing force or housing acceleration) instead"}}},
      {"sample_rate_hz",
       WithoutDefault(
           Range(NumberField(20000, "sample rate of a given signal in Hz (default 20000)"), 0,
                 Limits::kMaxSampleRateHz, true))},
      {"signal_unit",
       {{"type", "string"},
        {"maxLength", 16},
        {"description", "unit of a given signal (default N; m/s^2 for a housing acceleration)"}}},
      {"bearing", WithoutDefault(BearingFieldSchema())},
      {"modes",
       {{"type", "array"},
        {"items", ModeSchema()},
        {"minItems", 1},
        {"maxItems", kMaxModes},
        {"default", json::array({json::object({{"frequency_hz", kDefaultModeHz}})})},
        {"description", "structural modes between bearing and sensor, summed"}}},
      {"frf", FrfSchema()},
      {"snr_db",
       Range(NumberField(20, "signal-to-noise ratio of the sensor noise in dB (absent: none)"),
             kMinSnrDb, kMaxSnrDb)},
      {"seed",
       {{"type", "integer"},
        {"minimum", 0},
        {"maximum", kMaxSeed},
        {"default", 0},
        {"description", "seed of the sensor noise"}}},
      {"shaft_harmonics",
       {{"type", "array"},
        {"items", HarmonicSchema()},
        {"maxItems", kMaxHarmonics},
        {"default", json::array()}}}};
  props["snr_db"].erase("default");
  const json speeds = SpeedFieldsSchema();
  for (auto it = speeds.begin(); it != speeds.end(); ++it) {
    props[it.key()] = WithoutDefault(it.value());
  }
  return {{"type", "object"}, {"properties", props}};
}

json CompleteSignal(json request) {
  const bool inline_profile = request.contains("force_profile");
  if (inline_profile) {
    for (const char* field : kSignalFields) {
      if (request.contains(field)) {
        throw ApiError(400, "conflicting_fields",
                       std::string(field) +
                           ": belongs to a given signal; an inline force_profile carries its own",
                       field);
      }
    }
    request["force_profile"] = CompleteInlineProfile(request["force_profile"]);
  } else {
    request.erase("force_channel");
    if (!request.contains("sample_rate_hz")) request["sample_rate_hz"] = kDefaultSampleRateHz;
    if (!request.contains("signal_unit")) request["signal_unit"] = "N";
    if (!request.contains("speed_rpm")) request["speed_rpm"] = kDefaultSpeedRpm;
    if (!request.contains("outer_speed_rpm")) request["outer_speed_rpm"] = 0;
    request["bearing"] = CompleteBearing(request.value("bearing", json("22216-EK")), "bearing");
  }
  if (request.contains("frf")) {
    CheckFrf(request["frf"]);
    request.erase("modes");
  } else {
    CheckModes(request, SampleRateOf(request));
  }
  return request;
}

SimulatedSensor SimulateSensor(const json& request, const engine::ProgressCallback& progress) {
  SimulatedSensor out;
  engine::SensorSpec spec = SensorSpecFromJson(request);
  if (request.contains("force_profile")) {
    const engine::ForceProfileSpec fp = ForceProfileSpecFromJson(request["force_profile"]);
    engine::ForceProfile profile;
    try {
      profile = engine::CalcForceProfile(fp, progress);
    } catch (const engine::InvalidParameter& e) {
      throw e.Within("force_profile");
    }
    if (profile.cancelled) throw Cancelled();
    const std::string axis = request["force_channel"];
    const Eigen::ArrayXd& f = axis == "x" ? profile.fx : axis == "y" ? profile.fy : profile.fz;
    spec.input.assign(f.data(), f.data() + f.size());
    out.sample_rate = fp.sample_rate;
    out.bearing = fp.bearing.geometry;
    out.speeds = fp.speeds;
    out.input_unit = "N";
  } else {
    spec.input = request["signal"].get<std::vector<double>>();
    out.sample_rate = request["sample_rate_hz"].get<double>();
    out.bearing = BearingFromJson(request["bearing"]);
    out.speeds = SpeedsFromJson(request);
    out.input_unit = request["signal_unit"];
  }
  spec.sample_rate = out.sample_rate;
  spec.shaft_frequency =
      out.speeds.inner / (2 * std::numbers::pi);  // the shaft turns the inner ring
  out.sensor = engine::CalcSensorSignal(spec);
  return out;
}

}  // namespace srblab::api::internal
