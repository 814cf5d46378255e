// The signal route's request (docs/SIGNALS.md, "Sensor model") as JSON: its schema, its
// completion, and the simulation of the sensor signal it asks for. Shared by the signal route
// and the datasets job, whose signals are signal requests.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "srblab/engine/force_profile.h"
#include "srblab/engine/kinematics.h"
#include "srblab/engine/sensor.h"

namespace srblab::api::internal {

// The request schema without its "include" (the route adds it).
nlohmann::json SignalSchema();
// Completes the inline force profile (or the bearing of a given signal) and checks the modes
// and the table against the sample rate. @throws ApiError naming the field.
nlohmann::json CompleteSignal(nlohmann::json request);

// A simulated sensor record: the engine's signal and what it was simulated on.
struct SimulatedSensor {
  engine::SensorSignal sensor;
  double sample_rate = 0;  // in Hz
  engine::BearingGeometry bearing;
  engine::RingSpeeds speeds;  // in rad/s
  std::string input_unit;     // "N" for a force
};

// Runs the (completed) request: the inline force profile or the given signal, through the
// structure, plus harmonics and noise. @throws Cancelled, an engine refusal.
SimulatedSensor SimulateSensor(const nlohmann::json& request,
                               const engine::ProgressCallback& progress = {});

}  // namespace srblab::api::internal
