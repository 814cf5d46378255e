// CompareSpectra and CompareFigure (srblab/api/compare.h). Which spectra a route's results
// offer is said here, by their paths in the stored result, read through ResultView so that a
// result lacking one is a 409 naming the path.
#include "srblab/api/compare.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

#include "internal/figures.h"
#include "internal/result_view.h"
#include "srblab/api/service.h"

namespace srblab::api {

using internal::ResultView;
using nlohmann::json;

namespace {

const char* const kForce = "force";
const char* const kDisplacement = "displacement";
const char* const kAcceleration = "acceleration";
const char* const kEnvelope = "envelope";

struct Peak {
  double f_hz = 0, amplitude = 0;
  std::string label;
};

// One overlaid curve: a spectrum of one run (a sweep gives one per value).
struct Curve {
  std::string run, route, name;
  json label;  // the run's label, or null
  std::string unit;
  std::vector<double> f_hz, amplitude;
  std::vector<Peak> peaks;
  double resolution_hz = 0;
  double f_max_hz = 0;  // the display range DefaultSpectrumMax gives this spectrum
  std::vector<render::Marker> markers;
};

// Units as the curves show them: the ASCII spellings a signal_unit may use become one.
std::string CanonicalUnit(const std::string& unit) {
  static const std::map<std::string, std::string> kSpellings = {
      {"m/s^2", "m/s²"}, {"m/s2", "m/s²"}, {"um", "µm"}, {"micron", "µm"}};
  const auto it = kSpellings.find(unit);
  return it == kSpellings.end() ? unit : it->second;
}

// The kind of quantity a measured signal's unit names, or "" for a unit not known here.
std::string QuantityOfUnit(const std::string& unit) {
  const std::string u = CanonicalUnit(unit);
  if (u == "m/s²" || u == "g" || u == "mm/s²") return kAcceleration;
  if (u == "µm" || u == "mm" || u == "m" || u == "nm") return kDisplacement;
  if (u == "N" || u == "kN") return kForce;
  return "";
}

std::vector<Peak> ReadPeaks(const ResultView& peaks) {
  std::vector<Peak> out;
  for (const ResultView& p : peaks.Elements()) {
    Peak peak;
    peak.f_hz = p["f_hz"].Number();
    for (auto it = p.json().begin(); it != p.json().end(); ++it) {
      if (it.key().rfind("amplitude", 0) == 0) peak.amplitude = p[it.key()].Number();
    }
    if (p.Contains("label") && p["label"].json().is_string()) peak.label = p["label"].String();
    out.push_back(std::move(peak));
  }
  return out;
}

Curve MakeCurve(const ResultView& f_hz, const ResultView& amplitude, const ResultView& peaks,
                const ResultView& frequencies, const std::string& unit) {
  Curve c;
  c.unit = CanonicalUnit(unit);
  c.f_hz = internal::ToVector(f_hz);
  c.amplitude = internal::ToVector(amplitude);
  if (c.f_hz.size() != c.amplitude.size()) {
    throw ApiError(409, "incomplete_result",
                   "the stored result's '" + amplitude.path() + "' has " +
                       std::to_string(c.amplitude.size()) + " values where '" + f_hz.path() +
                       "' has " + std::to_string(c.f_hz.size()),
                   "runs");
  }
  c.resolution_hz = c.f_hz.size() > 1 ? c.f_hz[1] - c.f_hz[0] : 0;
  c.peaks = ReadPeaks(peaks);
  c.f_max_hz = internal::DefaultSpectrumMax(frequencies, f_hz);
  c.markers = internal::FaultMarkers(frequencies, std::numeric_limits<double>::infinity());
  return c;
}

// ---- What each route offers -------------------------------------------------------------

std::vector<std::string> ForceProfileKinds(const ResultView&) { return {kForce, kEnvelope}; }

std::vector<Curve> ForceProfileCurves(const ResultView& r, const std::string& kind, int) {
  const bool envelope = kind == kEnvelope;
  const ResultView s = r[envelope ? "envelope_spectrum" : "spectrum"];
  Curve c = MakeCurve(s["f_hz"], s["y_N"], r[envelope ? "envelope_peaks" : "peaks"],
                      r["frequencies"], "N");
  c.name = envelope ? "envelope of F_y" : "F_y";
  return {c};
}

std::vector<std::string> SweepKinds(const ResultView&) { return {kForce}; }

std::vector<Curve> SweepCurves(const ResultView& r, const std::string&, int) {
  std::vector<Curve> curves;
  const ResultView spectra = r["spectra"], cases = r["cases"];
  const std::string parameter = r["parameter"].String();
  for (std::size_t i = 0; i < spectra.size(); ++i) {
    const ResultView s = spectra[i];
    Curve c = MakeCurve(s["f_hz"], s["y_N"], cases[i]["peaks"], r["frequencies"], "N");
    char name[96];
    std::snprintf(name, sizeof name, "F_y, %s = %g", parameter.c_str(), s["value"].Number());
    c.name = name;
    curves.push_back(std::move(c));
  }
  return curves;
}

std::vector<std::string> TransientKinds(const ResultView&) {
  return {kDisplacement, kAcceleration, kForce, kEnvelope};
}

std::vector<Curve> TransientCurves(const ResultView& r, const std::string& kind, int bearing) {
  const std::size_t k = static_cast<std::size_t>(bearing - 1);
  const ResultView b = r["bearings"][k], sp = r["spectra"]["bearings"][k];
  const std::string where = "bearing " + std::to_string(bearing);
  Curve c;
  if (kind == kDisplacement) {
    c = MakeCurve(sp["f_hz"], sp["displacement_y_um"], b["displacement_peaks"], b["frequencies"],
                  "µm");
    c.name = "y displacement, " + where;
  } else if (kind == kAcceleration) {
    c = MakeCurve(sp["f_hz"], sp["acceleration_y_m_per_s2"], b["acceleration_peaks"],
                  b["frequencies"], "m/s²");
    c.name = "y acceleration, " + where;
  } else if (kind == kForce) {
    c = MakeCurve(sp["f_hz"], sp["force_y_N"], b["force_peaks"], b["frequencies"], "N");
    c.name = "F_y, " + where;
  } else {
    const ResultView env = sp["envelope"];
    c = MakeCurve(env["f_hz"], env["acceleration_y_m_per_s2"], b["envelope_peaks"],
                  b["frequencies"], "m/s²");
    c.name = "envelope of y acceleration, " + where;
  }
  return {c};
}

std::string SignalUnit(const ResultView& r) {
  return r.Contains("signal_unit") ? r["signal_unit"].String() : "";
}

std::vector<std::string> DiagnoseKinds(const ResultView& r) {
  const std::string quantity = QuantityOfUnit(SignalUnit(r));
  if (!quantity.empty()) return {quantity, kEnvelope};
  return {kForce, kDisplacement, kAcceleration, kEnvelope};
}

std::vector<Curve> DiagnoseCurves(const ResultView& r, const std::string& kind, int) {
  const bool envelope = kind == kEnvelope;
  const ResultView s = r[envelope ? "envelope_spectrum" : "spectrum"];
  Curve c = MakeCurve(s["f_hz"], s["amplitude"], r[envelope ? "envelope_peaks" : "peaks"],
                      r["frequencies"], SignalUnit(r));
  c.name = envelope ? "measured, envelope" : "measured";
  return {c};
}

struct RouteSpectra {
  const char* route;
  std::vector<std::string> (*kinds)(const ResultView& result);
  std::vector<Curve> (*curves)(const ResultView& result, const std::string& kind, int bearing);
};

const RouteSpectra kRouteSpectra[] = {{"force-profile", ForceProfileKinds, ForceProfileCurves},
                                      {"sweeps", SweepKinds, SweepCurves},
                                      {"transient", TransientKinds, TransientCurves},
                                      {"diagnose", DiagnoseKinds, DiagnoseCurves}};

const RouteSpectra* FindRouteSpectra(const std::string& route) {
  for (const RouteSpectra& r : kRouteSpectra) {
    if (route == r.route) return &r;
  }
  return nullptr;
}

std::vector<std::string> KindsOf(const ComparedRun& run) {
  const RouteSpectra* spectra = FindRouteSpectra(run.route);
  if (!spectra) return {};
  return spectra->kinds(ResultView(*run.result));
}

std::string Join(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out.empty() ? "none" : out;
}

std::string Short(const std::string& id) { return id.substr(0, 8); }

// The kind compared: the one asked for, checked against every run, or the first common one.
std::string ChosenKind(const std::vector<ComparedRun>& runs, const std::string& wanted) {
  const auto& all = SpectrumKinds();
  if (!wanted.empty() && std::find(all.begin(), all.end(), wanted) == all.end()) {
    throw ApiError(400, "not_allowed",
                   "spectrum: '" + wanted.substr(0, 40) + "' is not one of: " + Join(all),
                   "spectrum");
  }
  std::string offers;
  for (const std::string& kind : wanted.empty() ? all : std::vector<std::string>{wanted}) {
    bool everywhere = true;
    for (const ComparedRun& run : runs) {
      const auto kinds = KindsOf(run);
      everywhere = everywhere && std::find(kinds.begin(), kinds.end(), kind) != kinds.end();
    }
    if (everywhere) return kind;
  }
  for (const ComparedRun& run : runs) {
    offers += "; run " + Short(run.id) + " (" + run.route + ") offers " + Join(KindsOf(run));
  }
  throw ApiError(409, "no_such_spectrum",
                 (wanted.empty() ? std::string("these runs have no kind of spectrum in common")
                                 : "not every run has a " + wanted + " spectrum") +
                     offers,
                 wanted.empty() ? "runs" : "spectrum");
}

struct Compared {
  std::string kind;
  bool normalized = false;
  std::vector<Curve> curves;
  std::vector<double> scale;  // each curve's amplitudes are multiplied by this
  std::vector<std::string> warnings;
};

// The curve's largest peak (the peak search skips DC), else its largest value above 0 Hz.
double LargestAmplitude(const Curve& c) {
  double largest = 0;
  for (const Peak& p : c.peaks) largest = std::max(largest, p.amplitude);
  if (largest > 0) return largest;
  for (std::size_t i = 0; i < c.f_hz.size(); ++i) {
    if (c.f_hz[i] > 0 && std::isfinite(c.amplitude[i])) largest = std::max(largest, c.amplitude[i]);
  }
  return largest;
}

Compared Compare(const std::vector<ComparedRun>& runs, const CompareOptions& options) {
  if (runs.empty()) throw ApiError(400, "missing_field", "runs: name at least one run id", "runs");
  if (runs.size() > kMaxComparedRuns) {
    throw ApiError(413, "too_many_items",
                   "runs: " + std::to_string(runs.size()) + " runs, at most " +
                       std::to_string(kMaxComparedRuns) + " compared at once",
                   "runs");
  }
  if (options.bearing != 1 && options.bearing != 2) {
    throw ApiError(400, "out_of_range", "bearing: must be 1 or 2", "bearing");
  }
  for (const ComparedRun& run : runs) {
    if (!FindRouteSpectra(run.route)) {
      throw ApiError(409, "no_such_spectrum",
                     "run " + Short(run.id) + " is a " + run.route +
                         " run, which has no spectrum to compare (force-profile, sweeps, "
                         "transient and diagnose runs have)",
                     "runs");
    }
  }
  Compared out;
  out.kind = ChosenKind(runs, options.spectrum);
  for (const ComparedRun& run : runs) {
    const json label =
        run.request && run.request->contains("label") ? (*run.request)["label"] : json(nullptr);
    for (Curve& c :
         FindRouteSpectra(run.route)->curves(ResultView(*run.result), out.kind, options.bearing)) {
      c.run = run.id;
      c.route = run.route;
      c.label = label;
      out.curves.push_back(std::move(c));
    }
  }
  if (out.curves.size() > kMaxComparedCurves) {
    throw ApiError(413, "too_many_items",
                   "runs: " + std::to_string(out.curves.size()) + " spectra, at most " +
                       std::to_string(kMaxComparedCurves) + " overlaid",
                   "runs");
  }
  bool same_unit = true;
  for (const Curve& c : out.curves) same_unit = same_unit && c.unit == out.curves[0].unit;
  out.normalized = options.normalize.value_or(!same_unit);
  if (!same_unit) {
    std::vector<std::string> units;
    for (const Curve& c : out.curves) {
      if (std::find(units.begin(), units.end(), c.unit) == units.end()) units.push_back(c.unit);
    }
    out.warnings.push_back("the curves are in different units (" + Join(units) +
                           "): their amplitudes are not comparable" +
                           (out.normalized ? ", so each is shown relative to its largest peak"
                                           : "; normalize=true shows them relative to their "
                                             "largest peaks"));
  }
  for (const Curve& c : out.curves) {
    const double largest = LargestAmplitude(c);
    out.scale.push_back(out.normalized && largest > 0 ? 1.0 / largest : 1.0);
  }
  return out;
}

json Optional(bool present, double value) { return present ? json(value) : json(nullptr); }

// One row per label: each curve's largest peak of that label, and its change from curve 0.
json PeakDifferences(const Compared& c) {
  std::map<std::string, std::vector<const Peak*>> by_label;
  for (std::size_t k = 0; k < c.curves.size(); ++k) {
    for (const Peak& p : c.curves[k].peaks) {
      if (p.label.empty()) continue;
      auto& row = by_label.try_emplace(p.label, c.curves.size(), nullptr).first->second;
      if (!row[k] || row[k]->amplitude < p.amplitude) row[k] = &p;
    }
  }
  std::vector<std::pair<double, json>> rows;
  for (const auto& [label, row] : by_label) {
    json f = json::array(), a = json::array(), rel = json::array(), df = json::array(),
         db = json::array();
    double first_f = INFINITY;
    for (std::size_t k = 0; k < row.size(); ++k) {
      const Peak* p = row[k];
      const Peak* ref = row[0];
      f.push_back(Optional(p, p ? p->f_hz : 0));
      a.push_back(Optional(p, p ? p->amplitude : 0));
      rel.push_back(Optional(p, p ? p->amplitude * c.scale[k] : 0));
      const bool both = p && ref && ref->amplitude > 0 && p->amplitude > 0;
      df.push_back(Optional(p && ref, p && ref ? p->f_hz - ref->f_hz : 0));
      db.push_back(Optional(
          both,
          both ? 20 * std::log10((p->amplitude * c.scale[k]) / (ref->amplitude * c.scale[0])) : 0));
      if (p) first_f = std::min(first_f, p->f_hz);
    }
    rows.emplace_back(first_f, json{{"label", label},
                                    {"f_hz", f},
                                    {"amplitude", a},
                                    {"relative", rel},
                                    {"delta_f_hz", df},
                                    {"delta_dB", db}});
  }
  std::stable_sort(rows.begin(), rows.end(),
                   [](const auto& x, const auto& y) { return x.first < y.first; });
  json out = json::array();
  for (auto& [f, row] : rows) out.push_back(std::move(row));
  return out;
}

std::string CurveLegend(const Curve& c) {
  std::string text = c.label.is_string() ? c.label.get<std::string>() : c.route;
  constexpr std::size_t kMaxLegendLabel = 40;
  if (text.size() > kMaxLegendLabel) text = text.substr(0, kMaxLegendLabel) + "...";
  return text + " " + Short(c.run) + ": " + c.name;
}

}  // namespace

const std::vector<std::string>& SpectrumKinds() {
  static const std::vector<std::string> kinds = {kForce, kDisplacement, kAcceleration, kEnvelope};
  return kinds;
}

bool HasComparableSpectra(const std::string& route) { return FindRouteSpectra(route) != nullptr; }

json CompareSpectra(const std::vector<ComparedRun>& runs, const CompareOptions& options) {
  const Compared c = Compare(runs, options);
  json curves = json::array();
  for (std::size_t k = 0; k < c.curves.size(); ++k) {
    const Curve& curve = c.curves[k];
    curves.push_back({{"run", curve.run},
                      {"route", curve.route},
                      {"label", curve.label},
                      {"name", curve.name},
                      {"unit", curve.unit},
                      {"resolution_hz", curve.resolution_hz},
                      {"points", curve.f_hz.size()},
                      {"largest_peak", LargestAmplitude(curve)},
                      {"url", "/v1/runs/" + curve.run}});
  }
  bool same_unit = true;
  for (const Curve& curve : c.curves) same_unit = same_unit && curve.unit == c.curves[0].unit;
  return {
      {"spectrum", c.kind},           {"bearing", options.bearing},
      {"normalized", c.normalized},   {"unit", same_unit ? json(c.curves[0].unit) : json(nullptr)},
      {"reference", c.curves[0].run}, {"curves", curves},
      {"peaks", PeakDifferences(c)},  {"warnings", c.warnings}};
}

render::Figure CompareFigure(const std::vector<ComparedRun>& runs, const CompareOptions& options) {
  const Compared c = Compare(runs, options);
  double f_max = 0;
  for (const Curve& curve : c.curves) f_max = std::max(f_max, curve.f_max_hz);
  render::Figure fig;
  fig.title = "Compared " + c.kind + " spectra" +
              (c.normalized ? std::string(", relative to each curve's largest peak")
                            : " (" + c.curves[0].unit + ")");
  render::Panel panel;
  panel.x = {.label = "Frequency (Hz)", .min = 0.0, .max = f_max, .scale = render::Scale::kLinear};
  panel.y.label = c.normalized ? "Relative amplitude" : "Amplitude (" + c.curves[0].unit + ")";
  for (std::size_t k = 0; k < c.curves.size(); ++k) {
    const Curve& curve = c.curves[k];
    render::Series s;
    s.label = CurveLegend(curve);
    for (std::size_t i = 0; i < curve.f_hz.size() && curve.f_hz[i] <= f_max; ++i) {
      s.x.push_back(curve.f_hz[i]);
      s.y.push_back(curve.amplitude[i] * c.scale[k]);
    }
    s.line_width_px = 1.5;
    panel.series.push_back(std::move(s));
  }
  // The first run's fault frequencies: the reference the peak table compares against.
  for (const render::Marker& m : c.curves[0].markers) {
    if (m.x < f_max) panel.markers.push_back(m);
  }
  panel.legend = true;
  fig.panels.push_back(std::move(panel));
  return fig;
}

}  // namespace srblab::api
