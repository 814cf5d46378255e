// POST /v1/equilibrium: inner-ring displacement, roller loads and tangent stiffness under an
// applied load (docs/MODEL.md §7).
#include <algorithm>
#include <cmath>

#include "internal/convert.h"
#include "internal/figures.h"
#include "internal/routes.h"
#include "internal/schema.h"
#include "internal/setup_json.h"
#include "srblab/api/units.h"
#include "srblab/engine/equilibrium.h"

namespace srblab::api::internal {

using nlohmann::json;

namespace {

// The load the paper's displacement e_y = −32.4 µm produces on 22216-EK (F_y ≈ 9.0 kN with the
// Hamrock–Brewe stiffness), so that {} reproduces the paper's operating point.
constexpr double kPaperEquivalentLoadN = -9000;

json RollersToJson(const engine::RollerLoads& r, const engine::BearingGeometry& g) {
  json row = json::array(), index = json::array(), angle = json::array(),
       deflection = json::array(), load = json::array(), contact = json::array(),
       outer_load = json::array(), outer_contact = json::array();
  for (int k = 0; k < r.load.size(); ++k) {
    row.push_back(k / g.rollers_per_row + 1);
    index.push_back(k % g.rollers_per_row);
    angle.push_back(AngleInTurnDeg(r.angle(k)));
    deflection.push_back(units::MToUm(r.deflection(k)));
    load.push_back(r.load(k));
    contact.push_back(units::RadToDeg(r.contact_angle(k)));
    outer_load.push_back(r.outer_load(k));
    outer_contact.push_back(units::RadToDeg(r.outer_contact_angle(k)));
  }
  // load_N and contact_angle_deg are the inner contact's; with speed effects the outer contact
  // carries more, along its own angle (docs/MODEL.md §11).
  return {{"row", row},
          {"index", index},
          {"angle_deg", angle},
          {"deflection_um", deflection},
          {"load_N", load},
          {"contact_angle_deg", contact},
          {"outer_load_N", outer_load},
          {"outer_contact_angle_deg", outer_contact}};
}

json EquilibriumSchema() {
  json load = Vector3Field("applied load on the inner ring in N (y up)", kMaxLoadN);
  load["default"] = {{"x", 0.0}, {"y", kPaperEquivalentLoadN}, {"z", 0.0}};
  return {{"type", "object"},
          {"properties",
           {{"bearing", BearingFieldSchema()},
            {"contact_model", ContactModelFieldSchema()},
            {"load_N", load},
            {"row_stagger_deg",
             Range(NumberField(0, "row 2 turned by +Δ, row 1 by −Δ, in degrees"), -180, 180)},
            {"roller0_angle_deg",
             Range(NumberField(0, "angle of roller 0 from +x in degrees"), -360, 360)},
            {"mounting", MountingFieldSchema()},
            {"speed_effects", SpeedEffectsFieldSchema()},
            {"speed_rpm",
             {{"type", "number"},
              {"minimum", 0},
              {"maximum", 1e5},
              {"description", "inner ring speed in rpm, for speed_effects only (absent: 0)"}}},
            {"outer_speed_rpm",
             {{"type", "number"},
              {"minimum", -1e5},
              {"maximum", 1e5},
              {"description", "outer ring speed in rpm, for speed_effects only (absent: 0)"}}}}}};
}

// The ring speeds of a static solve: they matter only for the centrifugal force.
engine::RingSpeeds StaticSpeedsFromJson(const json& request) {
  return {.inner = units::RpmToRadS(request.value("speed_rpm", 0.0)),
          .outer = units::RpmToRadS(request.value("outer_speed_rpm", 0.0))};
}

json CompleteEquilibrium(json j) {
  j["bearing"] = CompleteBearing(j["bearing"], "bearing");
  if (j.contains("speed_effects") && j["speed_effects"]["centrifugal"].get<bool>() &&
      !j.contains("speed_rpm")) {
    throw ApiError(400, "missing_field",
                   "speed_rpm: speed_effects.centrifugal needs the speed it acts at", "speed_rpm");
  }
  CheckSetup(SetupFromJson(j), 0, "");
  return j;
}

json ComputeEquilibrium(const json& request, const JobControl&) {
  const engine::BearingSetup setup = SetupFromJson(request);
  const engine::BearingForceModel model(setup, StaticSpeedsFromJson(request));
  const Eigen::Vector3d w = Vector3FromJson(request["load_N"], 1.0);
  const engine::EquilibriumResult e = engine::SolveStaticEquilibrium(model, w);
  if (!e.IsSolutionUsable()) {
    throw ApiError(422, engine::ToString(e.status), e.message, "load_N");
  }
  json stiffness = json::array();
  for (int i = 0; i < 3; ++i) {
    stiffness.push_back({e.stiffness(i, 0), e.stiffness(i, 1), e.stiffness(i, 2)});
  }
  json out = {{"bearing", setup.geometry.name},
              {"status", engine::ToString(e.status)},
              {"message", e.message},
              {"iterations", e.iterations},
              {"load_N", request["load_N"]},
              {"displacement_um", Vector3ToJson(e.displacement, units::kMetrePerMicrometre)},
              {"bearing_force_N", Vector3ToJson(e.bearing_force, 1.0)},
              {"residual_N", e.residual},
              {"stiffness_N_per_m", stiffness},
              {"loaded_rollers", (e.rollers.load > 0).count()},
              {"max_roller_load_N", e.max_roller_load},
              {"max_contact_pressure_MPa", units::PaToMpa(e.max_contact_pressure)},
              {"operating_clearance", OperatingClearanceToJson(model.operating_clearance())},
              {"centrifugal_force_N", model.centrifugal_force()},
              {"rollers", RollersToJson(e.rollers, setup.geometry)}};
  out["warnings"] = json::array();
  if (e.status == engine::EquilibriumStatus::kExceedsStaticCapacity) {
    out["warnings"].push_back(e.message);
  }
  for (const std::string& w : e.warnings) out["warnings"].push_back(w);
  return out;
}

render::Figure RollerLoadsFigure(const ResultView& result) {
  render::Figure fig;
  const std::string bearing = result.Contains("bearing") ? result["bearing"].String() : "";
  fig.title = "Roller loads, " + bearing + " (row 1 and row 2)";
  fig.panels = RollerLoadPanels(result["rollers"]);
  fig.columns = std::max<int>(1, static_cast<int>(fig.panels.size()));
  return fig;
}

std::string RollersCsv(const ResultView& result) {
  const ResultView x = result["rollers"];
  return WriteCsv({"row", "index", "angle_deg", "deflection_um", "load_N", "contact_angle_deg",
                   "outer_load_N", "outer_contact_angle_deg"},
                  {x["row"], x["index"], x["angle_deg"], x["deflection_um"], x["load_N"],
                   x["contact_angle_deg"], x["outer_load_N"], x["outer_contact_angle_deg"]});
}

}  // namespace

RouteImpl MakeEquilibriumRoute() {
  RouteImpl r;
  r.info.name = "equilibrium";
  r.info.path = "/v1/equilibrium";
  r.info.summary = "Static equilibrium under a load: displacement, roller loads, tangent stiffness";
  r.info.main_plot = "roller_loads";
  r.info.request_schema = EquilibriumSchema();
  r.info.example_request = {{"load_N", {{"x", 0}, {"y", -10000}, {"z", 500}}}};
  r.complete = CompleteEquilibrium;
  r.compute = ComputeEquilibrium;
  r.plots = {{"roller_loads", RollerLoadsFigure}};
  r.tables = {{"rollers", RollersCsv}};
  return r;
}

}  // namespace srblab::api::internal
