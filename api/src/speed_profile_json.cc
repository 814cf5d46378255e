#include "internal/speed_profile_json.h"

#include <vector>

#include "internal/schema.h"
#include "srblab/api/service.h"
#include "srblab/api/units.h"

namespace srblab::api::internal {

using nlohmann::json;

namespace {

// Shaft speeds accepted, as speed_rpm's bound.
constexpr double kMaxRpm = 1e5;

json RpmField(const std::string& description) {
  return {{"type", "number"}, {"minimum", 0}, {"maximum", kMaxRpm}, {"description", description}};
}

}  // namespace

json SpeedProfileFieldSchema(const std::string& time_origin) {
  json point = {{"type", "object"},
                {"required", {"time_s", "rpm"}},
                {"properties",
                 {{"time_s",
                   {{"type", "number"},
                    {"minimum", 0},
                    {"maximum", Limits::kMaxDurationS * 10},
                    {"description", "time of the point in s, from " + time_origin}}},
                  {"rpm", RpmField("shaft speed at that time in rpm")}}}};
  json ramp = {{"type", "object"},
               {"required", {"start_rpm", "end_rpm", "duration_s"}},
               {"properties",
                {{"start_rpm", RpmField("shaft speed at " + time_origin + " in rpm")},
                 {"end_rpm", RpmField("shaft speed at the ramp's end in rpm, held after it")},
                 {"duration_s",
                  {{"type", "number"},
                   {"minimum", 0},
                   {"exclusiveMinimum", true},
                   {"maximum", Limits::kMaxDurationS * 10},
                   {"description", "length of the linear ramp in s"}}}}}};
  return {{"type", "object"},
          {"description",
           "shaft speed over time, replacing speed_rpm: a table (points, linear between, the "
           "first speed before and the last after) or a linear ramp; the ring and cage angles "
           "integrate it (docs/SIGNALS.md §1); absent: constant speed_rpm"},
          {"properties",
           {{"points",
             {{"type", "array"},
              {"items", point},
              {"minItems", 1},
              {"maxItems", kMaxSpeedProfilePoints}}},
            {"ramp", ramp}}}};
}

void CheckSpeedProfile(const json& request) {
  if (!request.contains("speed_profile")) return;
  const json& p = request["speed_profile"];
  if (p.contains("points") == p.contains("ramp")) {
    throw ApiError(400, "conflicting_fields",
                   "speed_profile: give exactly one of points (a table) and ramp", "speed_profile");
  }
  if (!p.contains("points")) return;
  const json& points = p["points"];
  for (size_t k = 1; k < points.size(); ++k) {
    if (!(points[k]["time_s"].get<double>() > points[k - 1]["time_s"].get<double>())) {
      const std::string field = IndexPath("speed_profile.points", k) + ".time_s";
      throw ApiError(400, "out_of_range", field + ": times must increase strictly", field);
    }
  }
}

std::optional<engine::SpeedProfile> SpeedProfileFromJson(const json& request) {
  if (!request.contains("speed_profile")) return std::nullopt;
  const json& p = request["speed_profile"];
  if (p.contains("ramp")) {
    const json& r = p["ramp"];
    return engine::SpeedProfile::Ramp(units::RpmToRadS(r["start_rpm"].get<double>()),
                                      units::RpmToRadS(r["end_rpm"].get<double>()),
                                      r["duration_s"].get<double>());
  }
  std::vector<engine::SpeedPoint> points;
  for (const json& q : p["points"]) {
    points.push_back(
        {.time = q["time_s"].get<double>(), .speed = units::RpmToRadS(q["rpm"].get<double>())});
  }
  return engine::SpeedProfile(std::move(points));
}

json ShaftSpeedToJson(const engine::SpeedProfile& profile, double t0, double t1) {
  return {{"start_rpm", units::RadSToRpm(profile.SpeedAt(t0))},
          {"end_rpm", units::RadSToRpm(profile.SpeedAt(t1))},
          {"min_rpm", units::RadSToRpm(profile.MinSpeed(t0, t1))},
          {"max_rpm", units::RadSToRpm(profile.MaxSpeed(t0, t1))},
          {"mean_rpm", units::RadSToRpm(profile.MeanSpeed(t0, t1))}};
}

json OrdersToJson(const engine::CharacteristicFrequencies& f) {
  const double r = f.shaft_hz;
  return {{"ftf", f.ftf_hz / r},
          {"bpfo", f.bpfo_hz / r},
          {"bpfi", f.bpfi_hz / r},
          {"bsf", f.bsf_hz / r}};
}

}  // namespace srblab::api::internal
