#include "internal/order_tracking_json.h"

#include <algorithm>
#include <cstdio>

#include "internal/diagnosis_json.h"
#include "internal/figures.h"
#include "internal/routes.h"
#include "internal/speed_profile_json.h"
#include "srblab/api/service.h"
#include "srblab/api/units.h"
#include "srblab/engine/errors.h"
#include "srblab/engine/order_tracking.h"

namespace srblab::api::internal {

using nlohmann::json;

namespace {

// A family's JSON (DiagnosisToJson) with its frequencies renamed to what they are: orders.
json InOrders(json family) {
  json out = json::object();
  for (auto it = family.begin(); it != family.end(); ++it) {
    std::string key = it.key();
    if (key.size() > 3 && key.compare(key.size() - 3, 3, "_hz") == 0) {
      key = key.substr(0, key.size() - 3) + "_orders";
    }
    out[key] = it.value();
  }
  for (const char* kind : {"harmonics", "sidebands"}) {
    for (json& line : out[kind]) {
      line["orders"] = line["f_hz"];
      line.erase("f_hz");
    }
  }
  return out;
}

}  // namespace

json OrderTrackingFieldsSchema() {
  return {{"speed_profile", SpeedProfileFieldSchema("the record's first sample")},
          {"tachometer",
           {{"type", "array"},
            {"items", {{"type", "number"}}},
            {"maxItems", Limits::kMaxArrayLength},
            {"description",
             "a once-per-revolution pulse channel, one sample per signal sample, for order "
             "tracking (or tachometer_channel of a multichannel WAV, FLAC or CSV body)"}}}};
}

void CheckOrderTracking(const json& request) {
  if (request.contains("speed_profile") && request.contains("tachometer")) {
    throw ApiError(400, "conflicting_fields",
                   "give either speed_profile or tachometer for order tracking, not both",
                   "tachometer");
  }
  CheckSpeedProfile(request);
  if (request.contains("tachometer") && request["tachometer"].size() != request["signal"].size()) {
    throw ApiError(400, "out_of_range",
                   "tachometer: has " + std::to_string(request["tachometer"].size()) +
                       " samples; it needs one per signal sample (" +
                       std::to_string(request["signal"].size()) + ")",
                   "tachometer");
  }
}

std::string OrderTrackingSource(const json& request) {
  if (request.contains("speed_profile")) return "speed_profile";
  if (request.contains("tachometer")) return "tachometer";
  return "";
}

std::vector<double> ShaftAngleFromJson(const json& request) {
  const int n = static_cast<int>(request["signal"].size());
  const double fs = request["sample_rate_hz"].get<double>();
  if (request.contains("speed_profile")) {
    return engine::ShaftAngleFromProfile(*SpeedProfileFromJson(request), n, fs);
  }
  if (!request.contains("tachometer")) return {};
  const std::vector<double> tachometer = request["tachometer"].get<std::vector<double>>();
  try {
    return engine::ShaftAngleFromPulses(engine::FindTachometerPulses(tachometer, fs), n, fs);
  } catch (const engine::InvalidParameter& e) {
    throw ApiError(422, "model_refused", std::string("tachometer: ") + e.what(), "tachometer");
  }
}

json OrderDiagnosisToJson(const engine::OrderDiagnosis& o, const std::string& source) {
  engine::Diagnosis d;  // DiagnosisToJson's family fields, then renamed
  d.families = o.families;
  d.verdict = o.verdict;  // Faults() lists the clear families of a fault verdict only
  d.suspects = o.suspects;
  const json hz = DiagnosisToJson(d, 0);
  json faults = json::array(), families = json::array();
  for (const json& f : hz["faults"]) faults.push_back(InOrders(f));
  for (const json& f : hz["families"]) families.push_back(InOrders(f));
  return {{"source", source},
          {"samples_per_revolution", o.samples_per_revolution},
          {"revolutions", o.revolutions},
          {"shaft_speed",
           {{"min_rpm", units::RadSToRpm(o.min_shaft_hz * units::kRadPerSecondPerHz)},
            {"max_rpm", units::RadSToRpm(o.max_shaft_hz * units::kRadPerSecondPerHz)},
            {"mean_rpm", units::RadSToRpm(o.mean_shaft_hz * units::kRadPerSecondPerHz)}}},
          {"orders", OrdersToJson(o.orders)},
          {"shaft_order", o.shaft_order},
          {"verdict", engine::ToString(o.verdict)},
          {"suspects", hz["suspects"]},
          {"summary", o.summary},
          {"faults", faults},
          {"families", families}};
}

json EnvelopeOrderSpectrumToJson(const engine::OrderDiagnosis& o) {
  const engine::Spectrum& s = o.envelope_spectrum;
  const std::size_t n = std::min(o.background.size(), s.amplitude.size());
  return {{"resolution_orders", s.resolution_hz},
          {"orders", std::vector<double>(s.frequency_hz.begin(), s.frequency_hz.begin() + n)},
          {"amplitude", std::vector<double>(s.amplitude.begin(), s.amplitude.begin() + n)},
          {"background", std::vector<double>(o.background.begin(), o.background.begin() + n)}};
}

render::Figure EnvelopeOrderSpectrumFigure(const ResultView& result) {
  const ResultView s = result["envelope_order_spectrum"];
  const ResultView tracking = result["diagnosis"]["order_tracking"];
  render::Figure fig;
  fig.title = "Envelope order spectrum: " + tracking["verdict"].String();
  render::Panel panel = TimePanel("", s["orders"], s["amplitude"], "SES amplitude");
  panel.x.label = "Order (multiples of the shaft speed)";
  panel.series[0].label = "envelope order spectrum";
  render::Series background;
  background.label = "background (running median)";
  background.x = panel.series[0].x;
  background.y = ToVector(s["background"]);
  background.color = render::Color{120, 120, 120, 255};
  background.line_width_px = 1.0;
  panel.series.push_back(std::move(background));
  panel.legend = true;
  const ResultView orders = tracking["orders"];
  for (const char* name : {"bpfo", "bpfi"}) {
    std::string label = name;
    std::transform(label.begin(), label.end(), label.begin(), ::toupper);
    panel.markers.push_back({.x = orders[name].Number(), .label = label, .color = std::nullopt});
  }
  fig.panels.push_back(std::move(panel));
  return fig;
}

std::string EnvelopeOrderSpectrumCsv(const ResultView& result) {
  const ResultView s = result["envelope_order_spectrum"];
  return WriteCsv({"order", "amplitude", "background"},
                  {s["orders"], s["amplitude"], s["background"]});
}

}  // namespace srblab::api::internal
