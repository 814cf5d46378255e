// POST /v1/signal: the acceleration a sensor on the bearing housing records (docs/SIGNALS.md,
// "Sensor model"): an inline force profile's bearing force, or a stored force-profile or
// transient run's channel, through structural modes or a measured FRF, plus shaft harmonics and
// seeded sensor noise; its spectrum and envelope spectrum with labelled peaks. The result feeds
// POST /v1/diagnose by its run id (source: {run_id}).
#include <cmath>

#include "internal/convert.h"
#include "internal/figures.h"
#include "internal/routes.h"
#include "internal/sensor_json.h"
#include "internal/signal_source.h"
#include "internal/spectra_json.h"
#include "srblab/engine/signal_analysis.h"

namespace srblab::api::internal {

using nlohmann::json;

namespace {

const std::vector<std::string> kTrimmable = {"signal", "spectrum", "envelope_spectrum"};
constexpr int kMaxPeaks = 12;

json RouteSchema() {
  json schema = SignalSchema();
  schema["properties"]["include"] = IncludeFieldSchema(kTrimmable);
  return schema;
}

std::optional<json> PrepareSignal(const json& body, const RunLookup& runs) {
  if (!body.is_object()) return std::nullopt;
  const int inputs = static_cast<int>(body.contains("force_profile")) +
                     static_cast<int>(body.contains("source")) +
                     static_cast<int>(body.contains("signal"));
  if (inputs == 0) {
    throw ApiError(400, "missing_field",
                   "force_profile: is required: give a force-profile request inline, a stored "
                   "force-profile or transient run as source: {run_id, channel}, or a signal",
                   "force_profile");
  }
  if (inputs > 1) {
    throw ApiError(400, "conflicting_fields", "give one input: force_profile, source or signal",
                   "force_profile");
  }
  return ResolveSignalSource(body, runs);
}

json ComputeSignal(const json& request, const JobControl& control) {
  const SimulatedSensor s = SimulateSensor(request, [&](double fraction) {
    if (control.progress) control.progress(fraction);
    return !(control.cancelled && control.cancelled());
  });
  const std::vector<double>& y = s.sensor.output;
  const double fs = s.sample_rate;
  const engine::CharacteristicFrequencies frequencies =
      engine::CalcCharacteristicFrequencies(s.bearing, s.speeds);
  const engine::Spectrum spectrum = engine::CalcAmplitudeSpectrum(y, fs, engine::Window::kHann);
  const engine::EnvelopeBand band = engine::ResolveEnvelopeBand({}, frequencies, fs);
  const engine::Spectrum envelope =
      engine::CalcEnvelopeSpectrum(y, fs, band.low_hz, band.high_hz, engine::Window::kHann);
  const engine::PeakOptions peaks{.max_peaks = kMaxPeaks};
  json t = json::array();
  for (std::size_t i = 0; i < y.size(); ++i) t.push_back(i / fs);
  json out = {
      {"bearing", s.bearing.name},
      {"speed_rpm",
       (request.contains("force_profile") ? request["force_profile"] : request)["speed_rpm"]},
      {"sample_rate_hz", fs},
      {"samples", y.size()},
      {"duration_s", y.size() / fs},
      {"input_unit", s.input_unit},
      {"signal_unit", "m/s^2"},
      {"frequencies", FrequenciesToJson(frequencies)},
      {"clean_rms_m_per_s2", s.sensor.clean_rms},
      {"noise_rms_m_per_s2", s.sensor.noise_sigma},
      {"signal", {{"t_s", t}, {"acceleration_m_per_s2", y}}},
      {"spectrum",
       {{"window", "hann"},
        {"resolution_hz", spectrum.resolution_hz},
        {"f_hz", spectrum.frequency_hz},
        {"amplitude_m_per_s2", spectrum.amplitude}}},
      {"envelope_spectrum",
       {{"band_low_hz", band.low_hz},
        {"band_high_hz", band.high_hz},
        {"resolution_hz", envelope.resolution_hz},
        {"f_hz", envelope.frequency_hz},
        {"amplitude_m_per_s2", envelope.amplitude}}},
      {"peaks", PeaksToJson(engine::FindPeaks(spectrum, frequencies, peaks), "amplitude_m_per_s2")},
      {"envelope_peaks",
       PeaksToJson(engine::FindPeaks(envelope, frequencies, peaks), "amplitude_m_per_s2")}};
  if (request.contains("snr_db")) out["snr_db"] = request["snr_db"];
  if (request.contains("source")) out["source"] = request["source"];
  return out;
}

// --- Plots and tables -------------------------------------------------------------------------

std::string Who(const ResultView& result) {
  return result["bearing"].String() + ", " + RpmLabel(result["speed_rpm"]);
}

render::Figure SignalFigure(const ResultView& result) {
  render::Figure fig;
  fig.title = "Housing acceleration, " + Who(result);
  const ResultView s = result["signal"];
  fig.panels.push_back(TimePanel("", s["t_s"], s["acceleration_m_per_s2"], "Acceleration (m/s²)"));
  return fig;
}

render::Figure SpectrumFigure(const ResultView& result) {
  render::Figure fig;
  fig.title = "Spectrum of the housing acceleration, " + Who(result);
  const ResultView s = result["spectrum"], frequencies = result["frequencies"];
  fig.panels.push_back(SpectrumPanel("", s["f_hz"], s["amplitude_m_per_s2"], "Amplitude (m/s²)",
                                     frequencies, result["peaks"], "m/s²",
                                     s["f_hz"][s["f_hz"].size() - 1].Number()));
  return fig;
}

render::Figure EnvelopeSpectrumFigure(const ResultView& result) {
  render::Figure fig;
  const ResultView s = result["envelope_spectrum"], frequencies = result["frequencies"];
  fig.title = "Envelope spectrum of the housing acceleration, " + Who(result);
  fig.panels.push_back(SpectrumPanel(
      "", s["f_hz"], s["amplitude_m_per_s2"], "Envelope amplitude (m/s²)", frequencies,
      result["envelope_peaks"], "m/s²", DefaultSpectrumMax(frequencies, s["f_hz"])));
  return fig;
}

std::string SignalCsv(const ResultView& result) {
  const ResultView s = result["signal"];
  return WriteCsv({"t_s", "acceleration_m_per_s2"}, {s["t_s"], s["acceleration_m_per_s2"]});
}

std::string SpectrumCsv(const ResultView& result) {
  const ResultView s = result["spectrum"];
  return WriteCsv({"f_hz", "amplitude_m_per_s2"}, {s["f_hz"], s["amplitude_m_per_s2"]});
}

std::string EnvelopeSpectrumCsv(const ResultView& result) {
  const ResultView s = result["envelope_spectrum"];
  return WriteCsv({"f_hz", "amplitude_m_per_s2"}, {s["f_hz"], s["amplitude_m_per_s2"]});
}

std::string PeaksTableCsv(const ResultView& result) {
  return PeaksCsv(result["peaks"], "amplitude_m_per_s2");
}

ResultView Acceleration(const ResultView& result) {
  return result["signal"]["acceleration_m_per_s2"];
}

json ExampleRequest() {
  return {{"force_profile",
           {{"speed_rpm", 750},
            {"defects",
             {{{"race", "outer"},
               {"position_deg", 270},
               {"semi_axis_a_mm", 10},
               {"semi_axis_b_mm", 5},
               {"depth_mm", 0.05}}}}}},
          {"modes", {{{"frequency_hz", 3000}, {"damping_ratio", 0.05}, {"peak_gain", 1}}}},
          {"snr_db", 10},
          {"seed", 1}};
}

}  // namespace

RouteImpl MakeSignalRoute() {
  RouteImpl r;
  r.info.name = "signal";
  r.info.path = "/v1/signal";
  r.info.summary =
      "What a housing accelerometer records: the bearing force through structural modes or an "
      "FRF, shaft harmonics, seeded noise; spectra; WAV/CSV; feeds diagnose by run id";
  r.info.main_plot = "spectrum";
  r.info.request_schema = RouteSchema();
  r.info.example_request = ExampleRequest();
  r.trimmable = kTrimmable;
  r.prepare = PrepareSignal;
  r.complete = CompleteSignal;
  r.compute = ComputeSignal;
  r.plots = {{"spectrum", SpectrumFigure},
             {"signal", SignalFigure},
             {"envelope_spectrum", EnvelopeSpectrumFigure}};
  r.tables = {{"signal", SignalCsv},
              {"spectrum", SpectrumCsv},
              {"envelope_spectrum", EnvelopeSpectrumCsv},
              {"peaks", PeaksTableCsv}};
  r.audio = {{"signal", Acceleration, "m/s^2"}};
  return r;
}

}  // namespace srblab::api::internal
