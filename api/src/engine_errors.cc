// Engine refusals as API errors. The engine names the offending value by its own SI path
// (engine/errors.h: "bearing.geometry.diametral_clearance", "bearings[1].setup.defects[0].depth");
// the one table below renames each engine name to its JSON field, component by component, so the
// error names the field the client sent ("bearing.clearance_um",
// "bearings[1].defects[0].depth_mm").
#include <string>
#include <string_view>

#include "internal/convert.h"
#include "internal/schema.h"
#include "srblab/api/service.h"
#include "srblab/engine/errors.h"

namespace srblab::api::internal {
namespace {

struct FieldName {
  std::string_view engine;  // a component of an engine parameter path
  std::string_view json;    // its JSON field; "" when the JSON flattens that engine struct away
};

// Every engine name that has a JSON field. A component not listed ends the mapping: the error then
// names the enclosing JSON object (e.g. "defects[0]" for the derived "min_curvature_radius").
constexpr FieldName kFieldNames[] = {
    // Structs the JSON flattens: a setup's fields sit beside its bearing, a material's in it.
    {"setup", ""},
    {"roller_material", ""},
    {"ring_material", ""},
    // ForceProfileSpec: `bearing` is a BearingSetup whose geometry is the JSON "bearing".
    {"bearing", ""},
    {"geometry", "bearing"},
    // BearingGeometry.
    {"name", "name"},
    {"contact_angle", "contact_angle_deg"},
    {"roller_diameter", "roller_diameter_mm"},
    {"inner_race_radius", "inner_race_radius_mm"},
    {"outer_race_radius", "outer_race_radius_mm"},
    {"roller_contour_radius", "roller_contour_radius_mm"},
    {"width", "width_mm"},
    {"roller_length", "roller_length_mm"},
    {"diametral_clearance", "clearance_um"},
    {"pitch_diameter", "pitch_diameter_mm"},
    {"bore_diameter", "bore_diameter_mm"},
    {"rows", "rows"},
    {"rollers_per_row", "rollers_per_row"},
    {"elastic_modulus", "elastic_modulus_GPa"},
    {"poisson_ratio", "poisson_ratio"},
    // BearingSetup.
    {"contact_model", "contact_model"},
    {"row_stagger", "row_stagger_deg"},
    {"roller0_angle", "roller0_angle_deg"},
    {"defects", "defects"},
    {"mounting", "mounting"},
    {"cage_slip", "cage_slip"},
    // Mounting (docs/MODEL.md §9) and CageSlip (§12).
    {"shaft_interference", "shaft_interference_um"},
    {"shaft_bore", "shaft_bore_mm"},
    {"housing_interference", "housing_interference_um"},
    {"housing_outer_diameter", "housing_outer_diameter_mm"},
    {"sleeve_drive_up", "sleeve_drive_up_mm"},
    {"ring_temperature_difference", "ring_temperature_difference_K"},
    {"mean", "mean"},
    {"spread", "spread"},
    {"correlation_time", "correlation_time_s"},
    {"seed", "seed"},
    // Defect and its shapes.
    {"location", "race"},
    {"shape", "shape"},
    {"position_angle", "position_deg"},
    {"roller", "roller_index"},
    {"semi_axis_a", "semi_axis_a_mm"},
    {"semi_axis_b", "semi_axis_b_mm"},
    {"length", "length_mm"},
    {"depth", "depth_mm"},
    // ForceProfileSpec and TransientSpec.
    {"speeds", "speed_rpm"},
    {"speed", "speed_rpm"},
    {"displacement", "displacement_um"},
    {"load", "load_N"},
    {"duration", "duration_s"},
    {"sample_rate", "sample_rate_hz"},
    {"keep_roller_loads", "include"},
    {"envelope", "envelope"},
    {"signal", "signal"},
    {"run_in", "run_in_s"},
    {"relative_tolerance", "rtol"},
    {"absolute_tolerance", "atol"},
    {"gravity", "gravity_m_per_s2"},
    {"wall_time_limit", "wall_time_limit_s"},
    {"rotor", "rotor"},
    {"segments", "segments"},
    {"outer_diameter", "outer_diameter_mm"},
    {"inner_diameter", "inner_diameter_mm"},
    {"density", "density_kg_per_m3"},
    {"discs", "discs"},
    {"mass", "mass_kg"},
    {"transverse_inertia", "transverse_inertia_kg_m2"},
    {"polar_inertia", "polar_inertia_kg_m2"},
    {"position", "position_mm"},
    {"bearings", "bearings"},
    {"housing", "housing"},
    {"damping", "damping_N_s_per_m"},
    {"stiffness", "stiffness_N_per_m"},
    {"unbalance", "unbalance"},
    {"eccentricity", "eccentricity_mm"},
    {"phase", "phase_deg"},
    {"loads", "loads"},
    {"force", "force_N"},
    {"x", "x"},
    {"y", "y"},
    {"z", "z"},
    // DiagnosisSpec (the diagnose route): the kinematic frequencies come from the speeds.
    {"frequencies", "speed_rpm"},
    {"band", "band_hz"},
    {"slip_band", "slip_band_percent"},
    // SensorSpec (the signal route): the inline force profile and the structure.
    {"force_profile", "force_profile"},
    {"modes", "modes"},
    {"frequency", "frequency_hz"},
    {"damping_ratio", "damping_ratio"},
    {"peak_gain", "peak_gain"},
    {"frf", "frf"},
    {"shaft_harmonics", "shaft_harmonics"},
    {"snr_db", "snr_db"},
};

// The error code of a refusal, by the engine name it starts with: an empty envelope band has its
// own code; every other refusal is "model_refused".
struct RefusalCode {
  std::string_view engine;
  std::string_view code;
};
constexpr RefusalCode kRefusalCodes[] = {{"envelope", "bad_band"}};

const FieldName* FindFieldName(std::string_view engine) {
  for (const FieldName& f : kFieldNames) {
    if (f.engine == engine) return &f;
  }
  return nullptr;
}

}  // namespace

std::string JsonFieldOfEngineParameter(const std::string& parameter, const std::string& root) {
  std::string field = root;
  std::size_t start = 0;
  while (start <= parameter.size() && !parameter.empty()) {
    const std::size_t dot = parameter.find('.', start);
    const std::string_view part = std::string_view(parameter).substr(
        start, dot == std::string::npos ? std::string::npos : dot - start);
    const std::size_t bracket = part.find('[');
    const FieldName* name = FindFieldName(part.substr(0, bracket));
    if (name == nullptr) break;
    const std::string_view index = bracket == std::string_view::npos ? "" : part.substr(bracket);
    if (!name->json.empty()) field = JoinPath(field, std::string(name->json) + std::string(index));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return field;
}

void RethrowModelRefusal(const std::exception& e, const std::string& root) {
  const auto* refusal = dynamic_cast<const engine::InvalidParameter*>(&e);
  if (refusal == nullptr) throw ApiError(422, "model_refused", e.what(), root);
  std::string code = "model_refused";
  for (const RefusalCode& c : kRefusalCodes) {
    if (refusal->parameter().rfind(c.engine, 0) == 0) code = c.code;
  }
  throw ApiError(422, code, refusal->what(),
                 JsonFieldOfEngineParameter(refusal->parameter(), root));
}

}  // namespace srblab::api::internal
