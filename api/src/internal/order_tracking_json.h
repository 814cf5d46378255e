// Order tracking in the diagnose route (docs/SIGNALS.md §2): the request
// gives the shaft's speed as
//   "speed_profile"  a table or ramp (speed_profile_json.h), its time from the record's first
//                    sample; a stored force-profile or transient run's own profile comes with
//                    its signal (source);
//   "tachometer"     a once-per-revolution pulse channel, one sample per signal sample (in JSON,
//                    or "tachometer_channel" of a multichannel WAV, FLAC or CSV body);
// and the result gains "diagnosis.order_tracking" (the families in orders, the verdict) and
// "envelope_order_spectrum", with a plot and a table of it.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "internal/result_view.h"
#include "srblab/engine/diagnosis.h"
#include "srblab/render/figure.h"

namespace srblab::api::internal {

// {"speed_profile": ..., "tachometer": ...} for the diagnose schema.
nlohmann::json OrderTrackingFieldsSchema();

// Not both; a tachometer as long as the signal; the profile's own checks.
// @throws ApiError 400 naming the field.
void CheckOrderTracking(const nlohmann::json& request);

// "speed_profile", "tachometer", or "" when the request tracks no orders.
std::string OrderTrackingSource(const nlohmann::json& request);

// θ(t_i) of every signal sample from the request's speed profile or tachometer; empty without.
// @throws ApiError 422 naming the field (a tachometer without enough pulses).
std::vector<double> ShaftAngleFromJson(const nlohmann::json& request);

// {"source", "samples_per_revolution", "revolutions", "shaft_speed" {min_rpm, max_rpm,
// mean_rpm}, "orders" {ftf, bpfo, bpfi, bsf}, "verdict", "summary", "faults", "families"}: the
// families as DiagnosisToJson's with every *_hz and f_hz in orders (*_orders, orders).
nlohmann::json OrderDiagnosisToJson(const engine::OrderDiagnosis& o, const std::string& source);

// {"resolution_orders", "orders", "amplitude", "background"} up to the families' range.
nlohmann::json EnvelopeOrderSpectrumToJson(const engine::OrderDiagnosis& o);

render::Figure EnvelopeOrderSpectrumFigure(const ResultView& result);
std::string EnvelopeOrderSpectrumCsv(const ResultView& result);

}  // namespace srblab::api::internal
