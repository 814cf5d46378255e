// The optional "speed_profile" of force-profile and transient requests (and of diagnose, for
// order tracking): the shaft speed over time, as a table or a ramp
// (docs/SIGNALS.md §1):
//   {"points": [{"time_s": 0, "rpm": 600}, {"time_s": 1, "rpm": 1200}]}   linear between points
//   {"ramp": {"start_rpm": 600, "end_rpm": 1200, "duration_s": 1}}        then the end speed held
// Absent: the constant speed_rpm, exactly as before. Given: it replaces speed_rpm.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "srblab/engine/kinematics.h"
#include "srblab/engine/speed_profile.h"

namespace srblab::api::internal {

// Most points a request's table may hold.
inline constexpr int kMaxSpeedProfilePoints = 10'000;

nlohmann::json SpeedProfileFieldSchema(const std::string& time_origin);

// Checks request["speed_profile"] beyond the schema: exactly one of points and ramp, times
// strictly increasing. @throws ApiError 400 naming the field.
void CheckSpeedProfile(const nlohmann::json& request);

// The request's profile of the shaft speed, in rad/s; empty when the request has none.
std::optional<engine::SpeedProfile> SpeedProfileFromJson(const nlohmann::json& request);

// {start_rpm, end_rpm, min_rpm, max_rpm, mean_rpm} over [t0, t1] (s).
nlohmann::json ShaftSpeedToJson(const engine::SpeedProfile& profile, double t0, double t1);

// {ftf, bpfo, bpfi, bsf}: the characteristic frequencies in orders of the shaft speed (f / f_R),
// which stay put when the speed changes.
nlohmann::json OrdersToJson(const engine::CharacteristicFrequencies& f);

}  // namespace srblab::api::internal
