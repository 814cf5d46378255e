#include "internal/diagnosis_json.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <string>
#include <vector>

#include "internal/figures.h"
#include "internal/routes.h"
#include "srblab/api/units.h"
#include "srblab/engine/fault_families.h"

namespace srblab::api::internal {

using nlohmann::json;

namespace {

json LineToJson(const engine::FamilyLine& l, bool sideband) {
  json j = {{"order", l.order},
            {"f_hz", l.frequency_hz},
            {"amplitude", l.amplitude},
            {"background", l.background},
            {"above_background_dB", l.above_background_db},
            {"false_alarm", l.false_alarm}};
  if (sideband) j["sideband"] = l.sideband;
  return j;
}

json FamilyToJson(const engine::FaultFamily& f) {
  json harmonics = json::array(), sidebands = json::array();
  for (const engine::FamilyLine& l : f.harmonics) harmonics.push_back(LineToJson(l, false));
  for (const engine::FamilyLine& l : f.sidebands) sidebands.push_back(LineToJson(l, true));
  json out = {{"type", engine::ToString(f.type)},
              {"status", engine::ToString(f.status)},
              {"kinematic_hz", f.kinematic_hz},
              {"found_hz", f.found_hz},
              {"slip_percent", units::FractionToPercent(f.slip)},
              {"modulation_hz", f.modulation_hz},
              {"harmonics_tested", f.harmonics_tested},
              {"harmonics", harmonics},
              {"sidebands", sidebands},
              {"score", f.score}};
  if (f.type == engine::FaultType::kRollingElement) {
    // Which comb (BSF or 2 × BSF) and the FTF lines counted with it.
    json ftf = json::array();
    for (const engine::FamilyLine& l : f.ftf_lines) ftf.push_back(LineToJson(l, false));
    out["bsf_multiple"] = f.bsf_multiple;
    out["ftf_lines"] = ftf;
  }
  return out;
}

// One candidate analysis: {"prewhitening", "band_hz", "best_family", "status", "score",
// "decided"}.
json CandidateToJson(const engine::DiagnosisCandidate& c) {
  json out = {{"prewhitening", engine::ToString(c.prewhitening)},
              {"band_hz", {c.band.low_hz, c.band.high_hz}},
              {"best_family", engine::ToString(c.best_family)},
              {"status", engine::ToString(c.best_status)},
              {"score", c.best_score},
              {"decided", c.decided}};
  if (c.prewhitening == engine::Prewhitening::kAutoregressive) out["ar_order"] = c.ar_order;
  return out;
}

// Labels of a family's lines as the peak labeller writes them ("BPFO", "2xBPFO", "BPFI+fR").
struct FamilyNames {
  const char* type;
  const char* fundamental;  // the 1st harmonic's label
  int bsf_multiple;         // rolling element: harmonic m is (2m) × BSF; else 0
  const char* modulation;   // sideband spacing's label
};
constexpr FamilyNames kFamilyNames[] = {{"outer_race", "BPFO", 0, ""},
                                        {"inner_race", "BPFI", 0, "fR"},
                                        {"rolling_element", "BSF", 2, "FTF"},
                                        {"cage", "FTF", 0, ""}};

std::string LineLabel(const std::string& type, int order, int sideband) {
  for (const FamilyNames& n : kFamilyNames) {
    if (type != n.type) continue;
    const int m = n.bsf_multiple ? n.bsf_multiple * order : order;
    std::string label = (m == 1 ? "" : std::to_string(m) + "x") + n.fundamental;
    if (sideband != 0) {
      label += (sideband > 0 ? "+" : "-") +
               (std::abs(sideband) == 1 ? "" : std::to_string(std::abs(sideband)) + "x") +
               n.modulation;
    }
    return label;
  }
  return type;
}

std::string Words(const std::string& verdict) {
  std::string w = verdict;
  std::replace(w.begin(), w.end(), '_', ' ');
  return w;
}

std::string Format(const char* format, double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

// "outer race: BPFO found at 230.9 Hz (slip -2.3 %)", or "healthy".
std::string VerdictTitle(const ResultView& diagnosis) {
  const std::string verdict = diagnosis["verdict"].String();
  const ResultView faults = diagnosis["faults"];
  if (faults.size() == 0) return Words(verdict);
  const ResultView top = faults[0];
  const std::string type = top["type"].String();
  return Words(verdict) + ": " + LineLabel(type, 1, 0) + " family at " +
         Format("%.1f", top["found_hz"].Number()) + " Hz (slip " +
         Format("%+.1f", top["slip_percent"].Number()) + " %)";
}

// The comb of each clear fault: found harmonics and sidebands in the fault's colour, the
// harmonics that were tested but not found in grey.
std::vector<render::Marker> FaultCursors(const ResultView& faults, double f_max) {
  const render::Color kNotFound{150, 150, 150, 255};
  std::vector<render::Marker> markers;
  const std::vector<ResultView> list = faults.Elements();
  for (std::size_t i = 0; i < list.size(); ++i) {
    const ResultView fault = list[i];
    const std::string type = fault["type"].String();
    const render::Color color = render::Palette()[(i + 1) % render::Palette().size()];
    const double found = fault["found_hz"].Number();
    std::vector<int> found_orders;
    for (const ResultView& h : fault["harmonics"].Elements()) {
      const double f = h["f_hz"].Number();
      found_orders.push_back(h["order"].Integer());
      if (f < f_max) markers.push_back({f, LineLabel(type, h["order"].Integer(), 0), color});
    }
    for (int m = 1; m <= fault["harmonics_tested"].Integer(); ++m) {
      const bool seen =
          std::find(found_orders.begin(), found_orders.end(), m) != found_orders.end();
      if (!seen && m * found < f_max) markers.push_back({m * found, "", kNotFound});
    }
    for (const ResultView& s : fault["sidebands"].Elements()) {
      const double f = s["f_hz"].Number();
      if (f < f_max) {
        markers.push_back(
            {f, LineLabel(type, s["order"].Integer(), s["sideband"].Integer()), color});
      }
    }
  }
  return markers;
}

// Up to 6 × BPFI (the default spectrum range), and past the top fault's last tested harmonic.
double EnvelopeDisplayMax(const ResultView& result, const ResultView& f_hz) {
  double f_max = DefaultSpectrumMax(result["frequencies"], f_hz);
  const ResultView faults = result["diagnosis"]["faults"];
  if (faults.size() > 0) {
    const double comb =
        (faults[0]["harmonics_tested"].Integer() + 0.5) * faults[0]["found_hz"].Number();
    const double last = f_hz.size() == 0 ? 0.0 : f_hz[f_hz.size() - 1].Number();
    f_max = std::min(last, std::max(f_max, comb));
  }
  return f_max;
}

std::string SesUnit(const ResultView& result) {
  if (result["diagnosis"]["prewhitening"].String() != "none") return "relative, prewhitened";
  const std::string unit = result.Contains("signal_unit") ? result["signal_unit"].String() : "";
  return "(" + unit + ")²";
}

// The spall size, or why not: {"estimated", "refusal", "reason"[, "race", "length_mm",
// "uncertainty_mm", "event_separation_ms", "surface_speed_m_per_s", "pair_correlation",
// "band_hz"]}.
json SpallSizeToJson(const engine::SpallSizeEstimate& s) {
  json out = {{"estimated", s.IsEstimated()},
              {"refusal", s.IsEstimated() ? json(nullptr) : json(engine::ToString(s.refusal))},
              {"reason", s.reason}};
  if (!s.IsEstimated()) return out;
  out["race"] = engine::ToString(s.race);
  out["length_mm"] = units::MToMm(s.length);
  out["uncertainty_mm"] = units::MToMm(s.uncertainty);
  out["event_separation_ms"] = units::SToMs(s.event_separation);
  out["surface_speed_m_per_s"] = s.surface_speed;
  out["pair_correlation"] = s.pair_correlation;
  out["band_hz"] = {s.band_low_hz, s.band_high_hz};
  return out;
}

}  // namespace

json DiagnosisToJson(const engine::Diagnosis& d, double slip_band) {
  json faults = json::array(), families = json::array();
  for (const engine::FaultFamily& f : d.Faults()) faults.push_back(FamilyToJson(f));
  for (const engine::FaultFamily& f : d.families) families.push_back(FamilyToJson(f));
  json suspects = json::array(), candidates = json::array();
  for (engine::FaultType t : d.suspects) suspects.push_back(engine::ToString(t));
  for (const engine::DiagnosisCandidate& c : d.candidates) candidates.push_back(CandidateToJson(c));
  json out = {{"verdict", engine::ToString(d.verdict)},
              {"suspects", suspects},
              {"candidates", candidates},
              {"summary", d.summary},
              {"faults", faults},
              {"families", families},
              {"band_hz", {d.band.low_hz, d.band.high_hz}},
              {"band",
               {{"chosen_by", d.band.from_kurtogram ? "kurtogram" : "request"},
                {"level", d.band.from_kurtogram ? json(d.band.level) : json(nullptr)},
                {"kurtosis", d.band.kurtosis},
                {"reason", d.band.reason}}},
              {"shaft_hz", d.shaft_hz},
              {"prewhitening", engine::ToString(d.prewhitening)},
              {"slip_band_percent", units::FractionToPercent(slip_band)},
              {"thresholds",
               {{"family_score", engine::kFamilyScoreThreshold},
                {"line_false_alarm", engine::kLineFalseAlarm},
                {"competing_score_ratio", engine::kCompetingScoreRatio},
                {"supporting_score", engine::kSupportingScore}}}};
  if (d.prewhitening == engine::Prewhitening::kAutoregressive) out["ar_order"] = d.ar_order;
  if (d.spall_size) out["spall_size"] = SpallSizeToJson(*d.spall_size);
  return out;
}

json SquaredEnvelopeSpectrumToJson(const engine::Diagnosis& d) {
  const engine::Spectrum& s = d.envelope_spectrum;
  const std::size_t n = std::min(d.background.size(), s.amplitude.size());
  return {{"band_low_hz", d.band.low_hz},
          {"band_high_hz", d.band.high_hz},
          {"resolution_hz", s.resolution_hz},
          {"f_hz", std::vector<double>(s.frequency_hz.begin(), s.frequency_hz.begin() + n)},
          {"amplitude", std::vector<double>(s.amplitude.begin(), s.amplitude.begin() + n)},
          {"background", std::vector<double>(d.background.begin(), d.background.begin() + n)}};
}

json KurtogramToJson(const engine::Kurtogram& k) {
  return {{"sample_rate_hz", k.sample_rate}, {"levels", k.levels}, {"kurtosis", k.kurtosis}};
}

render::Figure SquaredEnvelopeSpectrumFigure(const ResultView& result) {
  const ResultView ses = result["envelope_spectrum"], diagnosis = result["diagnosis"];
  const ResultView f_hz = ses["f_hz"];
  const double f_max = EnvelopeDisplayMax(result, f_hz);
  render::Figure fig;
  fig.title = "Squared envelope spectrum, band " + Format("%.0f", ses["band_low_hz"].Number()) +
              "-" + Format("%.0f", ses["band_high_hz"].Number()) +
              " Hz: " + VerdictTitle(diagnosis);
  const bool fault = diagnosis["faults"].size() > 0;
  render::Panel panel =
      SpectrumPanel(result.Contains("bearing") ? result["bearing"].String() : "", f_hz,
                    ses["amplitude"], "SES amplitude (" + SesUnit(result) + ")",
                    result["frequencies"], result["envelope_peaks"], "", f_max);
  panel.series[0].label = "squared envelope spectrum";
  render::Series background;
  background.label = "background (running median)";
  background.x = panel.series[0].x;
  background.y = ToVector(ses["background"]);
  background.y.resize(background.x.size(), std::nan(""));
  background.color = render::Color{120, 120, 120, 255};
  background.line_width_px = 1.0;
  panel.series.push_back(std::move(background));
  panel.legend = true;
  if (fault) {
    panel.markers = FaultCursors(diagnosis["faults"], f_max);
    panel.annotations.clear();
  }
  fig.panels.push_back(std::move(panel));
  return fig;
}

render::Figure KurtogramFigure(const ResultView& result) {
  const ResultView k = result["kurtogram"];
  const double nyquist = 0.5 * k["sample_rate_hz"].Number();
  const std::vector<double> levels = ToVector(k["levels"]);
  const std::vector<ResultView> rows = k["kurtosis"].Elements();
  if (rows.empty() || rows.size() != levels.size()) {
    throw ApiError(409, "incomplete_result",
                   "the stored kurtogram has " + std::to_string(rows.size()) +
                       " rows of values and " + std::to_string(levels.size()) +
                       " levels; send its request again",
                   "kurtogram");
  }
  // Every row's bands on one grid: 3·2^K columns hold 2^k and 3·2^(k−1) bands alike.
  std::size_t columns = 1;
  for (const ResultView& row : rows)
    columns = std::lcm(columns, std::max<std::size_t>(row.size(), 1));
  render::HeatMap map;
  map.rows = static_cast<int>(rows.size());
  map.columns = static_cast<int>(columns);
  map.x_min = 0;
  map.x_max = nyquist;
  map.values.assign(rows.size() * columns, std::nan(""));
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const std::vector<double> values = ToVector(rows[r]);
    if (values.empty()) continue;
    const std::size_t span = columns / values.size();
    for (std::size_t c = 0; c < columns; ++c) map.values[r * columns + c] = values[c / span];
  }
  // Rows centred on their levels (0, 1, 1.585, 2, ...), edges half-way between.
  map.y_edges.push_back(levels.empty() ? 0 : levels.front() - 0.5);
  for (std::size_t r = 0; r + 1 < levels.size(); ++r) {
    map.y_edges.push_back(0.5 * (levels[r] + levels[r + 1]));
  }
  map.y_edges.push_back(levels.empty() ? 1 : levels.back() + 0.5);
  map.color_bar_label = "Spectral kurtosis";
  render::Panel panel;
  panel.x.label = "Frequency (Hz)";
  panel.y.label = "Level k (bands f_s / 2^(k+1) wide)";
  panel.grid = false;
  panel.legend = true;
  const ResultView band = result["diagnosis"]["band_hz"];
  const double lo = band[0].Number(), hi = band[1].Number();
  const ResultView chosen = result["diagnosis"]["band"];
  if (chosen.Contains("level") && chosen["level"].json().is_number()) {
    const double level = chosen["level"].Number();
    std::size_t r = 0;
    while (r + 1 < levels.size() && levels[r] < level - 1e-9) ++r;
    render::Series outline;
    outline.label = "demodulation band";
    outline.x = {lo, hi, hi, lo, lo};
    outline.y = {map.y_edges[r], map.y_edges[r], map.y_edges[r + 1], map.y_edges[r + 1],
                 map.y_edges[r]};
    outline.color = render::Color{255, 255, 255, 255};
    outline.line_width_px = 2.5;
    panel.series.push_back(std::move(outline));
  }
  panel.heat_map = std::move(map);
  render::Figure fig;
  fig.title =
      "Fast kurtogram of the " +
      std::string(result["diagnosis"]["prewhitening"].String() == "none" ? "record"
                                                                         : "prewhitened record") +
      ": demodulation band " + Format("%.0f", lo) + "-" + Format("%.0f", hi) + " Hz";
  fig.panels.push_back(std::move(panel));
  return fig;
}

std::string KurtogramCsv(const ResultView& result) {
  const ResultView k = result["kurtogram"];
  const double nyquist = 0.5 * k["sample_rate_hz"].Number();
  json level = json::array(), low = json::array(), high = json::array(), value = json::array();
  const std::vector<ResultView> rows = k["kurtosis"].Elements();
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const std::size_t bands = rows[r].size();
    for (std::size_t i = 0; i < bands; ++i) {
      level.push_back(k["levels"][r].json());
      low.push_back(nyquist * static_cast<double>(i) / static_cast<double>(bands));
      high.push_back(nyquist * static_cast<double>(i + 1) / static_cast<double>(bands));
      value.push_back(rows[r][i].json());
    }
  }
  return WriteCsv({"level", "low_hz", "high_hz", "kurtosis"},
                  {ResultView(level, "kurtogram.levels"), ResultView(low, "kurtogram"),
                   ResultView(high, "kurtogram"), ResultView(value, "kurtogram.kurtosis")});
}

}  // namespace srblab::api::internal
