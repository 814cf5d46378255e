// POST /v1/transient (a job): the rigid rotor of the paper's section 5 on two spherical roller
// bearings (docs/MODEL.md §8): displacement, velocity, acceleration and force at each bearing,
// their spectra and envelope spectra with labelled peaks, and the orbits.
#include "internal/convert.h"
#include "internal/figures.h"
#include "internal/routes.h"
#include "internal/setup_json.h"
#include "internal/spectra_json.h"
#include "internal/speed_profile_json.h"
#include "internal/transient_json.h"
#include "srblab/api/units.h"
#include "srblab/engine/transient_analysis.h"

namespace srblab::api::internal {

using nlohmann::json;

namespace {

json Channel(const Eigen::ArrayXd& a, double scale) {
  std::vector<double> v(a.size());
  for (Eigen::Index i = 0; i < a.size(); ++i) v[i] = a(i) * scale;
  return v;
}

json Signal3Json(const engine::Signal3& s, const std::string& unit, double scale) {
  return {{"x_" + unit, Channel(s.x, scale)},
          {"y_" + unit, Channel(s.y, scale)},
          {"z_" + unit, Channel(s.z, scale)}};
}

json BearingToJson(const engine::BearingResponseAnalysis& a, const json& request_bearing,
                   const std::string& name, double kinematic_cage_speed) {
  constexpr double kUm = units::kMicrometrePerMetre;
  return {
      {"position_mm", request_bearing["position_mm"]},
      {"bearing", name},
      {"frequencies", FrequenciesToJson(a.frequencies)},
      {"realised_frequencies", FrequenciesToJson(a.realised_frequencies)},
      {"cage_speed", CageSpeedToJson(a.cage_speed, kinematic_cage_speed)},
      {"operating_clearance", OperatingClearanceToJson(a.clearance)},
      {"defects", request_bearing["defects"]},
      {"mean_displacement_um",
       {{"x", a.mean_displacement.x() * kUm},
        {"y", a.mean_displacement.y() * kUm},
        {"z", a.mean_displacement.z() * kUm}}},
      {"rms_displacement_um",
       {{"x", a.rms_displacement.x() * kUm}, {"y", a.rms_displacement.y() * kUm}}},
      {"rms_acceleration_m_per_s2", {{"x", a.rms_acceleration.x()}, {"y", a.rms_acceleration.y()}}},
      {"mean_force_N", {{"x", a.mean_force.x()}, {"y", a.mean_force.y()}, {"z", a.mean_force.z()}}},
      {"displacement_peaks", PeaksToJson(a.displacement_peaks, "amplitude_um")},
      {"acceleration_peaks", PeaksToJson(a.acceleration_peaks, "amplitude_m_per_s2")},
      {"force_peaks", PeaksToJson(a.force_peaks, "amplitude_N")},
      {"envelope_peaks", PeaksToJson(a.envelope_peaks, "amplitude_m_per_s2")}};
}

json SignalsToJson(const engine::BearingResponse& b) {
  json sig = {{"displacement", Signal3Json(b.displacement, "um", units::kMicrometrePerMetre)},
              {"velocity", Signal3Json(b.velocity, "mm_per_s", units::kMillimetrePerMetre)},
              {"acceleration", Signal3Json(b.acceleration, "m_per_s2", 1)},
              {"force", Signal3Json(b.force, "N", 1)}};
  if (b.housing_displacement.x.size()) {
    sig["housing_displacement"] =
        Signal3Json(b.housing_displacement, "um", units::kMicrometrePerMetre);
  }
  return sig;
}

json SpectraToJson(const engine::BearingResponseAnalysis& a) {
  return {{"resolution_hz", a.displacement_y.resolution_hz},
          {"f_hz", a.displacement_y.frequency_hz},
          {"displacement_y_um", a.displacement_y.amplitude},
          {"acceleration_y_m_per_s2", a.acceleration_y.amplitude},
          {"force_y_N", a.force_y.amplitude},
          {"envelope",
           {{"band_low_hz", a.envelope_band.low_hz},
            {"band_high_hz", a.envelope_band.high_hz},
            {"f_hz", a.envelope_acceleration_y.frequency_hz},
            {"acceleration_y_m_per_s2", a.envelope_acceleration_y.amplitude}}}};
}

json SummaryToJson(const engine::TransientSummary& s) {
  const engine::RotorEquilibrium& eq = s.initial_equilibrium;
  constexpr double kUm = units::kMetrePerMicrometre;
  return {{"summary",
           {{"termination", engine::ToString(s.termination)},
            {"message", s.message},
            {"rhs_evaluations", s.rhs_evaluations},
            {"accepted_steps", s.accepted_steps},
            {"rejected_steps", s.rejected_steps},
            {"wall_time_s", s.wall_time},
            {"samples", s.samples},
            {"simulated_time_s", s.simulated_time}}},
          {"initial_equilibrium",
           {{"converged", eq.converged},
            {"message", eq.message},
            {"bearing_displacement_um",
             {Vector3ToJson(eq.bearing_displacement[0], kUm),
              Vector3ToJson(eq.bearing_displacement[1], kUm)}},
            {"bearing_force_N",
             {Vector3ToJson(eq.bearing_force[0], 1), Vector3ToJson(eq.bearing_force[1], 1)}}}}};
}

json TransientResultToJson(const engine::TransientAnalysis& a, const engine::TransientSpec& spec,
                           const json& request) {
  const engine::TransientResult& t = a.response;
  json bearings = json::array(), signals = json::array(), spectra = json::array();
  for (int k = 0; k < 2; ++k) {
    const engine::BearingGeometry& g = spec.bearings[k].setup.geometry;
    // The kinematic cage speed of the recorded window's mean speed (a.frequencies' speed).
    const double mean_speed = a.bearings[k].frequencies.shaft_hz * units::kRadPerSecondPerHz;
    bearings.push_back(
        BearingToJson(a.bearings[k], request["bearings"][k], g.name,
                      engine::CalcCageSpeed(
                          g, {.inner = spec.speed_profile ? mean_speed : spec.speed, .outer = 0})));
    signals.push_back(SignalsToJson(t.bearings[k]));
    spectra.push_back(SpectraToJson(a.bearings[k]));
  }
  json t_s = json::array();
  const int n = static_cast<int>(t.bearings[0].displacement.y.size());
  for (int i = 0; i < n; ++i) t_s.push_back(t.start_time + i / t.sample_rate);
  const engine::MassProperties& m = t.mass_properties;
  json out = SummaryToJson(t.summary);
  out["speed_rpm"] = request["speed_rpm"];
  if (spec.speed_profile) {
    out["shaft_speed"] =
        ShaftSpeedToJson(*spec.speed_profile, t.start_time, t.start_time + spec.duration);
    out["orders"] = OrdersToJson(a.bearings[0].frequencies);
  }
  out["mass_properties"] = {{"mass_kg", m.mass},
                            {"length_mm", units::MToMm(m.length)},
                            {"centre_of_mass_mm", units::MToMm(m.centre_of_mass)},
                            {"transverse_inertia_kg_m2", m.transverse_inertia},
                            {"polar_inertia_kg_m2", m.polar_inertia}};
  out["sample_rate_hz"] = t.sample_rate;
  out["bearings"] = bearings;
  out["signals"] = {{"t_s", t_s}, {"bearings", signals}};
  out["spectra"] = {{"window", request["window"]}, {"bearings", spectra}};
  return out;
}

json ComputeTransient(const json& request, const JobControl& control) {
  const engine::TransientAnalysisSpec spec{
      .transient = TransientSpecFromJson(request),
      .window = WindowFromJson(request),
      // The displacement is reported in µm, its spectrum too (transient_analysis.h).
      .displacement_spectrum_scale = units::kMicrometrePerMetre};
  engine::TransientOptions options;
  options.progress = [&](double f) {
    if (control.progress) control.progress(f);
  };
  options.cancel_requested = [&] { return control.cancelled && control.cancelled(); };
  options.wall_time_limit = request["wall_time_limit_s"].get<double>();
  const engine::TransientAnalysis analysis = engine::AnalyzeTransient(spec, options);
  const engine::TransientSummary& s = analysis.response.summary;
  if (analysis.cancelled) throw Cancelled();
  if (!s.IsSolutionUsable()) throw ApiError(422, engine::ToString(s.termination), s.message, "");
  return TransientResultToJson(analysis, spec.transient, request);
}

// --- Plots ------------------------------------------------------------------------------------

// A figure of one panel per bearing, drawn by panel(k, bearing, spectra, signals, who).
using BearingPanel = render::Panel (*)(const ResultView& result, const ResultView& bearing,
                                       const ResultView& spectra, const ResultView& signals,
                                       const std::string& who);

render::Figure BearingsFigure(const ResultView& result, const std::string& title,
                              BearingPanel panel) {
  render::Figure fig;
  fig.title = title + ", " + RpmLabel(result["speed_rpm"]);
  for (std::size_t k = 0; k < 2; ++k) {
    fig.panels.push_back(panel(result, result["bearings"][k], result["spectra"]["bearings"][k],
                               result["signals"]["bearings"][k],
                               "Bearing " + std::to_string(k + 1)));
  }
  return fig;
}

render::Panel DisplacementSpectrumPanel(const ResultView&, const ResultView& b,
                                        const ResultView& sp, const ResultView&,
                                        const std::string& who) {
  return SpectrumPanel(who, sp["f_hz"], sp["displacement_y_um"], "Amplitude of y (µm)",
                       b["frequencies"], b["displacement_peaks"], "µm",
                       DefaultSpectrumMax(b["frequencies"], sp["f_hz"]));
}

render::Panel AccelerationSpectrumPanel(const ResultView&, const ResultView& b,
                                        const ResultView& sp, const ResultView&,
                                        const std::string& who) {
  return SpectrumPanel(who, sp["f_hz"], sp["acceleration_y_m_per_s2"], "Amplitude of a_y (m/s²)",
                       b["frequencies"], b["acceleration_peaks"], "m/s²",
                       DefaultSpectrumMax(b["frequencies"], sp["f_hz"]));
}

render::Panel EnvelopeSpectrumPanel(const ResultView&, const ResultView& b, const ResultView& sp,
                                    const ResultView&, const std::string& who) {
  const ResultView env = sp["envelope"];
  return SpectrumPanel(who, env["f_hz"], env["acceleration_y_m_per_s2"],
                       "Envelope amplitude (m/s²)", b["frequencies"], b["envelope_peaks"], "m/s²",
                       DefaultSpectrumMax(b["frequencies"], sp["f_hz"]));
}

render::Panel DisplacementPanel(const ResultView& result, const ResultView&, const ResultView&,
                                const ResultView& sig, const std::string& who) {
  return TimePanel(who, result["signals"]["t_s"], sig["displacement"]["y_um"], "y (µm)");
}

render::Panel OrbitPanel(const ResultView&, const ResultView&, const ResultView&,
                         const ResultView& sig, const std::string& who) {
  render::Panel p =
      TimePanel(who, sig["displacement"]["x_um"], sig["displacement"]["y_um"], "y (µm)");
  p.x.label = "x (µm)";
  return p;
}

render::Figure DisplacementSpectrumFigure(const ResultView& result) {
  return BearingsFigure(result, "Vertical displacement spectra", DisplacementSpectrumPanel);
}

render::Figure AccelerationSpectrumFigure(const ResultView& result) {
  return BearingsFigure(result, "Vertical acceleration spectra", AccelerationSpectrumPanel);
}

render::Figure EnvelopeSpectrumFigure(const ResultView& result) {
  return BearingsFigure(result, "Envelope spectra of the vertical acceleration",
                        EnvelopeSpectrumPanel);
}

render::Figure DisplacementFigure(const ResultView& result) {
  return BearingsFigure(result, "Vertical displacement at the bearings", DisplacementPanel);
}

render::Figure OrbitFigure(const ResultView& result) {
  render::Figure fig = BearingsFigure(result, "Orbits of the bearing points", OrbitPanel);
  fig.columns = 2;
  return fig;
}

// --- Tables -----------------------------------------------------------------------------------

std::string SpectraCsv(const ResultView& result) {
  const ResultView a = result["spectra"]["bearings"][0], b = result["spectra"]["bearings"][1];
  return WriteCsv({"f_hz", "b1_displacement_y_um", "b1_acceleration_y_m_per_s2", "b1_force_y_N",
                   "b2_displacement_y_um", "b2_acceleration_y_m_per_s2", "b2_force_y_N"},
                  {a["f_hz"], a["displacement_y_um"], a["acceleration_y_m_per_s2"], a["force_y_N"],
                   b["displacement_y_um"], b["acceleration_y_m_per_s2"], b["force_y_N"]});
}

std::string BearingSignalsCsv(const ResultView& result, std::size_t k) {
  const ResultView s = result["signals"]["bearings"][k];
  std::vector<std::string> names = {"t_s"};
  std::vector<ResultView> columns = {result["signals"]["t_s"]};
  for (const char* q : {"displacement", "velocity", "acceleration", "force"}) {
    const ResultView quantity = s[q];
    for (auto it = quantity.json().begin(); it != quantity.json().end(); ++it) {
      names.push_back(std::string(q) + "_" + it.key());
      columns.push_back(quantity[it.key()]);
    }
  }
  return WriteCsv(names, columns);
}

std::string Bearing1Csv(const ResultView& result) { return BearingSignalsCsv(result, 0); }
std::string Bearing2Csv(const ResultView& result) { return BearingSignalsCsv(result, 1); }

}  // namespace

RouteImpl MakeTransientRoute() {
  RouteImpl r;
  r.info.name = "transient";
  r.info.path = "/v1/transient";
  r.info.kind = RouteKind::kJob;
  r.info.summary =
      "Rigid rotor on two bearings: transient response, spectra, envelope spectra, orbits";
  r.info.main_plot = "displacement_spectrum";
  r.info.request_schema = TransientSchema();
  r.info.example_request = {
      {"speed_rpm", 750},
      {"defects",
       {{{"race", "outer"}, {"semi_axis_a_mm", 30}, {"semi_axis_b_mm", 15}, {"depth_mm", 0.1}}}}};
  r.trimmable = TransientTrimmable();
  r.complete = CompleteTransient;
  r.compute = ComputeTransient;
  r.plots = {{"displacement_spectrum", DisplacementSpectrumFigure},
             {"acceleration_spectrum", AccelerationSpectrumFigure},
             {"envelope_spectrum", EnvelopeSpectrumFigure},
             {"displacement", DisplacementFigure},
             {"orbit", OrbitFigure}};
  r.tables = {{"bearing1", Bearing1Csv}, {"bearing2", Bearing2Csv}, {"spectra", SpectraCsv}};
  return r;
}

}  // namespace srblab::api::internal
