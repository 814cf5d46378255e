#include "internal/transient_json.h"

#include <algorithm>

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

// The engine's defaults (tolerances, run-in) are the API's: one source of truth (docs/ROTOR.md
// has the tolerance study behind them).
const engine::TransientSpec& EngineDefaults() {
  static const engine::TransientSpec defaults{};
  return defaults;
}
// Wall-time ceiling of one transient job, in s: a 60 s simulation at tight tolerances fits.
constexpr double kMaxWallTimeS = 1800;
// Fewest samples a spectrum with a meaningful peak search has.
constexpr double kMinSamples = 16;
// Static loads per request: a rig has a few load stations; the bound keeps requests small.
constexpr int kMaxRotorLoads = 16;

json Vector3Schema(const std::string& description, double default_value, double limit) {
  json component = {
      {"type", "number"}, {"minimum", 0}, {"maximum", limit}, {"default", default_value}};
  return {{"type", "object"},
          {"description", description},
          {"default", json::object()},
          {"properties", {{"x", component}, {"y", component}, {"z", component}}}};
}

json RotorSchema() {
  const json positive_mm = {
      {"type", "number"}, {"minimum", 0}, {"maximum", 1e4}, {"exclusiveMinimum", true}};
  json segment = {{"type", "object"},
                  {"required", {"length_mm", "outer_diameter_mm"}},
                  {"properties",
                   {{"length_mm", positive_mm},
                    {"outer_diameter_mm", positive_mm},
                    {"inner_diameter_mm",
                     {{"type", "number"}, {"minimum", 0}, {"maximum", 1e4}, {"default", 0}}},
                    {"density_kg_per_m3",
                     {{"type", "number"},
                      {"minimum", 0},
                      {"maximum", 1e5},
                      {"exclusiveMinimum", true},
                      {"default", engine::kSteelDensity}}}}}};
  json disc = {{"type", "object"},
               {"required", {"mass_kg", "position_mm"}},
               {"properties",
                {{"mass_kg", {{"type", "number"}, {"minimum", 0}, {"maximum", 1e6}}},
                 {"transverse_inertia_kg_m2",
                  {{"type", "number"}, {"minimum", 0}, {"maximum", 1e6}, {"default", 0}}},
                 {"polar_inertia_kg_m2",
                  {{"type", "number"}, {"minimum", 0}, {"maximum", 1e6}, {"default", 0}}},
                 {"position_mm", {{"type", "number"}, {"minimum", -1e5}, {"maximum", 1e5}}}}}};
  json paper = json::array();
  for (const auto& s : engine::PaperRotor().segments) {
    paper.push_back({{"length_mm", units::MToMm(s.length)},
                     {"outer_diameter_mm", units::MToMm(s.outer_diameter)}});
  }
  return {{"type", "object"},
          {"default", json::object()},
          {"description",
           "rigid rotor of coaxial segments from the shaft start (z = 0) and discs; default the "
           "paper's Table 4 shaft"},
          {"properties",
           {{"segments",
             {{"type", "array"},
              {"items", segment},
              {"minItems", 1},
              {"maxItems", 64},
              {"default", paper}}},
            {"discs",
             {{"type", "array"}, {"items", disc}, {"maxItems", 16}, {"default", json::array()}}}}}};
}

json RotorBearingSchema() {
  return {
      {"type", "object"},
      {"properties",
       {{"bearing", BearingFieldSchema()},
        {"contact_model", ContactModelFieldSchema()},
        {"position_mm",
         {{"type", "number"},
          {"minimum", -1e5},
          {"maximum", 1e5},
          {"description",
           "bearing centre from the shaft start in mm (default 130 mm from each end, the paper's "
           "seats)"}}},
        {"defects", DefectsFieldSchema()},
        {"damping_N_s_per_m",
         Vector3Schema("viscous bearing damping c_b", engine::kDefaultBearingDamping, 1e9)},
        {"housing",
         {{"type", "object"},
          {"default", json::object()},
          {"description", "housing on a spring-damper support; mass_kg 0 = rigid"},
          {"properties",
           {{"mass_kg", {{"type", "number"}, {"minimum", 0}, {"maximum", 1e6}, {"default", 0}}},
            {"stiffness_N_per_m", Vector3Schema("support stiffness K_S", 0, 1e13)},
            {"damping_N_s_per_m", Vector3Schema("support damping C_S", 0, 1e9)}}}}},
        {"row_stagger_deg", Range(NumberField(0, "row stagger in degrees"), -180, 180)},
        {"roller0_angle_deg",
         Range(NumberField(0, "angle of roller 0 at t = 0 in degrees"), -360, 360)},
        {"mounting", MountingFieldSchema()},
        {"speed_effects", SpeedEffectsFieldSchema()},
        {"cage_slip", CageSlipFieldSchema()}}}};
}

Eigen::Vector3d XyzFromJson(const json& v) {
  return {v["x"].get<double>(), v["y"].get<double>(), v["z"].get<double>()};
}

json UnbalanceSchema() {
  return {
      {"type", "object"},
      {"default", json::object()},
      {"properties",
       {{"mass_kg", {{"type", "number"}, {"minimum", 0}, {"maximum", 1e3}, {"default", 0}}},
        {"eccentricity_mm", {{"type", "number"}, {"minimum", 0}, {"maximum", 1e3}, {"default", 0}}},
        {"phase_deg", {{"type", "number"}, {"minimum", -360}, {"maximum", 360}, {"default", 0}}},
        {"position_mm", {{"type", "number"}, {"minimum", -1e5}, {"maximum", 1e5}}}}}};
}

// Static external forces on the rotor (engine RotorLoad), each at an axial station.
json LoadsSchema() {
  const json load = {
      {"type", "object"},
      {"required", {"position_mm", "force_N"}},
      {"properties",
       {{"position_mm",
         {{"type", "number"},
          {"minimum", -1e5},
          {"maximum", 1e5},
          {"description", "axial station from the shaft start in mm"}}},
        {"force_N",
         Vector3Field("force on the rotor in N (y up: a weight is negative y)", kMaxLoadN)}}}};
  return {{"type", "array"},
          {"items", load},
          {"maxItems", kMaxRotorLoads},
          {"default", json::array()},
          {"description",
           "static external forces on the rotor beyond its weight (a loading device, a belt "
           "pull, a part not modelled as a disc), fixed in space"}};
}

// The "defects" shorthand for bearings[0].defects.
json MoveDefectShorthand(json j) {
  if (!j["defects"].empty()) {
    if (!j["bearings"][0]["defects"].empty()) {
      throw ApiError(400, "conflicting_fields",
                     "defects is shorthand for bearings[0].defects: give one of them", "defects");
    }
    j["bearings"][0]["defects"] = j["defects"];
  }
  j["defects"] = json::array();
  return j;
}

// Each bearing's geometry, default position and defects, checked before any work.
void CompleteBearings(json* j) {
  double length_mm = 0;
  for (const auto& s : (*j)["rotor"]["segments"]) length_mm += s["length_mm"].get<double>();
  // The paper's bearings sit at its Ø80 seat centres (engine PaperBearingPositions, 130 mm from
  // each end); a shorter rotor gets them a quarter of its length from each end.
  const double paper_seat_mm = units::MToMm(engine::PaperBearingPositions()[0]);
  const double seat = std::min(paper_seat_mm, length_mm / 4);
  const double defaults[2] = {seat, length_mm - seat};
  for (int k = 0; k < 2; ++k) {
    json& b = (*j)["bearings"][k];
    const std::string at = IndexPath("bearings", k);
    b["bearing"] = CompleteBearing(b["bearing"], at + ".bearing");
    if (!b.contains("position_mm")) b["position_mm"] = defaults[k];
    b["defects"] = CompleteDefects(b["defects"], at + ".defects");
    CheckDefects(b["defects"], BearingFromJson(b["bearing"]), at + ".defects");
    engine::BearingSetup setup = SetupFromJson(b);
    setup.defects = DefectsFromJson(b["defects"]);
    CheckSetup(setup, (*j)["run_in_s"].get<double>() + (*j)["duration_s"].get<double>(), at);
  }
}

void CheckTransientLimits(const json& j) {
  const double samples = j["duration_s"].get<double>() * j["sample_rate_hz"].get<double>();
  if (samples > Limits::kMaxSamples) {
    throw ApiError(413, "too_many_samples",
                   "duration_s × sample_rate_hz exceeds " +
                       std::to_string(static_cast<long long>(Limits::kMaxSamples)) + " samples",
                   "duration_s");
  }
  if (samples < kMinSamples) {
    throw ApiError(400, "too_few_samples",
                   "duration_s × sample_rate_hz must give at least 16 samples", "duration_s");
  }
  if (j["run_in_s"].get<double>() + j["duration_s"].get<double>() > Limits::kMaxDurationS) {
    throw ApiError(
        413, "too_long",
        "run_in_s + duration_s exceeds " + std::to_string(int(Limits::kMaxDurationS)) + " s",
        "run_in_s");
  }
}

// The rotor, the bearing order and everything else the engine checks (supports, loads),
// refused before the job is queued.
void CheckRotor(const json& j) {
  const engine::TransientSpec spec = TransientSpecFromJson(j);
  try {
    engine::CalcMassProperties(spec.rotor);  // names "segments[i]..." within the rotor
  } catch (const std::invalid_argument& e) {
    RethrowModelRefusal(e, "rotor");
  }
  if (!(spec.bearings[0].position < spec.bearings[1].position)) {
    throw ApiError(422, "model_refused",
                   "bearings[1].position_mm must be greater than bearings[0].position_mm",
                   "bearings[1].position_mm");
  }
  try {
    engine::ValidateTransientSpec(spec);  // names fields of the whole spec
  } catch (const std::invalid_argument& e) {
    RethrowModelRefusal(e, "");
  }
}

}  // namespace

const std::vector<std::string>& TransientTrimmable() {
  static const std::vector<std::string> trimmable = {"signals", "spectra"};
  return trimmable;
}

json TransientSchema() {
  return {
      {"type", "object"},
      {"properties",
       {{"rotor", RotorSchema()},
        {"bearings",
         {{"type", "array"},
          {"items", RotorBearingSchema()},
          {"minItems", 2},
          {"maxItems", 2},
          {"default", {json::object(), json::object()}},
          {"description", "bearing 1 (nearer the shaft start) and bearing 2"}}},
        {"defects", DefectsFieldSchema()},
        {"speed_rpm", Range(NumberField(750, "rotor speed in rpm"), 0, 1e5, true)},
        {"speed_profile", SpeedProfileFieldSchema("the start of the run-in")},
        {"duration_s", Range(NumberField(1.0, "recorded time after the run-in in s"), 0,
                             Limits::kMaxDurationS, true)},
        {"run_in_s", Range(NumberField(EngineDefaults().run_in,
                                       "simulated and discarded before recording, in s"),
                           0, Limits::kMaxDurationS)},
        {"sample_rate_hz",
         Range(NumberField(20000, "output sample rate in Hz"), 0, Limits::kMaxSampleRateHz, true)},
        {"rtol", Range(NumberField(EngineDefaults().relative_tolerance,
                                   "relative tolerance of the Dormand–Prince error control"),
                       0, 0.1, true)},
        {"atol",
         Range(NumberField(EngineDefaults().absolute_tolerance, "absolute tolerance (m, rad, m/s)"),
               0, 1e-3, true)},
        {"gravity_m_per_s2",
         Range(NumberField(engine::kStandardGravity, "gravity along -y in m/s²"), 0, 100)},
        {"unbalance", UnbalanceSchema()},
        {"loads", LoadsSchema()},
        {"window", WindowFieldSchema()},
        {"wall_time_limit_s",
         Range(NumberField(600, "stop the job after this wall time in s"), 0, kMaxWallTimeS, true)},
        {"include", IncludeFieldSchema(TransientTrimmable())}}}};
}

json CompleteTransient(json j) {
  j = MoveDefectShorthand(std::move(j));
  CompleteBearings(&j);
  CheckTransientLimits(j);
  CheckSpeedProfile(j);
  if (j.contains("speed_profile")) {
    for (size_t k = 0; k < j["bearings"].size(); ++k) {
      const json& b = j["bearings"][k];
      if (b.contains("speed_effects") && b["speed_effects"]["centrifugal"].get<bool>()) {
        throw ApiError(400, "conflicting_fields",
                       "speed_profile: speed effects are evaluated at one speed; drop " +
                           IndexPath("bearings", k) + ".speed_effects.centrifugal",
                       "speed_profile");
      }
    }
  }
  CheckRotor(j);
  return j;
}

engine::TransientSpec TransientSpecFromJson(const json& request) {
  engine::TransientSpec spec;
  spec.rotor.segments.clear();
  for (const auto& s : request["rotor"]["segments"]) {
    spec.rotor.segments.push_back(
        {.length = units::MmToM(s["length_mm"].get<double>()),
         .outer_diameter = units::MmToM(s["outer_diameter_mm"].get<double>()),
         .inner_diameter = units::MmToM(s["inner_diameter_mm"].get<double>()),
         .density = s["density_kg_per_m3"].get<double>()});
  }
  for (const auto& d : request["rotor"]["discs"]) {
    spec.rotor.discs.push_back({.mass = d["mass_kg"].get<double>(),
                                .transverse_inertia = d["transverse_inertia_kg_m2"].get<double>(),
                                .polar_inertia = d["polar_inertia_kg_m2"].get<double>(),
                                .position = units::MmToM(d["position_mm"].get<double>())});
  }
  for (int k = 0; k < 2; ++k) {
    const json& b = request["bearings"][k];
    engine::RotorBearing& rb = spec.bearings[k];
    rb.setup = SetupFromJson(b);
    rb.setup.defects = DefectsFromJson(b["defects"]);
    rb.position = units::MmToM(b["position_mm"].get<double>());
    rb.damping = XyzFromJson(b["damping_N_s_per_m"]);
    rb.housing.mass = b["housing"]["mass_kg"].get<double>();
    rb.housing.stiffness = XyzFromJson(b["housing"]["stiffness_N_per_m"]);
    rb.housing.damping = XyzFromJson(b["housing"]["damping_N_s_per_m"]);
  }
  spec.speed = units::RpmToRadS(request["speed_rpm"].get<double>());
  spec.speed_profile = SpeedProfileFromJson(request);
  spec.duration = request["duration_s"].get<double>();
  spec.run_in = request["run_in_s"].get<double>();
  spec.sample_rate = request["sample_rate_hz"].get<double>();
  spec.relative_tolerance = request["rtol"].get<double>();
  spec.absolute_tolerance = request["atol"].get<double>();
  spec.gravity = request["gravity_m_per_s2"].get<double>();
  const json& u = request["unbalance"];
  spec.unbalance.mass = u["mass_kg"].get<double>();
  spec.unbalance.eccentricity = units::MmToM(u["eccentricity_mm"].get<double>());
  spec.unbalance.phase = units::DegToRad(u["phase_deg"].get<double>());
  if (u.contains("position_mm"))
    spec.unbalance.position = units::MmToM(u["position_mm"].get<double>());
  for (const auto& l : request["loads"]) {
    spec.loads.push_back({.force = Vector3FromJson(l["force_N"], 1.0),
                          .position = units::MmToM(l["position_mm"].get<double>())});
  }
  return spec;
}

}  // namespace srblab::api::internal
