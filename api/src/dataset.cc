#include "internal/dataset.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "internal/convert.h"
#include "internal/routes.h"
#include "internal/schema.h"
#include "internal/sensor_json.h"

namespace srblab::api::internal {

using nlohmann::json;

namespace {

// Bounds (docs/SIGNALS.md, "Labelled datasets"): one server's job makes up to 100 000 signals;
// their archive is bounded before any work starts, from the sample count of each file.
constexpr double kMaxSignals = 100000;
// The signals of a random draw that names no count (the schema's default before count was refused
// with a grid, so that a random request without one keeps its run id).
constexpr int kDefaultRandomCount = 16;
constexpr double kMaxArchiveBytes = 8.0 * (1ull << 30);  // 8 GiB
constexpr std::size_t kMaxAxisValues = 64;
// Upper bounds of one file's bytes: a libsndfile float WAV is 4 bytes a sample plus a header
// under 1 KiB; a CSV row "t,value" is at most 2 × 24 characters (to_chars of a double) + 2.
constexpr double kWavHeaderBound = 1024, kWavBytesPerSample = 4, kCsvBytesPerSample = 50;
constexpr double kTarOverhead = 512 + 511;  // header and padding of one entry
constexpr double kManifestBytesPerRow = 512;

// The axes in manifest order: name, default values, bounds, what it is.
struct Axis {
  const char* name;
  double default_value;
  double min, max;
  const char* description;
};
constexpr Axis kAxes[] = {
    {"position_deg", 270, -360, 360, "defect position at t = 0 in degrees (docs/MODEL.md §5)"},
    {"length_mm", 2, 0.01, 50, "spall length along the rolling direction in mm (rectangular)"},
    {"depth_mm", 0.05, 0.001, 1, "spall depth in mm"},
    {"speed_rpm", 750, 1, 1e5, "shaft speed in rpm"},
    {"load_N", 10000, 1, kMaxLoadN, "vertical (downward) load on the inner ring in N"},
    {"slip", 0, -0.2, 0.2, "mean cage slip, a fraction of the kinematic cage speed"},
    {"snr_db", 10, -40, 200, "sensor SNR in dB"},
    {"resonance_hz", 3000, 1, Limits::kMaxSampleRateHz / 2, "housing mode in Hz"}};

const char* const kFaults[] = {"none", "outer", "inner", "roller"};
const char* LabelOf(const std::string& fault) {
  if (fault == "outer") return "outer_race";
  if (fault == "inner") return "inner_race";
  if (fault == "roller") return "rolling_element";
  return "healthy";
}

json AxisSchema(const Axis& a) {
  const json value = {{"type", "number"}, {"minimum", a.min}, {"maximum", a.max}};
  return {{"oneOf",
           json::array({{{"type", "array"},
                         {"items", value},
                         {"minItems", 1},
                         {"maxItems", kMaxAxisValues},
                         {"description", "values: a grid's points, or a random draw's choices"}},
                        {{"type", "object"},
                         {"required", {"min", "max"}},
                         {"properties", {{"min", value}, {"max", value}}},
                         {"description", "a random draw's uniform range"}}})},
          {"default", json::array({a.default_value})},
          {"description", a.description}};
}

// SplitMix64 (Steele, Lea and Flood 2014): decorrelated 64-bit seeds from the dataset's seed and
// a signal's index, so each signal's draw and noise depend on nothing else.
std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

double Uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0);
}

double SamplesPerSignal(const json& r) {
  return std::round(r["duration_s"].get<double>() * r["sample_rate_hz"].get<double>());
}

double BytesPerFile(const json& r) {
  const double n = SamplesPerSignal(r);
  return r["format"] == "wav" ? kWavHeaderBound + kWavBytesPerSample * n : kCsvBytesPerSample * n;
}

std::string FileName(const json& request, int index) {
  char name[32];
  std::snprintf(name, sizeof name, "signals/%06d.%s", index,
                request["format"].get<std::string>().c_str());
  return name;
}

std::string SignalFile(const json& request, const DatasetItem& item) {
  const SimulatedSensor s = SimulateSensor(DatasetSignalRequest(request, item));
  const std::vector<double>& y = s.sensor.output;
  if (request["format"] == "wav") {
    return WriteWavSignal(y, s.sample_rate, WavEncoding::kFloat,
                          "srblab dataset signal, unit m/s^2, label " + item.label);
  }
  json t = json::array(), v(y);
  for (std::size_t i = 0; i < y.size(); ++i) t.push_back(static_cast<double>(i) / s.sample_rate);
  return WriteCsv({"t_s", "acceleration_m_per_s2"},
                  {ResultView(t, "t_s"), ResultView(v, "acceleration_m_per_s2")});
}

}  // namespace

json DatasetSchema() {
  json axes = {{"fault",
                {{"type", "array"},
                 {"items", {{"type", "string"}, {"enum", kFaults}}},
                 {"minItems", 1},
                 {"maxItems", 4},
                 {"default", {"none", "outer", "inner", "roller"}},
                 {"description", "fault types: none, outer or inner race, roller"}}}};
  for (const Axis& a : kAxes) axes[a.name] = AxisSchema(a);
  return {{"type", "object"},
          {"properties",
           {{"draw",
             {{"type", "string"},
              {"enum", {"grid", "random"}},
              {"default", "grid"},
              {"description", "every combination of the axes' values, or count random draws"}}},
            // No schema default: a count has no effect on a grid, and one given with it is
            // refused (CompleteDataset); a random draw without one takes kDefaultRandomCount.
            {"count",
             {{"type", "integer"},
              {"minimum", 1},
              {"maximum", kMaxSignals},
              {"description", "signals of a random draw (default 16); only with draw: random"}}},
            {"seed",
             {{"type", "integer"},
              {"minimum", 0},
              {"maximum", 4294967295.0},
              {"default", 0},
              {"description", "seed of the draw and of every signal's noise and slip"}}},
            {"bearing", BearingFieldSchema()},
            {"duration_s", Range(NumberField(1, "length of each signal in s"), 0, 60, true)},
            {"sample_rate_hz",
             Range(NumberField(20000, "sample rate in Hz"), 0, Limits::kMaxSampleRateHz, true)},
            {"format",
             {{"type", "string"},
              {"enum", {"wav", "csv"}},
              {"default", "wav"},
              {"description", "file of each signal: float WAV in m/s^2, or CSV t_s,acceleration"}}},
            {"axes", {{"type", "object"}, {"properties", axes}, {"default", json::object()}}}}}};
}

int DatasetCount(const json& request) {
  if (request["draw"] == "random") return request["count"].get<int>();
  double n = static_cast<double>(request["axes"]["fault"].size());
  for (const Axis& a : kAxes) n *= static_cast<double>(request["axes"][a.name].size());
  return static_cast<int>(std::min(n, kMaxSignals + 1));
}

json CompleteDataset(json request) {
  const bool grid = request["draw"] == "grid";
  if (grid && request.contains("count")) {
    throw ApiError(400, "conflicting_fields",
                   "count: a grid draws every combination of the axes' values, so count has no "
                   "effect with draw: grid; drop count, or set draw: random",
                   "count")
        .With("fields", json::array({"count", "draw"}));
  }
  if (!grid && !request.contains("count")) request["count"] = kDefaultRandomCount;
  request["bearing"] = CompleteBearing(request["bearing"], "bearing");
  for (const Axis& a : kAxes) {
    const json& axis = request["axes"][a.name];
    const std::string field = std::string("axes.") + a.name;
    if (axis.is_object() && grid) {
      throw ApiError(400, "wrong_type", field + ": a grid takes a list of values, not a range",
                     field);
    }
    if (axis.is_object() && !(axis["min"].get<double>() <= axis["max"].get<double>())) {
      throw ApiError(400, "out_of_range", field + ": min must not exceed max", field);
    }
  }
  const double count = grid ? DatasetCount(request) : request["count"].get<double>();
  if (count > kMaxSignals) {
    throw ApiError(400, "too_many_signals",
                   "axes: the grid has more than " + std::to_string(int(kMaxSignals)) +
                       " points (at most " + std::to_string(int(kMaxSignals)) + " signals)",
                   "axes");
  }
  const double bytes =
      count * (BytesPerFile(request) + kTarOverhead + kManifestBytesPerRow) + kTarOverhead;
  if (SamplesPerSignal(request) > Limits::kMaxSamples || bytes > kMaxArchiveBytes) {
    throw ApiError(400, "dataset_too_large",
                   "the archive of " + std::to_string(static_cast<long long>(count)) +
                       " signals of " + std::to_string(SamplesPerSignal(request)) +
                       " samples would take up to " + std::to_string(bytes / (1 << 20)) +
                       " MiB, over the limit of " + std::to_string(kMaxArchiveBytes / (1 << 20)) +
                       " MiB (and 4e6 samples a signal): fewer signals, a shorter duration or a "
                       "lower sample rate",
                   "count");
  }
  return request;
}

DatasetItem DatasetDrawAt(const json& request, int index) {
  const json& axes = request["axes"];
  const std::uint64_t seed = SplitMix64(request["seed"].get<std::uint64_t>() * 0x100000000ull +
                                        static_cast<std::uint64_t>(index));
  std::mt19937_64 rng(seed);
  DatasetItem item;
  json& p = item.parameters;
  const bool grid = request["draw"] == "grid";
  std::uint64_t rest = static_cast<std::uint64_t>(index);
  // Grid: mixed-radix digits of the index, the last axis fastest.
  std::vector<std::size_t> digits(std::size(kAxes) + 1, 0);
  if (grid) {
    for (std::size_t k = std::size(kAxes); k > 0; --k) {
      const std::size_t n = axes[kAxes[k - 1].name].size();
      digits[k] = rest % n;
      rest /= n;
    }
    digits[0] = rest % axes["fault"].size();
  }
  auto pick = [&](const json& axis, std::size_t digit) -> json {
    if (grid) return axis[digit];
    if (axis.is_object()) {
      const double lo = axis["min"], hi = axis["max"];
      return lo + (hi - lo) * Uniform01(rng);
    }
    return axis[std::min(axis.size() - 1, static_cast<std::size_t>(Uniform01(rng) * axis.size()))];
  };
  const std::string fault = pick(axes["fault"], digits[0]);
  p["fault"] = fault;
  for (std::size_t k = 0; k < std::size(kAxes); ++k)
    p[kAxes[k].name] = pick(axes[kAxes[k].name], digits[k + 1]);
  item.label = LabelOf(fault);
  const std::uint64_t noise_seed = SplitMix64(seed) >> 11;  // within 2^53, JSON-exact
  p["noise_seed"] = noise_seed;
  return item;
}

json DatasetSignalRequest(const json& request, const DatasetItem& item) {
  const json& p = item.parameters;
  const std::string fault = p["fault"];
  const std::uint64_t noise_seed = p["noise_seed"];
  json profile = {{"bearing", request["bearing"]},
                  {"speed_rpm", p["speed_rpm"]},
                  {"duration_s", request["duration_s"]},
                  {"sample_rate_hz", request["sample_rate_hz"]},
                  {"load_N", {{"y", -p["load_N"].get<double>()}}},
                  {"include", json::array()},
                  {"defects", json::array()}};
  if (fault != "none") {
    profile["defects"].push_back({{"race", fault},
                                  {"shape", "rectangular"},
                                  {"length_mm", p["length_mm"]},
                                  {"depth_mm", p["depth_mm"]},
                                  {"position_deg", p["position_deg"]}});
  }
  if (p["slip"].get<double>() != 0) {
    profile["cage_slip"] = {{"mean", p["slip"]}, {"spread", 0}, {"seed", noise_seed & 0xFFFFFFFF}};
  }
  return NormalizeRequest("signal", {{"force_profile", profile},
                                     {"modes", {{{"frequency_hz", p["resonance_hz"]}}}},
                                     {"snr_db", p["snr_db"]},
                                     {"seed", noise_seed},
                                     {"include", json::array()}});
}

int DatasetPartCount(const json& request) {
  return (DatasetCount(request) + kSignalsPerPart - 1) / kSignalsPerPart + 1;
}

std::string BuildDatasetPart(const json& request, int part, const JobControl& control) {
  const int count = DatasetCount(request), parts = DatasetPartCount(request);
  if (part < 0 || part >= parts) {
    throw ApiError(404, "unknown_part", "the dataset has parts 0 to " + std::to_string(parts - 1),
                   "part");
  }
  if (part == parts - 1) return TarEntry("manifest.csv", DatasetManifestCsv(request)) + TarEnd();
  // The part's signals are independent (each its own seeded draw): they are simulated on the
  // caller's workers (JobControl::parallel) and joined in file order, so the part's bytes do not
  // depend on how many threads made them.
  const int first = part * kSignalsPerPart;
  const int size = std::min(count, first + kSignalsPerPart) - first;
  std::vector<std::string> entries(size);
  const auto build = [&](std::size_t k) {
    if (control.cancelled && control.cancelled()) throw Cancelled();
    const int i = first + static_cast<int>(k);
    entries[k] = TarEntry(FileName(request, i), SignalFile(request, DatasetDrawAt(request, i)));
  };
  if (control.parallel) {
    control.parallel(static_cast<std::size_t>(size), build);
  } else {
    for (int k = 0; k < size; ++k) build(static_cast<std::size_t>(k));
  }
  std::string out;
  for (std::string& entry : entries) {
    out += entry;
    std::string().swap(entry);
  }
  return out;
}

std::string DatasetManifestCsv(const json& request) {
  std::vector<std::string> names = {"file", "label", "fault"};
  for (const Axis& a : kAxes) names.push_back(a.name);
  names.push_back("noise_seed");
  std::vector<json> columns(names.size(), json::array());
  for (int i = 0; i < DatasetCount(request); ++i) {
    const DatasetItem item = DatasetDrawAt(request, i);
    columns[0].push_back(FileName(request, i));
    columns[1].push_back(item.label);
    for (std::size_t c = 2; c < names.size(); ++c) {
      columns[c].push_back(
          names[c] == "noise_seed"
              ? json(static_cast<double>(item.parameters["noise_seed"].get<std::uint64_t>()))
              : item.parameters[names[c]]);
    }
  }
  std::vector<ResultView> views;
  for (std::size_t c = 0; c < names.size(); ++c) views.emplace_back(columns[c], names[c]);
  return WriteCsv(names, views);
}

std::string TarEntry(const std::string& name, const std::string& data) {
  if (name.size() >= 100) throw std::invalid_argument("tar entry name over 99 bytes: " + name);
  char h[512];
  std::memset(h, 0, sizeof h);
  std::memcpy(h, name.data(), name.size());
  std::snprintf(h + 100, 8, "%07o", 0644);
  std::snprintf(h + 108, 8, "%07o", 0);
  std::snprintf(h + 116, 8, "%07o", 0);
  std::snprintf(h + 124, 12, "%011llo", static_cast<unsigned long long>(data.size()));
  std::snprintf(h + 136, 12, "%011o", 0);  // mtime 0: the archive depends on the request only
  h[156] = '0';                            // a regular file
  std::memcpy(h + 257, "ustar", 6);        // POSIX ustar magic, version "00"
  std::memcpy(h + 263, "00", 2);
  std::memset(h + 148, ' ', 8);  // the checksum sums the header with its own field as spaces
  unsigned sum = 0;
  for (unsigned char c : h) sum += c;
  std::snprintf(h + 148, 8, "%06o", sum);
  h[155] = ' ';
  std::string out(h, sizeof h);
  out += data;
  out.append((512 - data.size() % 512) % 512, '\0');
  return out;
}

std::string TarEnd() { return std::string(1024, '\0'); }

}  // namespace srblab::api::internal
