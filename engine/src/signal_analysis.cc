#include "srblab/engine/signal_analysis.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "srblab/engine/errors.h"

namespace srblab::engine {
namespace {

// Peaks under 3 bins are the 0 Hz line's Hann main lobe (± 2 bins; slow drifts of the record or
// its envelope), not lines of the machine: the fault families skip them too.
constexpr double kMinPeakBins = 3;

// The peaks of a spectrum from kMinPeakBins up, labelled on the found fundamentals.
std::vector<Peak> LabelledPeaks(const Spectrum& s, const CharacteristicFrequencies& kinematic,
                                PeakOptions options) {
  options.min_frequency_hz = std::max(options.min_frequency_hz, kMinPeakBins * s.resolution_hz);
  return FindPeaks(s, kinematic, options);
}

SignalStatistics CalcStatistics(const std::vector<double>& x) {
  double mean = 0, m2 = 0, m4 = 0, peak = 0;
  for (double v : x) mean += v;
  mean /= x.size();
  for (double v : x) {
    const double d = v - mean;
    m2 += d * d;
    m4 += d * d * d * d;
    peak = std::max(peak, std::abs(d));
  }
  m2 /= x.size();
  m4 /= x.size();
  SignalStatistics s;
  s.mean = mean;
  s.rms = std::sqrt(m2);
  s.peak = peak;
  if (s.rms > 0) s.crest_factor = peak / s.rms;
  if (m2 > 0) s.kurtosis = m4 / (m2 * m2);
  return s;
}

}  // namespace

EnvelopeBand ResolveEnvelopeBand(const EnvelopeBandSpec& band, const CharacteristicFrequencies& f,
                                 double sample_rate) {
  const EnvelopeBand out{
      .low_hz = band.low_hz.value_or(
          std::min(kEnvelopeLowOverBpfi * f.bpfi_hz, kEnvelopeLowMaxOverSampleRate * sample_rate)),
      .high_hz = band.high_hz.value_or(kEnvelopeHighOverSampleRate * sample_rate)};
  if (!(out.low_hz < out.high_hz)) {
    std::ostringstream value;
    value << "[" << out.low_hz << ", " << out.high_hz << "] Hz";
    RefuseParameter("envelope", value.str(),
                    "the envelope band is empty at this sample rate (an edge not given defaults "
                    "to min(10 BPFI, fs/4) and 0.45 fs)");
  }
  return out;
}

SignalAnalysis AnalyzeSignal(const SignalAnalysisSpec& spec) {
  SignalAnalysis out;
  const double fs = spec.sample_rate;
  RingSpeeds speeds = spec.speeds;
  if (spec.shaft_angle.size() >= 2) {
    const double n = static_cast<double>(spec.shaft_angle.size());
    speeds.inner =
        speeds.outer + (spec.shaft_angle.back() - spec.shaft_angle.front()) * fs / (n - 1);
  }
  out.frequencies = CalcCharacteristicFrequencies(spec.bearing, speeds);
  out.spectrum = CalcAmplitudeSpectrum(spec.signal, fs, spec.window);
  out.statistics = CalcStatistics(spec.signal);
  DiagnosisSpec diagnosis{.signal = spec.signal,
                          .sample_rate = fs,
                          .frequencies = out.frequencies,
                          .band = spec.band,
                          .prewhitening = spec.prewhitening,
                          .slip_band = spec.slip_band,
                          .shaft_angle = spec.shaft_angle,
                          .geometry = spec.bearing};
  out.diagnosis = DiagnoseSignal(diagnosis);
  out.found_frequencies = FoundFrequencies(out.diagnosis, out.frequencies);
  PeakOptions peaks = spec.peaks;
  peaks.found = out.found_frequencies;
  out.peaks = LabelledPeaks(out.spectrum, out.frequencies, peaks);
  out.envelope_peaks = LabelledPeaks(out.diagnosis.envelope_spectrum, out.frequencies, peaks);
  return out;
}

}  // namespace srblab::engine
