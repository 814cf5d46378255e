// POST /v1/force-profile: bearing force over time with localized defects, its spectra,
// envelope spectrum and labelled peaks (docs/MODEL.md §4–6, the paper's section 4).
#include <algorithm>
#include <chrono>
#include <span>

#include "internal/convert.h"
#include "internal/defect_json.h"
#include "internal/figures.h"
#include "internal/force_profile_json.h"
#include "internal/routes.h"
#include "internal/setup_json.h"
#include "internal/spectra_json.h"
#include "internal/speed_profile_json.h"
#include "srblab/api/units.h"
#include "srblab/engine/force_profile_analysis.h"

namespace srblab::api::internal {

using nlohmann::json;

namespace {

using internal::Doubles;  // beside its overload for Eigen arrays

json Doubles(const Eigen::ArrayXd& a, bool packed) {
  return Doubles(std::span<const double>(a.data(), static_cast<std::size_t>(a.size())), packed);
}

json ForceToJson(const engine::ForceProfile& p, bool packed) {
  std::vector<double> t(static_cast<std::size_t>(p.sample_count));
  for (int i = 0; i < p.sample_count; ++i) t[i] = i / p.sample_rate;
  return {{"t_s", Doubles(t, packed)},
          {"x_N", Doubles(p.fx, packed)},
          {"y_N", Doubles(p.fy, packed)},
          {"z_N", Doubles(p.fz, packed)}};
}

// Rollers at t = 0, for the polar load plot.
json RollersAtStartToJson(const engine::RollerLoads& r, const engine::BearingGeometry& g) {
  json row = json::array(), angle = json::array(), load = json::array();
  for (int k = 0; k < r.load.size(); ++k) {
    row.push_back(k / g.rollers_per_row + 1);
    angle.push_back(AngleInTurnDeg(r.angle(k)));
    load.push_back(r.load(k));
  }
  return {{"row", row}, {"angle_deg", angle}, {"load_N", load}};
}

json RollerLoadsToJson(const Eigen::MatrixXd& loads, bool packed) {
  json columns = json::array();
  for (int c = 0; c < loads.cols(); ++c) {
    // Columns of a column-major matrix are contiguous.
    columns.push_back(Doubles(
        std::span<const double>(loads.col(c).data(), static_cast<std::size_t>(loads.rows())),
        packed));
  }
  return {{"load_N", columns}};
}

json SpectraToJson(const engine::ForceProfileAnalysis& a, const json& request, bool packed) {
  return {{"spectrum",
           {{"window", request["window"]},
            {"resolution_hz", a.spectra.y.resolution_hz},
            {"f_hz", Doubles(a.spectra.y.frequency_hz, packed)},
            {"x_N", Doubles(a.spectra.x.amplitude, packed)},
            {"y_N", Doubles(a.spectra.y.amplitude, packed)},
            {"z_N", Doubles(a.spectra.z.amplitude, packed)}}},
          {"envelope_spectrum",
           {{"band_low_hz", a.envelope_band->low_hz},
            {"band_high_hz", a.envelope_band->high_hz},
            {"resolution_hz", a.envelope_spectrum.resolution_hz},
            {"f_hz", Doubles(a.envelope_spectrum.frequency_hz, packed)},
            {"y_N", Doubles(a.envelope_spectrum.amplitude, packed)}}},
          {"peaks", PeaksToJson(a.peaks, "amplitude_N")},
          {"envelope_peaks", PeaksToJson(a.envelope_peaks, "amplitude_N")}};
}

json ForceProfileResultToJson(const engine::ForceProfileAnalysis& a,
                              const engine::ForceProfileSpec& spec, const json& request,
                              bool packed) {
  const engine::ForceProfile& p = a.profile;
  json out = SpectraToJson(a, request, packed);
  out["bearing"] = spec.bearing.geometry.name;
  out["speed_rpm"] = request["speed_rpm"];
  out["frequencies"] = FrequenciesToJson(p.frequencies);
  out["realised_frequencies"] = FrequenciesToJson(p.realised_frequencies);
  engine::RingSpeeds mean_speeds = spec.speeds;
  if (spec.speed_profile) {
    const double duration = p.sample_count / p.sample_rate;
    mean_speeds.inner = spec.speed_profile->MeanSpeed(0, duration);
    out["shaft_speed"] = ShaftSpeedToJson(*spec.speed_profile, 0, duration);
    out["orders"] = OrdersToJson(p.frequencies);
  }
  out["cage_speed"] =
      CageSpeedToJson(p.cage_speed, engine::CalcCageSpeed(spec.bearing.geometry, mean_speeds));
  out["operating_clearance"] = OperatingClearanceToJson(p.clearance);
  out["centrifugal_force_N"] = p.centrifugal_force;
  out["displacement_um"] = Vector3ToJson(p.displacement, units::kMetrePerMicrometre);
  if (p.equilibrium) {
    out["equilibrium"] = {{"status", engine::ToString(p.equilibrium->status)},
                          {"message", p.equilibrium->message},
                          {"load_N", request["load_N"]}};
  }
  out["defects"] = json::array();
  for (const auto& g : p.defect_geometry) out["defects"].push_back(DefectGeometryToJson(g));
  out["mean_force_N"] = {{"x", p.fx.mean()}, {"y", p.fy.mean()}, {"z", p.fz.mean()}};
  out["peak_to_peak_force_N"] = {{"x", p.fx.maxCoeff() - p.fx.minCoeff()},
                                 {"y", p.fy.maxCoeff() - p.fy.minCoeff()},
                                 {"z", p.fz.maxCoeff() - p.fz.minCoeff()}};
  out["force"] = ForceToJson(p, packed);
  out["rollers_at_start"] = RollersAtStartToJson(a.rollers_at_start, spec.bearing.geometry);
  if (spec.keep_roller_loads) out["roller_loads"] = RollerLoadsToJson(p.roller_loads, packed);
  out["warnings"] = p.warnings;
  return out;
}

json ComputeForceProfile(const json& request, const JobControl& control) {
  const engine::ForceProfileAnalysisSpec spec = ForceProfileAnalysisSpecFromJson(request);
  const engine::ForceProfileAnalysis analysis =
      engine::AnalyzeForceProfile(spec, [&](double fraction) {
        if (control.progress) control.progress(fraction);
        return !(control.cancelled && control.cancelled());
      });
  if (analysis.profile.cancelled) throw Cancelled();
  const auto encode_start = std::chrono::steady_clock::now();
  json result = ForceProfileResultToJson(analysis, spec.profile, request, control.pack_arrays);
  if (control.times) {
    control.times->spectra_s += analysis.spectra_seconds;
    control.times->encode_s +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - encode_start).count();
  }
  return result;
}

// --- Plots ------------------------------------------------------------------------------------

std::string Who(const ResultView& result) {
  const std::string bearing = result.Contains("bearing") ? result["bearing"].String() : "";
  return bearing + ", " + RpmLabel(result["speed_rpm"]);
}

render::Figure SpectrumFigure(const ResultView& result) {
  render::Figure fig;
  fig.title = "Vertical bearing force spectrum, " + Who(result);
  const ResultView s = result["spectrum"], frequencies = result["frequencies"];
  fig.panels.push_back(SpectrumPanel("", s["f_hz"], s["y_N"], "Amplitude of F_y (N)", frequencies,
                                     result["peaks"], "N",
                                     DefaultSpectrumMax(frequencies, s["f_hz"])));
  return fig;
}

render::Figure EnvelopeSpectrumFigure(const ResultView& result) {
  render::Figure fig;
  fig.title = "Envelope spectrum of F_y, " + Who(result);
  const ResultView s = result["envelope_spectrum"], frequencies = result["frequencies"];
  fig.panels.push_back(SpectrumPanel("", s["f_hz"], s["y_N"], "Envelope amplitude (N)", frequencies,
                                     result["envelope_peaks"], "N",
                                     DefaultSpectrumMax(frequencies, s["f_hz"])));
  return fig;
}

render::Figure ForceFigure(const ResultView& result) {
  render::Figure fig;
  fig.title = "Bearing force on the inner ring, " + Who(result);
  const ResultView f = result["force"];
  fig.panels.push_back(TimePanel("", f["t_s"], f["y_N"], "F_y (N)"));
  fig.panels.push_back(TimePanel("", f["t_s"], f["x_N"], "F_x (N)"));
  fig.panels.push_back(TimePanel("", f["t_s"], f["z_N"], "F_z (N)"));
  return fig;
}

render::Figure RollerLoadsFigure(const ResultView& result) {
  render::Figure fig;
  fig.title = "Roller loads at t = 0, " + Who(result);
  fig.panels = RollerLoadPanels(result["rollers_at_start"]);
  fig.columns = std::max<int>(1, static_cast<int>(fig.panels.size()));
  return fig;
}

// --- Tables -----------------------------------------------------------------------------------

std::string ForceCsv(const ResultView& result) {
  const ResultView f = result["force"];
  return WriteCsv({"t_s", "x_N", "y_N", "z_N"}, {f["t_s"], f["x_N"], f["y_N"], f["z_N"]});
}

std::string SpectrumCsv(const ResultView& result) {
  const ResultView s = result["spectrum"];
  return WriteCsv({"f_hz", "x_N", "y_N", "z_N"}, {s["f_hz"], s["x_N"], s["y_N"], s["z_N"]});
}

std::string EnvelopeSpectrumCsv(const ResultView& result) {
  const ResultView s = result["envelope_spectrum"];
  return WriteCsv({"f_hz", "y_N"}, {s["f_hz"], s["y_N"]});
}

std::string PeaksTableCsv(const ResultView& result) {
  return PeaksCsv(result["peaks"], "amplitude_N");
}

std::string RollerLoadsCsv(const ResultView& result) {
  const ResultView loads = result["roller_loads"]["load_N"];
  std::vector<std::string> names = {"t_s"};
  std::vector<ResultView> columns = {result["force"]["t_s"]};
  for (std::size_t c = 0; c < loads.size(); ++c) {
    names.push_back("roller_" + std::to_string(c) + "_N");
    columns.push_back(loads[c]);
  }
  return WriteCsv(names, columns);
}

}  // namespace

RouteImpl MakeForceProfileRoute() {
  RouteImpl r;
  r.info.name = "force-profile";
  r.info.path = "/v1/force-profile";
  r.info.summary =
      "Bearing force over time with localized defects: spectra, envelope spectrum, labelled peaks";
  r.info.main_plot = "spectrum";
  r.info.request_schema = ForceProfileSchema();
  r.info.example_request = {{"speed_rpm", 750},
                            {"defects",
                             {{{"race", "outer"},
                               {"position_deg", 270},
                               {"semi_axis_a_mm", 10},
                               {"semi_axis_b_mm", 5},
                               {"depth_mm", 0.05}}}}};
  r.trimmable = ForceProfileTrimmable();
  r.complete = CompleteForceProfile;
  r.compute = ComputeForceProfile;
  r.plots = {{"spectrum", SpectrumFigure},
             {"force", ForceFigure},
             {"envelope_spectrum", EnvelopeSpectrumFigure},
             {"roller_loads", RollerLoadsFigure}};
  r.tables = {{"force", ForceCsv},
              {"spectrum", SpectrumCsv},
              {"envelope_spectrum", EnvelopeSpectrumCsv},
              {"peaks", PeaksTableCsv},
              {"roller_loads", RollerLoadsCsv, "roller_loads"}};
  return r;
}

}  // namespace srblab::api::internal
