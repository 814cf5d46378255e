#include "srblab/engine/transient_analysis.h"

#include <cmath>
#include <span>

namespace srblab::engine {
namespace {

std::span<const double> AsSpan(const Eigen::ArrayXd& a) {
  return std::span<const double>(a.data(), a.size());
}

// Root mean square about the mean; 0 for an empty signal.
double Rms(const Eigen::ArrayXd& a) {
  return a.size() ? std::sqrt((a - a.mean()).square().mean()) : 0.0;
}

BearingResponseAnalysis AnalyzeBearing(const TransientAnalysisSpec& spec, const BearingResponse& b,
                                       const BearingSetup& setup, double sample_rate) {
  BearingResponseAnalysis out;
  const BearingGeometry& geometry = setup.geometry;
  const TransientSpec& t = spec.transient;
  RingSpeeds speeds{.inner = t.speed, .outer = 0};
  if (t.speed_profile) {  // the frequencies at the recorded window's mean speed
    speeds.inner =
        (t.speed_profile->AngleAt(t.run_in + t.duration) - t.speed_profile->AngleAt(t.run_in)) /
        t.duration;
  }
  out.frequencies = CalcCharacteristicFrequencies(geometry, speeds);
  // The same walk the integration ran on (one seed, one grid), read over the recorded window.
  const BearingMotion motion(geometry, speeds, setup.cage_slip, t.run_in + t.duration,
                             t.speed_profile);
  out.cage_speed = motion.CageSpeedOver(t.run_in, t.run_in + t.duration);
  out.realised_frequencies = setup.cage_slip.IsActive()
                                 ? CalcFrequenciesAtCageSpeed(geometry, speeds, out.cage_speed.mean)
                                 : out.frequencies;
  out.clearance = CalcOperatingClearance(geometry, setup.mounting,
                                         CalcContactStiffness(geometry, setup.contact_model));
  const CharacteristicFrequencies& f = out.realised_frequencies;
  out.mean_displacement = {b.displacement.x.mean(), b.displacement.y.mean(),
                           b.displacement.z.mean()};
  out.mean_force = {b.force.x.mean(), b.force.y.mean(), b.force.z.mean()};
  out.rms_displacement = {Rms(b.displacement.x), Rms(b.displacement.y)};
  out.rms_acceleration = {Rms(b.acceleration.x), Rms(b.acceleration.y)};
  const Eigen::ArrayXd displacement_y = b.displacement.y * spec.displacement_spectrum_scale;
  out.displacement_y = CalcAmplitudeSpectrum(AsSpan(displacement_y), sample_rate, spec.window);
  out.acceleration_y = CalcAmplitudeSpectrum(AsSpan(b.acceleration.y), sample_rate, spec.window);
  out.force_y = CalcAmplitudeSpectrum(AsSpan(b.force.y), sample_rate, spec.window);
  out.envelope_band = ResolveEnvelopeBand({}, f, sample_rate);
  out.envelope_acceleration_y =
      CalcEnvelopeSpectrum(AsSpan(b.acceleration.y), sample_rate, out.envelope_band.low_hz,
                           out.envelope_band.high_hz, spec.window);
  out.displacement_peaks = FindPeaks(out.displacement_y, f, spec.peaks);
  out.acceleration_peaks = FindPeaks(out.acceleration_y, f, spec.peaks);
  out.force_peaks = FindPeaks(out.force_y, f, spec.peaks);
  out.envelope_peaks = FindPeaks(out.envelope_acceleration_y, f, spec.peaks);
  return out;
}

}  // namespace

TransientAnalysis AnalyzeTransient(const TransientAnalysisSpec& spec,
                                   const TransientOptions& options) {
  TransientOptions integration = options;
  if (options.progress) {
    integration.progress = [&](double f) { options.progress(kIntegrationShareOfAnalysis * f); };
  }
  TransientAnalysis out;
  out.response = SimulateTransient(spec.transient, integration);
  const TransientSummary& summary = out.response.summary;
  out.cancelled = summary.termination == TransientTermination::kCancelled;
  if (!summary.IsSolutionUsable()) return out;
  // Post-processing a long record takes seconds: a cancel (or shutdown) is honoured here too.
  const double post_share = (1 - kIntegrationShareOfAnalysis) / out.bearings.size();
  for (std::size_t k = 0; k < out.bearings.size(); ++k) {
    if (options.cancel_requested && options.cancel_requested()) {
      out.cancelled = true;
      return out;
    }
    out.bearings[k] = AnalyzeBearing(spec, out.response.bearings[k],
                                     spec.transient.bearings[k].setup, out.response.sample_rate);
    if (options.progress) options.progress(kIntegrationShareOfAnalysis + post_share * (k + 1));
  }
  return out;
}

}  // namespace srblab::engine
