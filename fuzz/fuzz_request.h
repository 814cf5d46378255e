// The libFuzzer target's body (fuzz/request_fuzzer.cc), shared with the regression test that
// replays saved findings (tests/api/fuzz_regression_test.cc). It covers what a client controls:
// the request body of every compute route, in each media type a route takes.
//
// The first byte says what the rest is:
//   0x00-0x7f  a JSON body for route data[0] % (number of routes) (the original seed format);
//   0x80-0x82  a diagnose body sent as text/csv, audio/wav or audio/flac: the second byte is the
//              audio channel asked for (query parameter `channel`), the rest the body's bytes.
// Each input goes through body parsing (JSON, or api::SignalRequestFromBody), NormalizeRequest
// (the single validation layer) with a stand-in run store for `source` fields and, when
// accepted, a bounded engine call (the record shortened so one input runs in milliseconds). Any
// crash, sanitizer report, or exception other than ApiError/Cancelled is a finding.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>

#include "srblab/api/service.h"

namespace srblab::fuzz::internal {

using nlohmann::json;

// Keep each engine call to a few thousand samples: the fuzzer looks for crashes, not physics.
constexpr double kMaxFuzzSamples = 2000;
constexpr uint8_t kFirstSignalMode = 0x80;

inline void Bound(const std::string& route, json& n) {
  auto shorten = [](json& r) {
    if (r.contains("duration_s") && r.contains("sample_rate_hz")) {
      const double fs = r["sample_rate_hz"].get<double>();
      r["duration_s"] = std::min(r["duration_s"].get<double>(), kMaxFuzzSamples / fs);
      if (r["duration_s"].get<double>() * fs < 16) r["duration_s"] = 16 / fs;
    }
  };
  if (route == "force-profile") shorten(n);
  if (route == "sweeps") {
    shorten(n["base"]);
    if (n["vary"]["values"].size() > 2)
      n["vary"]["values"] = {n["vary"]["values"][0], n["vary"]["values"][1]};
  }
  if (route == "transient") {
    n["duration_s"] = 0.005;
    n["run_in_s"] = 0.0;
    n["sample_rate_hz"] = 4000;
    n["wall_time_limit_s"] = 1.0;
  }
  if (route == "diagnose" && n["signal"].size() > kMaxFuzzSamples) {
    json& signal = n["signal"];
    signal.erase(signal.begin() + static_cast<std::ptrdiff_t>(kMaxFuzzSamples), signal.end());
  }
}

// A done run of the stand-in store, computed once.
inline srblab::api::StoredRun StandInRun(const std::string& route, const json& body) {
  const json request = srblab::api::NormalizeRequest(route, body);
  return {route, request, srblab::api::Compute(route, request)};
}

// The stand-in run store of `source` fields, by the id's first digit: 0-3 a short force
// profile, 4-5 a diagnose run, 6-7 a short transient, 8-9 a run not done yet, else no run.
inline srblab::api::StoredRun LookUpStandInRun(const std::string& id) {
  static const srblab::api::StoredRun force_profile =
      StandInRun("force-profile", {{"duration_s", 0.05}, {"defects", {{{"race", "outer"}}}}});
  static const srblab::api::StoredRun diagnose = StandInRun(
      "diagnose", {{"signal", force_profile.result["force"]["y_N"]}, {"sample_rate_hz", 20000}});
  static const srblab::api::StoredRun transient =
      StandInRun("transient", {{"duration_s", 0.02}, {"run_in_s", 0.0}, {"sample_rate_hz", 20000}});
  const char first = id.empty() ? 'f' : id[0];
  if (first >= '0' && first <= '3') return force_profile;
  if (first >= '4' && first <= '5') return diagnose;
  if (first >= '6' && first <= '7') return transient;
  if (first >= '8' && first <= '9') {
    throw srblab::api::ApiError(409, "run_not_done", "run " + id + " is running", "id");
  }
  throw srblab::api::ApiError(404, "unknown_run", "no run " + id, "id");
}

// The route and the JSON request of one input; false when the input is no request at all.
inline bool ParseInput(const uint8_t* data, size_t size, std::string* route, json* body) {
  using srblab::api::MediaType;
  const auto& routes = srblab::api::ComputeRoutes();
  if (data[0] < kFirstSignalMode) {
    *route = routes[data[0] % routes.size()].name;
    const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
    *body = json::parse(text, nullptr, /*allow_exceptions=*/false);
    return !body->is_discarded();
  }
  constexpr MediaType kTypes[] = {MediaType::kCsv, MediaType::kWav, MediaType::kFlac};
  const std::size_t mode = data[0] - kFirstSignalMode;
  if (mode >= std::size(kTypes) || size < 2) return false;
  *route = "diagnose";
  const std::string bytes(reinterpret_cast<const char*>(data + 2), size - 2);
  const json fields = kTypes[mode] == MediaType::kCsv ? json::object() : json{{"channel", data[1]}};
  *body = srblab::api::SignalRequestFromBody(kTypes[mode], bytes, fields);
  return true;
}

}  // namespace srblab::fuzz::internal

namespace srblab::fuzz {

// One fuzz input (see the top of this file). Returns 0; anything else escaping is a finding.
inline int FuzzRequest(const uint8_t* data, size_t size) {
  using nlohmann::json;
  if (size < 1) return 0;
  try {
    std::string route;
    json parsed;
    if (!internal::ParseInput(data, size, &route, &parsed)) return 0;
    json normalized = srblab::api::NormalizeRequest(route, parsed, internal::LookUpStandInRun);
    srblab::api::RunId(route, normalized);
    internal::Bound(route, normalized);
    const json result = srblab::api::Compute(route, normalized);
    for (const auto& name : srblab::api::DataNames(route, result))
      srblab::api::BuildCsv(route, result, name);
    for (const auto& name : srblab::api::PlotNames(route, result))
      srblab::api::BuildPlot(route, result, name);
  } catch (const srblab::api::ApiError&) {
  } catch (const srblab::api::Cancelled&) {
  }
  return 0;
}

}  // namespace srblab::fuzz
