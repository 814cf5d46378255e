#include "internal/defect_json.h"

#include <algorithm>
#include <cmath>
#include <string_view>

#include "internal/convert.h"
#include "internal/schema.h"
#include "srblab/api/service.h"
#include "srblab/api/units.h"

namespace srblab::api::internal {
namespace {

using nlohmann::json;

// Defect locations by their JSON name (the "race" field), in the schema's order.
struct LocationJson {
  const char* name;
  engine::DefectLocation location;
};
constexpr LocationJson kLocations[] = {{"outer", engine::DefectLocation::kOuterRace},
                                       {"inner", engine::DefectLocation::kInnerRace},
                                       {"roller", engine::DefectLocation::kRollingElement}};

// One dimension of a shape in JSON, in mm, besides the depth every shape has.
struct ShapeDimension {
  const char* key;
  double default_mm;
  const char* description;
};

// Defect shapes by their JSON name (the engine shape's kName), in the schema's order: their
// dimensions and how a completed JSON defect becomes the engine shape.
struct ShapeJson {
  const char* name;
  std::vector<ShapeDimension> dimensions;
  engine::DefectShape (*from_json)(const json& defect);
};

double Millimetres(const json& d, const char* key) { return units::MmToM(d.at(key).get<double>()); }

engine::DefectShape EllipseFromJson(const json& d) {
  return engine::EllipticalConcavity{.semi_axis_a = Millimetres(d, "semi_axis_a_mm"),
                                     .semi_axis_b = Millimetres(d, "semi_axis_b_mm"),
                                     .depth = Millimetres(d, "depth_mm")};
}

engine::DefectShape RectangularFromJson(const json& d) {
  return engine::RectangularSpall{.length = Millimetres(d, "length_mm"),
                                  .depth = Millimetres(d, "depth_mm")};
}

const std::vector<ShapeJson>& Shapes() {
  static const std::vector<ShapeJson> shapes = {
      {engine::EllipticalConcavity::kName,
       {{"semi_axis_a_mm", 10.0,
         "ellipse: semi-axis a along the rolling direction in mm (default 10)"},
        {"semi_axis_b_mm", 5.0, "ellipse: semi-axis b normal to the surface in mm (default 5)"}},
       EllipseFromJson},
      {engine::RectangularSpall::kName,
       {{"length_mm", 2.0, "rectangular: length L along the rolling direction in mm (default 2)"}},
       RectangularFromJson},
  };
  return shapes;
}

// Every shape's depth default, in mm (the paper's 0.05 mm).
constexpr double kDefaultDepthMm = 0.05;

const ShapeJson& FindShape(const std::string& name) {
  for (const ShapeJson& s : Shapes()) {
    if (s.name == name) return s;
  }
  throw ApiError(400, "not_allowed", "unknown defect shape '" + name + "'", "shape");
}

engine::DefectLocation LocationFromJson(const std::string& name) {
  for (const LocationJson& l : kLocations) {
    if (l.name == name) return l.location;
  }
  throw ApiError(400, "not_allowed", "unknown defect race '" + name + "'", "race");
}

std::string LocationToJson(engine::DefectLocation location) {
  for (const LocationJson& l : kLocations) {
    if (l.location == location) return l.name;
  }
  return engine::ToString(location);
}

engine::DefectRows RowsFromJson(const json& rows) {
  if (rows.size() == 2) return engine::DefectRows::kBoth;
  return rows[0] == 2 ? engine::DefectRows::kRow2 : engine::DefectRows::kRow1;
}

// Shape defaults filled, fields of the other shapes refused, rows sorted and deduplicated.
json CompleteDefect(json d, const std::string& at) {
  const std::string shape_name = d["shape"].get<std::string>();
  const ShapeJson& shape = FindShape(shape_name);
  for (const ShapeJson& other : Shapes()) {
    if (&other == &shape) continue;
    for (const ShapeDimension& dim : other.dimensions) {
      if (d.contains(dim.key)) {
        throw ApiError(400, "not_allowed",
                       JoinPath(at, dim.key) + ": not used by shape '" + shape_name + "'",
                       JoinPath(at, dim.key));
      }
    }
  }
  for (const ShapeDimension& dim : shape.dimensions) {
    if (!d.contains(dim.key)) d[dim.key] = dim.default_mm;
  }
  // The roller a rolling-element defect rides on; absent from race defects, so that theirs stay
  // as they were.
  const bool on_roller =
      LocationFromJson(d["race"].get<std::string>()) == engine::DefectLocation::kRollingElement;
  if (on_roller && !d.contains("roller_index")) d["roller_index"] = 0;
  if (!on_roller && d.contains("roller_index")) {
    throw ApiError(400, "not_allowed",
                   JoinPath(at, "roller_index") + ": only a defect with race 'roller' has one",
                   JoinPath(at, "roller_index"));
  }
  if (!d.contains("depth_mm")) d["depth_mm"] = kDefaultDepthMm;
  std::sort(d["rows"].begin(), d["rows"].end());
  if (d["rows"].size() == 2 && d["rows"][0] == d["rows"][1]) d["rows"] = {d["rows"][0]};
  return d;
}

engine::Defect DefectFromJson(const json& d) {
  return {.location = LocationFromJson(d.at("race").get<std::string>()),
          .shape = FindShape(d.at("shape").get<std::string>()).from_json(d),
          .rows = RowsFromJson(d.at("rows")),
          .position_angle = units::DegToRad(d.at("position_deg").get<double>()),
          .roller = d.value("roller_index", 0)};
}

}  // namespace

json DefectsFieldSchema() {
  const json mm = {
      {"type", "number"}, {"minimum", 0}, {"maximum", 1000}, {"exclusiveMinimum", true}};
  json races = json::array(), shapes = json::array();
  for (const LocationJson& l : kLocations) races.push_back(l.name);
  for (const ShapeJson& s : Shapes()) shapes.push_back(s.name);
  json properties = {
      {"race",
       {{"type", "string"},
        {"enum", races},
        {"default", kLocations[0].name},
        {"description", "the surface it lies on: the outer or inner race, or a roller"}}},
      {"roller_index",
       {{"type", "integer"},
        {"minimum", 0},
        {"maximum", engine::kMaxRollersPerRow - 1},
        {"description",
         "race 'roller' only: roller i of its row (0 = the roller at roller0_angle_deg at t = 0; "
         "default 0)"}}},
      {"shape", {{"type", "string"}, {"enum", shapes}, {"default", Shapes().front().name}}},
      {"rows",
       {{"type", "array"},
        {"items", {{"type", "integer"}, {"minimum", 1}, {"maximum", 2}}},
        {"minItems", 1},
        {"maxItems", 2},
        {"default", {1}},
        {"description", "rows the defect spans: [1], [2] or [1, 2]"}}},
      {"position_deg",
       {{"type", "number"},
        {"minimum", -360},
        {"maximum", 720},
        {"default", 270},
        {"description",
         "centre angle at t = 0, counter-clockwise: on a race from +x (270 = bottom), on a "
         "roller from the point facing the outer race"}}},
      {"depth_mm", mm}};
  properties["depth_mm"]["description"] = "depth D_d of the deepest point in mm (default 0.05)";
  for (const ShapeJson& s : Shapes()) {
    for (const ShapeDimension& dim : s.dimensions) {
      properties[dim.key] = mm;
      properties[dim.key]["description"] = dim.description;
    }
  }
  return {{"type", "array"},
          {"items", {{"type", "object"}, {"properties", properties}}},
          {"maxItems", Limits::kMaxDefects},
          {"default", json::array()},
          {"description",
           "localized defects (elliptical concavities or rectangular spalls) on a race or a "
           "roller"}};
}

json CompleteDefects(const json& defects, const std::string& path) {
  json out = json::array();
  for (std::size_t i = 0; i < defects.size(); ++i) {
    out.push_back(CompleteDefect(defects[i], IndexPath(path, i)));
  }
  return out;
}

void CheckDefects(const json& defects, const engine::BearingGeometry& g, const std::string& path) {
  for (std::size_t i = 0; i < defects.size(); ++i) {
    try {
      engine::ValidateDefect(DefectFromJson(defects[i]), g);
    } catch (const std::invalid_argument& e) {
      RethrowModelRefusal(e, IndexPath(path, i));
    }
  }
}

std::vector<engine::Defect> DefectsFromJson(const json& defects) {
  std::vector<engine::Defect> out;
  for (const auto& d : defects) out.push_back(DefectFromJson(d));
  return out;
}

json DefectGeometryToJson(const engine::DefectGeometry& g) {
  json out = {{"race", LocationToJson(g.defect.location)},
              {"shape", engine::ToString(g.defect.shape)},
              {"chord_width_mm", units::MToMm(g.chord_width)},
              {"angular_width_deg", units::RadToDeg(g.angular_width)},
              {"race_radius_mm", units::MToMm(g.surface_radius)},
              {"max_depth_mm", units::MToMm(engine::DepthOf(g.defect.shape))},
              {"warnings", g.warnings}};
  if (g.defect.location == engine::DefectLocation::kRollingElement) {
    out["roller_index"] = g.defect.roller;
  }
  out["min_curvature_radius_mm"] = std::isfinite(g.min_curvature_radius)
                                       ? json(units::MToMm(g.min_curvature_radius))
                                       : json(nullptr);
  if (!g.contacts.empty() && !g.contacts.front().stiffness.empty()) {
    out["stiffness_at_centre_N_per_m1_5"] = g.contacts.front().stiffness.front();
    out["healthy_stiffness_N_per_m1_5"] = g.healthy_stiffness;
  }
  return out;
}

}  // namespace srblab::api::internal
