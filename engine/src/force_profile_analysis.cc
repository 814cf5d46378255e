#include "srblab/engine/force_profile_analysis.h"

#include <span>

namespace srblab::engine {
namespace {

std::span<const double> AsSpan(const Eigen::ArrayXd& a) {
  return std::span<const double>(a.data(), a.size());
}

RollerLoads CalcRollersAtStart(const ForceProfileSpec& spec, const Eigen::Vector3d& e) {
  const BearingForceModel model(spec.bearing, spec.speeds);
  RollerLoads rollers;
  model.CalcForce(e, PoseAtTime(spec.bearing.geometry, spec.speeds, 0), &rollers);
  return rollers;
}

}  // namespace

ForceProfileAnalysis AnalyzeForceProfile(const ForceProfileAnalysisSpec& spec,
                                         const ProgressCallback& progress) {
  ForceProfileAnalysis out;
  ProgressCallback profile_progress;
  if (progress) {
    profile_progress = [&](double f) { return progress(kProfileShareOfAnalysis * f); };
  }
  out.profile = CalcForceProfile(spec.profile, profile_progress);
  if (out.profile.cancelled) return out;
  const ForceProfile& p = out.profile;
  const double fs = p.sample_rate;
  out.spectra = {.x = CalcAmplitudeSpectrum(AsSpan(p.fx), fs, spec.window),
                 .y = CalcAmplitudeSpectrum(AsSpan(p.fy), fs, spec.window),
                 .z = CalcAmplitudeSpectrum(AsSpan(p.fz), fs, spec.window)};
  // A slipping bearing's lines sit at its realised frequencies, so its peaks are named there.
  out.peaks = FindPeaks(out.spectra.y, p.realised_frequencies, spec.peaks);
  if (spec.envelope) {
    const EnvelopeBand band = ResolveEnvelopeBand(*spec.envelope, p.realised_frequencies, fs);
    out.envelope_band = band;
    out.envelope_spectrum =
        CalcEnvelopeSpectrum(AsSpan(p.fy), fs, band.low_hz, band.high_hz, spec.window);
    out.envelope_peaks = FindPeaks(out.envelope_spectrum, p.realised_frequencies, spec.peaks);
  }
  out.rollers_at_start = CalcRollersAtStart(spec.profile, p.displacement);
  if (progress) progress(1.0);
  return out;
}

}  // namespace srblab::engine
