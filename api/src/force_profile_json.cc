#include "internal/force_profile_json.h"

#include "internal/convert.h"
#include "internal/defect_json.h"
#include "internal/routes.h"
#include "internal/schema.h"
#include "internal/setup_json.h"
#include "internal/spectra_json.h"
#include "internal/speed_profile_json.h"
#include "srblab/api/units.h"

namespace srblab::api::internal {

using nlohmann::json;

namespace {

// The paper's operating point: the inner ring 0.0324 mm below centre (docs/MODEL.md §4).
constexpr double kPaperDisplacementYUm = -32.4;
// Largest displacement accepted: a tenth of a millimetre is far past any bearing's elastic range
// (22216-EK carries ~100 kN at 0.07 mm); the engine reports loads beyond static capacity.
constexpr double kMaxDisplacementUm = 1000;
constexpr int kDefaultMaxPeaks = 12;
// Fewest samples a spectrum with a meaningful peak search has.
constexpr double kMinSamples = 16;
// Most roller loads (samples × rollers) a result may carry inline.
constexpr double kMaxRollerLoadValues = 5e6;

json PeaksSchema() {
  return {
      {"type", "object"},
      {"description", "peak search in the vertical (y) force spectrum"},
      {"properties",
       {{"max_count",
         {{"type", "integer"}, {"minimum", 1}, {"maximum", 100}, {"default", kDefaultMaxPeaks}}},
        {"min_relative_amplitude",
         {{"type", "number"},
          {"minimum", 0},
          {"maximum", 1},
          {"default", 0.01},
          {"description", "floor as a fraction of the largest peak"}}},
        {"min_f_hz", {{"type", "number"}, {"minimum", 0}, {"maximum", 1e6}, {"default", 1.0}}}}},
      {"default", json::object()}};
}

bool Includes(const json& request, const char* field) {
  for (const auto& i : request["include"]) {
    if (i == field) return true;
  }
  return false;
}

// The sample-count limits of a request that names its duration and rate.
void CheckSampleCounts(const json& j) {
  const double samples = j["duration_s"].get<double>() * j["sample_rate_hz"].get<double>();
  if (samples > Limits::kMaxSamples) {
    throw ApiError(413, "too_many_samples",
                   "duration_s × sample_rate_hz = " +
                       std::to_string(static_cast<long long>(samples)) + " samples, at most " +
                       std::to_string(static_cast<long long>(Limits::kMaxSamples)) + " allowed",
                   "duration_s");
  }
  if (samples < kMinSamples) {
    throw ApiError(400, "too_few_samples",
                   "duration_s × sample_rate_hz must give at least 16 samples", "duration_s");
  }
  const double rollers =
      j["bearing"]["rows"].get<double>() * j["bearing"]["rollers_per_row"].get<double>();
  if (Includes(j, "roller_loads") && samples * rollers > kMaxRollerLoadValues) {
    throw ApiError(413, "too_many_samples",
                   "roller_loads is limited to 5 000 000 values (samples × rollers)", "include");
  }
}

engine::PeakOptions PeakOptionsFromJson(const json& peaks) {
  engine::PeakOptions options;
  options.max_peaks = peaks["max_count"].get<int>();
  options.min_relative_amplitude = peaks["min_relative_amplitude"].get<double>();
  options.min_frequency_hz = peaks["min_f_hz"].get<double>();
  return options;
}

}  // namespace

const std::vector<std::string>& ForceProfileTrimmable() {
  static const std::vector<std::string> trimmable = {"force", "spectrum", "envelope_spectrum",
                                                     "roller_loads"};
  return trimmable;
}

json ForceProfileSchema() {
  json props = {
      {"bearing", BearingFieldSchema()},
      {"contact_model", ContactModelFieldSchema()},
      {"displacement_um",
       Vector3Field(
           "inner ring displacement in µm (y up); default {x: 0, y: -32.4, z: 0}, the paper's case",
           kMaxDisplacementUm)},
      {"load_N", Vector3Field("applied load in N instead of a displacement: solved once by the "
                              "static equilibrium of the healthy bearing",
                              kMaxLoadN)},
      {"defects", DefectsFieldSchema()},
      {"duration_s", Range(NumberField(1.0, "record length in s"), 0, Limits::kMaxDurationS, true)},
      {"sample_rate_hz",
       Range(NumberField(20000, "sample rate in Hz"), 0, Limits::kMaxSampleRateHz, true)},
      {"window", WindowFieldSchema()},
      {"row_stagger_deg",
       Range(NumberField(0, "row 2 turned by +Δ, row 1 by −Δ, in degrees"), -180, 180)},
      {"roller0_angle_deg",
       Range(NumberField(0, "angle of roller 0 from +x at t = 0 in degrees"), -360, 360)},
      {"envelope", EnvelopeFieldSchema()},
      {"mounting", MountingFieldSchema()},
      {"speed_effects", SpeedEffectsFieldSchema()},
      {"cage_slip", CageSlipFieldSchema()},
      {"speed_profile", SpeedProfileFieldSchema("the start of the record")},
      {"peaks", PeaksSchema()},
      {"include", IncludeFieldSchema(ForceProfileTrimmable())}};
  props.update(SpeedFieldsSchema());
  return {{"type", "object"}, {"properties", props}};
}

json CompleteForceProfile(json j) {
  j["bearing"] = CompleteBearing(j["bearing"], "bearing");
  if (j.contains("load_N") && j.contains("displacement_um")) {
    throw ApiError(400, "conflicting_fields", "give either displacement_um or load_N, not both",
                   "load_N");
  }
  if (!j.contains("load_N") && !j.contains("displacement_um")) {
    j["displacement_um"] = {{"x", 0.0}, {"y", kPaperDisplacementYUm}, {"z", 0.0}};
  }
  CheckSampleCounts(j);
  CheckSpeedProfile(j);
  if (j.contains("speed_profile") && j.contains("load_N")) {
    throw ApiError(400, "conflicting_fields",
                   "speed_profile: a load is solved at one speed; give displacement_um instead",
                   "speed_profile");
  }
  if (j.contains("speed_profile") && j.contains("speed_effects") &&
      j["speed_effects"]["centrifugal"].get<bool>()) {
    throw ApiError(400, "conflicting_fields",
                   "speed_profile: speed effects are evaluated at one speed; drop "
                   "speed_effects.centrifugal",
                   "speed_profile");
  }
  j["defects"] = CompleteDefects(j["defects"], "defects");
  CheckEnvelopeBand(j["envelope"], j["sample_rate_hz"].get<double>());
  // Defects must be runnable on this bearing: refused now, before any work.
  CheckDefects(j["defects"], BearingFromJson(j["bearing"]), "defects");
  engine::BearingSetup setup = SetupFromJson(j);
  setup.defects = DefectsFromJson(j["defects"]);
  CheckSetup(setup, j["duration_s"].get<double>(), "");
  return j;
}

engine::ForceProfileSpec ForceProfileSpecFromJson(const json& request) {
  engine::ForceProfileSpec spec;
  spec.bearing = SetupFromJson(request);
  spec.bearing.defects = DefectsFromJson(request["defects"]);
  spec.speeds = SpeedsFromJson(request);
  spec.speed_profile = SpeedProfileFromJson(request);
  if (request.contains("load_N")) {
    spec.load = Vector3FromJson(request["load_N"], 1.0);
  } else {
    spec.displacement = Vector3FromJson(request["displacement_um"], units::kMetrePerMicrometre);
  }
  spec.duration = request["duration_s"].get<double>();
  spec.sample_rate = request["sample_rate_hz"].get<double>();
  spec.keep_roller_loads = Includes(request, "roller_loads");
  return spec;
}

engine::ForceProfileAnalysisSpec ForceProfileAnalysisSpecFromJson(const json& request) {
  return {.profile = ForceProfileSpecFromJson(request),
          .window = WindowFromJson(request),
          .peaks = PeakOptionsFromJson(request["peaks"]),
          .envelope = EnvelopeBandFromJson(request["envelope"])};
}

}  // namespace srblab::api::internal
