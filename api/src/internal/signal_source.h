// A stored run's signal as the input of a diagnosis: `"source": {"run_id": "...", "channel":
// "bearings[0].acceleration.y"}` closes the loop from simulation to diagnosis. The run comes from
// the store through the RunLookup the server hands NormalizeRequest (api/ never sees the store).
//
// Channels, by the source run's route:
//   force-profile   force.x, force.y (default), force.z                         (N)
//   transient       bearings[k].{displacement, velocity, acceleration, force}.{x, y, z}, k = 0, 1
//                   (µm, mm/s, m/s², N; default bearings[0].acceleration.y)
//   signal          acceleration (the housing sensor's record, m/s²)
//   diagnose        signal (the record it diagnosed)
// The source gives the signal, sample_rate_hz and signal_unit, and the bearing and speeds that
// the request does not give itself.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>

#include "srblab/api/service.h"

namespace srblab::api::internal {

// Schema of the `source` field.
nlohmann::json SignalSourceSchema();

// The request with its `source` resolved into the fields above, or nullopt when it names no
// source. @throws ApiError 400 (a malformed source, an unknown channel, a signal or sample rate
// given beside it, no_run_store without `runs`), 404/409/410 from `runs` (naming
// source.run_id), 409 (a stored result without the channel), 422 (a run of a route without
// signals).
std::optional<nlohmann::json> ResolveSignalSource(const nlohmann::json& body,
                                                  const RunLookup& runs);

}  // namespace srblab::api::internal
