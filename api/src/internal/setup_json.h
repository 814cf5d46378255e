// The bearing-setup fields beyond the paper, shared by equilibrium, force-profile (and so sweeps)
// and each bearing of a transient (docs/MODEL.md §9, §11, §12):
//   "mounting"       fits, drive-up and ring temperatures → the operating clearance
//   "speed_effects"  the rollers' centrifugal force, shared or separate contact angles
//   "cage_slip"      the cage's mean slip and its random walk
// Each is absent from a normalized request unless given (the paper's model), and filled with
// its defaults when given. Results report the operating clearance and the realised cage speed.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "srblab/engine/bearing_force.h"
#include "srblab/engine/kinematics.h"
#include "srblab/engine/mounting.h"

namespace srblab::api::internal {

nlohmann::json MountingFieldSchema();
nlohmann::json SpeedEffectsFieldSchema();
nlohmann::json CageSlipFieldSchema();

// The three fields of `request` (where given) into setup.
void SetupExtrasFromJson(const nlohmann::json& request, engine::BearingSetup* setup);

// The setup a request describes at `path` (bearing completed, defects completed) checked as the
// engine would check it, before any work; end_time (s) bounds the slip's walk.
// @throws ApiError 422 naming the field.
void CheckSetup(const engine::BearingSetup& setup, double end_time, const std::string& path);

// {nominal_um, shaft_fit_um, housing_fit_um, drive_up_um, thermal_um, operating_um,
//  preload_bound_um}
nlohmann::json OperatingClearanceToJson(const engine::OperatingClearance& c);
// {kinematic_hz, mean_hz, spread_hz, mean_slip, spread_slip}: the cage speed realised over a
// record against its kinematic value.
nlohmann::json CageSpeedToJson(const engine::CageSpeedStatistics& realised, double kinematic);

}  // namespace srblab::api::internal
