#include "internal/setup_json.h"

#include "internal/convert.h"
#include "internal/schema.h"
#include "srblab/api/service.h"
#include "srblab/api/units.h"

namespace srblab::api::internal {
namespace {

using nlohmann::json;

// Largest interference or drive-up accepted, in µm and mm: far beyond any fit table (a 1 m bore
// takes ~0.3 mm); the engine checks what the bearing allows.
constexpr double kMaxInterferenceUm = 1e4;
constexpr double kMaxDriveUpMm = 100;
constexpr double kMaxDiameterMm = 1e4;
// The slip's correlation time, in s: shorter than a millisecond the walk is noise the model's
// quasi-static force does not resolve; at most a minute, the longest record.
constexpr double kMinCorrelationTimeS = 1e-3;
constexpr double kMaxCorrelationTimeS = 60;

json NonNegative(double max, const char* description) {
  return {{"type", "number"},
          {"minimum", 0},
          {"maximum", max},
          {"default", 0},
          {"description", description}};
}

}  // namespace

json MountingFieldSchema() {
  return {
      {"type", "object"},
      {"description",
       "mounting effects that set the operating clearance (docs/MODEL.md §9); absent: the "
       "nominal clearance"},
      {"properties",
       {{"shaft_interference_um",
         NonNegative(kMaxInterferenceUm,
                     "diametral interference of the bore on a cylindrical shaft seat in µm")},
        {"shaft_bore_mm", NonNegative(kMaxDiameterMm, "bore of a hollow shaft in mm (0: solid)")},
        {"housing_interference_um",
         NonNegative(kMaxInterferenceUm,
                     "diametral interference of the outer ring in its housing in µm")},
        {"housing_outer_diameter_mm",
         NonNegative(kMaxDiameterMm,
                     "outer diameter of the housing in mm (0: much larger than the ring)")},
        {"sleeve_drive_up_mm",
         NonNegative(kMaxDriveUpMm, "axial drive-up of a 1:12 tapered bore in mm")},
        {"ring_temperature_difference_K",
         Range(NumberField(0, "inner ring temperature minus outer ring temperature in K"),
               -engine::kMaxRingTemperatureDifference, engine::kMaxRingTemperatureDifference)}}}};
}

json SpeedEffectsFieldSchema() {
  return {{"type", "object"},
          {"description", "speed effects on the rollers (docs/MODEL.md §11); absent: none"},
          {"properties",
           {{"centrifugal",
             {{"type", "boolean"},
              {"default", false},
              {"description", "the rollers' centrifugal force m_r ω_c² d_p/2 on the outer race"}}},
            {"separate_contact_angles",
             {{"type", "boolean"},
              {"default", false},
              {"description",
               "with centrifugal: each roller settles with its own inner and outer contact "
               "angle instead of the paper's one line of centres"}}}}}};
}

json CageSlipFieldSchema() {
  return {{"type", "object"},
          {"description",
           "cage slip: the cage runs at ω_c (1 − s(t)), s = mean + an Ornstein–Uhlenbeck walk "
           "(docs/MODEL.md §12); absent: no slip"},
          {"properties",
           {{"mean", Range(NumberField(0, "mean slip, a fraction of the kinematic cage speed"),
                           -engine::kMaxSlip, engine::kMaxSlip)},
            {"spread", Range(NumberField(0, "standard deviation of the slip about its mean"), 0,
                             engine::kMaxSlip / 4)},
            {"correlation_time_s",
             Range(NumberField(0.1, "correlation time of the slip's random walk in s"),
                   kMinCorrelationTimeS, kMaxCorrelationTimeS)},
            {"seed",
             {{"type", "integer"},
              {"minimum", 0},
              {"maximum", 4294967295.0},
              {"default", 1},
              {"description", "seed of the walk: the same seed gives the same run"}}}}}};
}

void SetupExtrasFromJson(const json& request, engine::BearingSetup* setup) {
  if (request.contains("mounting")) {
    const json& m = request["mounting"];
    setup->mounting = {
        .shaft_interference = units::UmToM(m["shaft_interference_um"].get<double>()),
        .shaft_bore = units::MmToM(m["shaft_bore_mm"].get<double>()),
        .housing_interference = units::UmToM(m["housing_interference_um"].get<double>()),
        .housing_outer_diameter = units::MmToM(m["housing_outer_diameter_mm"].get<double>()),
        .sleeve_drive_up = units::MmToM(m["sleeve_drive_up_mm"].get<double>()),
        .ring_temperature_difference = m["ring_temperature_difference_K"].get<double>()};
  }
  if (request.contains("speed_effects")) {
    const json& s = request["speed_effects"];
    setup->speed_effects = {.centrifugal = s["centrifugal"].get<bool>(),
                            .separate_contact_angles = s["separate_contact_angles"].get<bool>()};
  }
  if (request.contains("cage_slip")) {
    const json& c = request["cage_slip"];
    setup->cage_slip = {.mean = c["mean"].get<double>(),
                        .spread = c["spread"].get<double>(),
                        .correlation_time = c["correlation_time_s"].get<double>(),
                        .seed = c["seed"].get<std::uint64_t>()};
  }
}

void CheckSetup(const engine::BearingSetup& setup, double end_time, const std::string& path) {
  try {
    engine::ValidateBearingSetup(setup);
    engine::ValidateCageSlip(setup.cage_slip, end_time);
  } catch (const std::exception& e) {
    RethrowModelRefusal(e, path);
  }
}

json OperatingClearanceToJson(const engine::OperatingClearance& c) {
  return {
      {"nominal_um", units::MToUm(c.nominal)},         {"shaft_fit_um", units::MToUm(c.shaft_fit)},
      {"housing_fit_um", units::MToUm(c.housing_fit)}, {"drive_up_um", units::MToUm(c.drive_up)},
      {"thermal_um", units::MToUm(c.thermal)},         {"operating_um", units::MToUm(c.operating)},
      {"preload_bound_um", units::MToUm(c.minimum)}};
}

json CageSpeedToJson(const engine::CageSpeedStatistics& realised, double kinematic) {
  return {{"kinematic_hz", units::RadSToHz(kinematic)},
          {"mean_hz", units::RadSToHz(realised.mean)},
          {"spread_hz", units::RadSToHz(realised.spread)},
          {"mean_slip", kinematic != 0 ? 1 - realised.mean / kinematic : 0.0},
          {"spread_slip", kinematic != 0 ? realised.spread / std::abs(kinematic) : 0.0}};
}

}  // namespace srblab::api::internal
