// POST /v1/sweeps (a job): one force-profile case over a list of values of one parameter, named
// by its JSON path in the base request (e.g. "defects[0].depth_mm", "speed_rpm",
// "bearing.clearance_um", "load_N.y"). The paper's figs. 8, 9, 13 and 14 are such sweeps.
#include <cmath>
#include <cstdio>
#include <regex>

#include "internal/convert.h"
#include "internal/figures.h"
#include "internal/force_profile_json.h"
#include "internal/routes.h"
#include "internal/schema.h"
#include "internal/spectra_json.h"
#include "srblab/api/units.h"
#include "srblab/engine/sweep.h"

namespace srblab::api::internal {

using nlohmann::json;

namespace {

const std::vector<std::string> kTrimmable = {"spectra"};

// Splits "defects[0].depth_mm" into JSON-pointer tokens {"defects", "0", "depth_mm"}.
std::vector<std::string> PathTokens(const std::string& path) {
  static const std::regex kToken(R"(([A-Za-z_][A-Za-z0-9_]*)|\[(\d{1,4})\])");
  static const std::regex kWhole(
      R"(^[A-Za-z_][A-Za-z0-9_]*(\[\d{1,4}\]|\.[A-Za-z_][A-Za-z0-9_]*)*$)");
  if (path.size() > 128 || !std::regex_match(path, kWhole)) {
    throw ApiError(400, "bad_path",
                   "vary.parameter: '" + path + "' is not a JSON path like defects[0].depth_mm",
                   "vary.parameter");
  }
  std::vector<std::string> tokens;
  for (auto it = std::sregex_iterator(path.begin(), path.end(), kToken);
       it != std::sregex_iterator(); ++it) {
    tokens.push_back((*it)[1].matched ? (*it)[1].str() : (*it)[2].str());
  }
  return tokens;
}

// The base with the value at the path replaced; the path must name an existing number.
json WithValue(const json& base, const std::vector<std::string>& tokens, const std::string& path,
               double value) {
  json out = base;
  json* node = &out;
  for (const auto& t : tokens) {
    const bool index = !t.empty() && std::isdigit(static_cast<unsigned char>(t[0]));
    if (index ? !(node->is_array() && std::stoul(t) < node->size())
              : !(node->is_object() && node->contains(t))) {
      throw ApiError(400, "bad_path",
                     "vary.parameter: '" + path + "' does not name a field of the base request",
                     "vary.parameter");
    }
    node = index ? &(*node)[std::stoul(t)] : &(*node)[t];
  }
  if (!node->is_number()) {
    throw ApiError(400, "bad_path", "vary.parameter: '" + path + "' is not a numeric field",
                   "vary.parameter");
  }
  *node = value;
  return out;
}

std::vector<json> CaseRequests(const json& request) {
  const std::string path = request["vary"]["parameter"];
  const auto tokens = PathTokens(path);
  std::vector<json> cases;
  const auto& values = request["vary"]["values"];
  for (std::size_t i = 0; i < values.size(); ++i) {
    const json raw = WithValue(request["base"], tokens, path, values[i].get<double>());
    try {
      cases.push_back(NormalizeRequest("force-profile", raw));
    } catch (const ApiError& e) {
      const std::string field = e.field().empty() ? "base" : "base." + e.field();
      throw ApiError(e.status(), e.code(), "vary.values[" + std::to_string(i) + "]: " + e.what(),
                     field);
    }
  }
  return cases;
}

std::string ValueLabel(const std::string& parameter, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%s = %g", parameter.c_str(), v);
  return buf;
}

json SweepsSchema() {
  json base = ForceProfileSchema();
  base["default"] = {{"defects", {{{"race", "outer"}}}}};
  base["description"] = "a force-profile request (default: the paper's outer race defect)";
  return {{"type", "object"},
          {"properties",
           {{"base", base},
            {"vary",
             {{"type", "object"},
              {"properties",
               {{"parameter",
                 {{"type", "string"},
                  {"maxLength", 128},
                  {"default", "defects[0].depth_mm"},
                  {"description", "JSON path of a numeric field of base"}}},
                {"values",
                 {{"type", "array"},
                  {"items", {{"type", "number"}}},
                  {"minItems", 1},
                  {"maxItems", Limits::kMaxSweepValues},
                  {"default", {0.05, 0.10, 0.15}}}}}},
              {"default", json::object()}}},
            {"include", IncludeFieldSchema(kTrimmable)}}}};
}

json CompleteSweeps(json j) {
  j["base"] = CompleteForceProfile(j["base"]);
  if (j["base"].contains("speed_profile") && j["vary"]["parameter"] == "speed_rpm") {
    throw ApiError(400, "conflicting_fields",
                   "vary.parameter: base.speed_profile replaces the constant speed, so varying "
                   "it changes nothing; vary a speed_profile field or drop the profile",
                   "vary.parameter");
  }
  CaseRequests(j);  // every value is validated before the job is queued
  return j;
}

json CaseToJson(const engine::SweepCaseResult& c, double value) {
  return {{"value", value},
          {"bpfo_amplitude_N", c.bpfo_amplitude},
          {"bpfi_amplitude_N", c.bpfi_amplitude},
          {"bpfi_minus_fr_amplitude_N", c.bpfi_lower_sideband_amplitude},
          {"bpfi_plus_fr_amplitude_N", c.bpfi_upper_sideband_amplitude},
          {"shaft_amplitude_N", c.shaft_amplitude},
          {"displacement_um", Vector3ToJson(c.displacement, units::kMetrePerMicrometre)},
          {"peaks", PeaksToJson(c.peaks, "amplitude_N")},
          {"warnings", c.warnings}};
}

json ComputeSweeps(const json& request, const JobControl& control) {
  const std::vector<json> cases = CaseRequests(request);
  std::vector<engine::ForceProfileSpec> specs;
  for (const auto& c : cases) specs.push_back(ForceProfileSpecFromJson(c));
  // The base's window and peak search, as each case's force-profile analysis would use them.
  const engine::ForceProfileAnalysisSpec base = ForceProfileAnalysisSpecFromJson(request["base"]);
  const engine::SweepOptions options{.window = base.window,
                                     .peaks = base.peaks,
                                     .keep_profiles = false,
                                     .parallel = control.parallel};
  const engine::SweepResult sweep = engine::RunSweep(specs, options, [&](double fraction) {
    if (control.progress) control.progress(fraction);
    return !(control.cancelled && control.cancelled());
  });
  if (sweep.cancelled) throw Cancelled();
  json table = json::array(), spectra = json::array();
  for (std::size_t i = 0; i < sweep.cases.size(); ++i) {
    const auto& c = sweep.cases[i];
    const double v = request["vary"]["values"][i].get<double>();
    table.push_back(CaseToJson(c, v));
    // Packed where the caller stores the result (JobControl::pack_arrays): 21 cases' spectra are
    // 420 000 numbers, whose JSON nodes cost a job more than a fifth of a parallel sweep's time
    // to build and free on one thread.
    spectra.push_back({{"value", v},
                       {"resolution_hz", c.spectrum.resolution_hz},
                       {"f_hz", Doubles(c.spectrum.frequency_hz, control.pack_arrays)},
                       {"y_N", Doubles(c.spectrum.amplitude, control.pack_arrays)}});
  }
  return json{{"parameter", request["vary"]["parameter"]},
              {"values", request["vary"]["values"]},
              {"bearing", cases.front()["bearing"]["name"]},
              {"frequencies", FrequenciesToJson(sweep.cases.front().frequencies)},
              {"cases", table},
              {"spectra", spectra}};
}

// --- Plots and tables -------------------------------------------------------------------------

render::Figure SpectraFigure(const ResultView& result) {
  render::Figure fig;
  const std::string parameter = result["parameter"].String();
  const ResultView frequencies = result["frequencies"], spectra = result["spectra"];
  fig.title = "Vertical force spectra over " + parameter;
  const ResultView first = spectra[0];
  const double fmax = DefaultSpectrumMax(frequencies, first["f_hz"]);
  const json no_peaks = json::array();
  render::Panel panel = SpectrumPanel("", first["f_hz"], first["y_N"], "Amplitude of F_y (N)",
                                      frequencies, ResultView(no_peaks), "N", fmax);
  panel.series.clear();
  for (const ResultView& s : spectra.Elements()) {
    render::Series series;
    series.label = ValueLabel(parameter, s["value"].Number());
    const std::vector<double> f = ToVector(s["f_hz"]), y = ToVector(s["y_N"]);
    for (std::size_t k = 0; k < f.size() && k < y.size() && f[k] <= fmax; ++k) {
      series.x.push_back(f[k]);
      series.y.push_back(y[k]);
    }
    series.line_width_px = 1.5;
    panel.series.push_back(std::move(series));
  }
  panel.legend = true;
  fig.panels.push_back(std::move(panel));
  return fig;
}

// The peak-table columns of the trend plot and the CSV: result key, legend label.
constexpr std::pair<const char*, const char*> kTrendColumns[] = {
    {"bpfo_amplitude_N", "BPFO"},
    {"bpfi_amplitude_N", "BPFI"},
    {"bpfi_minus_fr_amplitude_N", "BPFI-fR"},
    {"bpfi_plus_fr_amplitude_N", "BPFI+fR"},
    {"shaft_amplitude_N", "fR"}};

render::Figure TrendFigure(const ResultView& result) {
  render::Figure fig;
  const std::string parameter = result["parameter"].String();
  fig.title = "Fault-frequency amplitudes over " + parameter;
  render::Panel panel;
  panel.x.label = parameter;
  panel.y.label = "Amplitude of F_y (N)";
  for (const auto& [key, label] : kTrendColumns) {
    render::Series s;
    s.label = label;
    for (const ResultView& c : result["cases"].Elements()) {
      s.x.push_back(c["value"].Number());
      s.y.push_back(c[key].Number());
    }
    render::Series dots = s;
    dots.label.clear();
    dots.kind = render::SeriesKind::kScatter;
    dots.color = render::Palette()[panel.series.size() / 2 % render::Palette().size()];
    s.color = dots.color;
    panel.series.push_back(std::move(s));
    panel.series.push_back(std::move(dots));
  }
  fig.panels.push_back(std::move(panel));
  return fig;
}

std::string TableCsv(const ResultView& result) {
  std::vector<std::string> names = {"value"};
  for (const auto& [key, label] : kTrendColumns) names.push_back(key);
  std::vector<json> columns(names.size(), json::array());
  for (const ResultView& c : result["cases"].Elements()) {
    for (std::size_t k = 0; k < names.size(); ++k) columns[k].push_back(c[names[k]].json());
  }
  std::vector<ResultView> views;
  for (std::size_t k = 0; k < names.size(); ++k) {
    views.emplace_back(columns[k], "cases[]." + names[k]);
  }
  return WriteCsv(names, views);
}

}  // namespace

RouteImpl MakeSweepsRoute() {
  RouteImpl r;
  r.info.name = "sweeps";
  r.info.path = "/v1/sweeps";
  r.info.kind = RouteKind::kJob;
  r.info.summary =
      "A force-profile case over a list of values of one parameter: spectra and a peak table";
  r.info.main_plot = "spectra";
  r.info.request_schema = SweepsSchema();
  r.info.example_request = {
      {"base", {{"defects", {{{"race", "outer"}, {"semi_axis_a_mm", 10}, {"semi_axis_b_mm", 5}}}}}},
      {"vary", {{"parameter", "defects[0].depth_mm"}, {"values", {0.05, 0.10, 0.15}}}}};
  r.trimmable = kTrimmable;
  r.complete = CompleteSweeps;
  r.compute = ComputeSweeps;
  r.plots = {{"spectra", SpectraFigure}, {"trend", TrendFigure}};
  r.tables = {{"table", TableCsv}};
  return r;
}

}  // namespace srblab::api::internal
