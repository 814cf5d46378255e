#include "internal/signal_source.h"

#include <algorithm>
#include <cctype>
#include <regex>
#include <string>

#include "internal/result_view.h"
#include "internal/speed_profile_json.h"
#include "srblab/api/units.h"

namespace srblab::api::internal {

using nlohmann::json;

namespace {

constexpr std::size_t kMaxChannelLength = 64;
constexpr std::size_t kMinRunIdLength = 8, kMaxRunIdLength = 128;

const char* const kSourceRoutes = "force-profile, transient, signal or diagnose";

// One channel of a stored run: where its samples are and what they are.
struct SourceChannel {
  ResultView values;
  double sample_rate_hz;
  std::string unit;
  json bearing;  // the bearing the signal was simulated (or recorded) on
  json speeds;   // {speed_rpm[, outer_speed_rpm][, speed_profile]}
};

[[noreturn]] void UnknownChannel(const std::string& route, const std::string& channel,
                                 const std::string& offered) {
  throw ApiError(400, "unknown_channel",
                 "source.channel: a " + route + " run has no channel '" + channel +
                     "' (channels: " + offered + ")",
                 "source.channel");
}

json SpeedsOf(const ResultView& request) {
  json speeds = {{"speed_rpm", request["speed_rpm"].Number()}};
  if (request.Contains("outer_speed_rpm")) {
    speeds["outer_speed_rpm"] = request["outer_speed_rpm"].Number();
  }
  return speeds;
}

// The run's speed profile seen from its record's first sample at `start` (s) on the run's clock:
// a table from there on (the profile is linear between points, so this is exact).
json ProfileFrom(const json& request, double start) {
  const std::optional<engine::SpeedProfile> profile = SpeedProfileFromJson(request);
  json points = json::array();
  points.push_back({{"time_s", 0.0}, {"rpm", units::RadSToRpm(profile->SpeedAt(start))}});
  for (const engine::SpeedPoint& p : profile->points()) {
    if (p.time > start) {
      points.push_back({{"time_s", p.time - start}, {"rpm", units::RadSToRpm(p.speed)}});
    }
  }
  return {{"points", points}};
}

SourceChannel ForceProfileChannel(const StoredRun& run, const std::string& channel) {
  static const std::regex kChannel(R"(force\.([xyz]))");
  std::smatch m;
  if (!std::regex_match(channel, m, kChannel)) {
    UnknownChannel(run.route, channel, "force.x, force.y, force.z");
  }
  const ResultView request(run.request, "request"), result(run.result, "result");
  json speeds = SpeedsOf(request);
  if (run.request.contains("speed_profile")) speeds["speed_profile"] = ProfileFrom(run.request, 0);
  return {result["force"][m[1].str() + "_N"], request["sample_rate_hz"].Number(), "N",
          request["bearing"].json(), speeds};
}

SourceChannel TransientChannel(const StoredRun& run, const std::string& channel) {
  struct Quantity {
    const char* name;
    const char* key_unit;  // the result's field suffix
    const char* unit;      // signal_unit
  };
  static constexpr Quantity kQuantities[] = {{"displacement", "um", "um"},
                                             {"velocity", "mm_per_s", "mm/s"},
                                             {"acceleration", "m_per_s2", "m/s^2"},
                                             {"force", "N", "N"}};
  static const std::regex kChannel(R"(bearings\[([01])\]\.([a-z]+)\.([xyz]))");
  std::smatch m;
  const Quantity* quantity = nullptr;
  if (std::regex_match(channel, m, kChannel)) {
    for (const Quantity& q : kQuantities) {
      if (m[2].str() == q.name) quantity = &q;
    }
  }
  if (quantity == nullptr) {
    UnknownChannel(run.route, channel,
                   "bearings[0] or bearings[1], then .displacement, .velocity, .acceleration or "
                   ".force, then .x, .y or .z, e.g. bearings[0].acceleration.y");
  }
  const std::size_t k = m[1].str() == "1" ? 1 : 0;
  const ResultView request(run.request, "request"), result(run.result, "result");
  return {result["signals"]["bearings"][k][quantity->name][m[3].str() + "_" + quantity->key_unit],
          result["sample_rate_hz"].Number(), quantity->unit,
          request["bearings"][k]["bearing"].json(),
          run.request.contains("speed_profile")
              ? json{{"speed_rpm", request["speed_rpm"].Number()},
                     {"speed_profile", ProfileFrom(run.request, request["run_in_s"].Number())}}
              : json{{"speed_rpm", request["speed_rpm"].Number()}}};
}

SourceChannel DiagnoseChannel(const StoredRun& run, const std::string& channel) {
  if (channel != "signal") UnknownChannel(run.route, channel, "signal");
  const ResultView request(run.request, "request"), result(run.result, "result");
  json speeds = SpeedsOf(request);
  if (run.request.contains("speed_profile")) speeds["speed_profile"] = run.request["speed_profile"];
  return {result["signal"]["value"], request["sample_rate_hz"].Number(),
          request["signal_unit"].String(), request["bearing"].json(), speeds};
}

// A signal run's sensor record; its bearing and speeds are those of its inline force profile or
// of the signal it was given. An inline run-up passes its speed profile on, as a force-profile
// run does: the record starts with the profile.
SourceChannel SensorChannel(const StoredRun& run, const std::string& channel) {
  if (channel != "acceleration") UnknownChannel(run.route, channel, "acceleration");
  const ResultView request(run.request, "request"), result(run.result, "result");
  const ResultView input = request.Contains("force_profile") ? request["force_profile"] : request;
  json speeds = SpeedsOf(input);
  if (input.json().contains("speed_profile")) {
    speeds["speed_profile"] = ProfileFrom(input.json(), 0);
  }
  return {result["signal"]["acceleration_m_per_s2"], result["sample_rate_hz"].Number(), "m/s^2",
          input["bearing"].json(), speeds};
}

std::string DefaultChannel(const std::string& route) {
  if (route == "force-profile") return "force.y";
  if (route == "transient") return "bearings[0].acceleration.y";
  if (route == "signal") return "acceleration";
  return "signal";
}

// A stored run whose result cannot be read (a 409 of the result's reader), as the source's error.
ApiError Unreadable(const std::string& run_id, const ApiError& e) {
  return ApiError(409, e.code(),
                  "source: the stored run " + run_id + " cannot be read (" + e.what() +
                      "); send its request again",
                  "source.run_id");
}

SourceChannel ChannelOf(const StoredRun& run, const std::string& run_id,
                        const std::string& channel) {
  try {
    if (run.route == "force-profile") return ForceProfileChannel(run, channel);
    if (run.route == "transient") return TransientChannel(run, channel);
    if (run.route == "diagnose") return DiagnoseChannel(run, channel);
    if (run.route == "signal") return SensorChannel(run, channel);
  } catch (const ApiError& e) {
    if (e.status() != 409) throw;
    throw Unreadable(run_id, e);
  }
  throw ApiError(422, "unusable_source",
                 "source.run_id: run " + run_id + " comes from the " + run.route +
                     " route, which has no signal to diagnose; a source is a " + kSourceRoutes +
                     " run",
                 "source.run_id");
}

// The source's run id, lowercased. @throws ApiError 400 for anything but 8 to 128 hex digits.
std::string RunIdOf(const json& source) {
  if (!source.is_object()) {
    throw ApiError(400, "wrong_type",
                   "source: expected an object {\"run_id\": \"...\", \"channel\": \"...\"}",
                   "source");
  }
  if (!source.contains("run_id")) {
    throw ApiError(400, "missing_field", "source.run_id: is required", "source.run_id");
  }
  const json& id = source["run_id"];
  std::string text = id.is_string() ? id.get<std::string>() : "";
  const bool hex = !text.empty() && std::all_of(text.begin(), text.end(), [](unsigned char c) {
    return std::isxdigit(c) != 0;
  });
  if (!hex || text.size() < kMinRunIdLength || text.size() > kMaxRunIdLength) {
    throw ApiError(
        400, "invalid_run_id",
        "source.run_id: a run id is 8 to 128 hexadecimal digits, got " + id.dump().substr(0, 140),
        "source.run_id");
  }
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

StoredRun LookUp(const RunLookup& runs, const std::string& run_id) {
  if (!runs) {
    throw ApiError(400, "no_run_store",
                   "source: there is no run store here (srblab run); diagnose a stored run "
                   "through the server, or send its signal",
                   "source");
  }
  try {
    return runs(run_id);
  } catch (const ApiError& e) {
    throw ApiError(e.status(), e.code(), std::string("source.run_id: ") + e.what(),
                   "source.run_id");
  }
}

}  // namespace

json SignalSourceSchema() {
  return {{"type", "object"},
          {"required", {"run_id"}},
          {"description",
           "diagnose a stored run's signal instead of sending one: a force-profile run "
           "(channels force.x, force.y, force.z), a transient run "
           "(bearings[k].displacement|velocity|acceleration|force.x|y|z), a signal run "
           "(acceleration) or a diagnose run (signal); it gives sample_rate_hz, signal_unit, and "
           "the bearing and speeds the "
           "request leaves out"},
          {"properties",
           {{"run_id",
             {{"type", "string"},
              {"maxLength", kMaxRunIdLength},
              {"description", "id of a done run (8 to 128 hex digits)"}}},
            {"channel",
             {{"type", "string"},
              {"maxLength", kMaxChannelLength},
              {"description",
               "default force.y, bearings[0].acceleration.y or signal, by the run's route"}}}}}};
}

std::optional<json> ResolveSignalSource(const json& body, const RunLookup& runs) {
  if (!body.is_object() || !body.contains("source")) return std::nullopt;
  const json& source = body["source"];
  const std::string run_id = RunIdOf(source);
  if (source.contains("channel") &&
      !(source["channel"].is_string() &&
        source["channel"].get<std::string>().size() <= kMaxChannelLength)) {
    throw ApiError(400, "wrong_type",
                   "source.channel: expected a channel name of at most 64 characters",
                   "source.channel");
  }
  if (body.contains("signal")) {
    throw ApiError(400, "conflicting_fields",
                   "give either signal or source (a stored run's signal), not both", "source");
  }
  const StoredRun run = LookUp(runs, run_id);
  const std::string channel =
      source.contains("channel") ? source["channel"].get<std::string>() : DefaultChannel(run.route);
  const SourceChannel c = ChannelOf(run, run_id, channel);
  json out = body;
  if (out.contains("sample_rate_hz") &&
      !(out["sample_rate_hz"].is_number() &&
        out["sample_rate_hz"].get<double>() == c.sample_rate_hz)) {
    throw ApiError(400, "conflicting_fields",
                   "sample_rate_hz: the source run's signal is sampled at " +
                       std::to_string(c.sample_rate_hz) + " Hz; leave sample_rate_hz out",
                   "sample_rate_hz");
  }
  try {
    out["signal"] = c.values.Array();
  } catch (const ApiError& e) {
    throw Unreadable(run_id, e);
  }
  out["sample_rate_hz"] = c.sample_rate_hz;
  if (!out.contains("signal_unit")) out["signal_unit"] = c.unit;
  if (!out.contains("bearing")) out["bearing"] = c.bearing;
  for (auto it = c.speeds.begin(); it != c.speeds.end(); ++it) {
    // A tachometer the request sends tracks the orders instead of the run's profile.
    if (it.key() == "speed_profile" && out.contains("tachometer")) continue;
    if (!out.contains(it.key())) out[it.key()] = it.value();
  }
  out["source"] = {{"run_id", run_id}, {"channel", channel}};
  return out;
}

}  // namespace srblab::api::internal
