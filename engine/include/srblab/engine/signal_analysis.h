// Analysis of one sampled signal against a bearing's fault frequencies, docs/MODEL.md §6 and
// docs/DIAGNOSIS.md: the envelope band a simulated bearing signal is demodulated in (force
// profiles, transients), and the whole analysis of a measured signal (AnalyzeSignal: condition
// indicators, spectrum, the diagnosis, and peaks labelled on the fundamentals it found).
//
// Envelope band (when not given): from 10 × BPFI, above the defect's harmonic family that
// modulates, but at most a quarter of the sample rate, up to 45 % of the sample rate, below
// Nyquist and clear of the anti-alias edge.
//
// Condition indicators of x_i (n samples, mean x̄): RMS = sqrt(Σ(x_i − x̄)²/n), peak = max|x_i − x̄|,
// crest factor = peak / RMS, kurtosis = (Σ(x_i − x̄)⁴/n) / RMS⁴ (3 for Gaussian noise, larger for
// the impulses of a spall).
#pragma once

#include <optional>
#include <vector>

#include "srblab/engine/bearing.h"
#include "srblab/engine/diagnosis.h"
#include "srblab/engine/kinematics.h"
#include "srblab/engine/spectrum.h"

namespace srblab::engine {

// The band of an envelope spectrum as asked for: either edge may be left to its default.
struct EnvelopeBandSpec {
  std::optional<double> low_hz;   // in Hz
  std::optional<double> high_hz;  // in Hz
};

struct EnvelopeBand {
  double low_hz = 0;   // in Hz
  double high_hz = 0;  // in Hz
};

// Envelope band default: low edge 10 × BPFI, capped at a quarter of the sample rate; high edge
// 45 % of the sample rate (see the header comment).
inline constexpr double kEnvelopeLowOverBpfi = 10;
inline constexpr double kEnvelopeLowMaxOverSampleRate = 0.25;
inline constexpr double kEnvelopeHighOverSampleRate = 0.45;

// The band with its defaults filled for a signal at sample_rate (Hz).
// @throws InvalidParameter("envelope", ...) when the band is empty (low ≥ high).
EnvelopeBand ResolveEnvelopeBand(const EnvelopeBandSpec& band,
                                 const CharacteristicFrequencies& frequencies, double sample_rate);

struct SignalAnalysisSpec {
  std::vector<double> signal;  // samples, in the signal's unit
  double sample_rate = 0;      // in Hz
  BearingGeometry bearing;
  RingSpeeds speeds;              // in rad/s
  Window window = Window::kHann;  // of the amplitude spectrum
  // The diagnosis (diagnosis.h): demodulation band override (else the kurtogram's), the
  // prewhitening, and the slip band searched around each kinematic fundamental (a fraction).
  std::optional<FrequencyBand> band;
  std::optional<Prewhitening> prewhitening;  // empty: every prewhitening is a candidate
  double slip_band = 0.03;
  // The shaft's angle θ(t_i) at every sample (rad), for order tracking (diagnosis.h); empty:
  // none. Given, the inner ring's speed is the record's mean, (θ_end − θ_0) / T, relative to
  // the outer ring's speeds.outer.
  std::vector<double> shaft_angle;
  // Peak search in the spectrum and in the squared envelope spectrum; `found` is ignored: the
  // labels are built on the diagnosis's found fundamentals.
  PeakOptions peaks;
};

struct SignalStatistics {
  double mean = 0;                     // x̄, in the signal's unit
  double rms = 0;                      // of x − x̄
  double peak = 0;                     // max |x − x̄|
  std::optional<double> crest_factor;  // peak / RMS; empty for a constant signal
  std::optional<double> kurtosis;      // empty for a constant signal
};

struct SignalAnalysis {
  CharacteristicFrequencies frequencies;  // kinematic, at the record's speed
  // The labels' fundamentals: the kinematic ones with the found (slipped) fundamental of each
  // family that stands clear, and the fitted shaft frequency (FoundFrequencies).
  CharacteristicFrequencies found_frequencies;
  SignalStatistics statistics;
  Spectrum spectrum;
  Diagnosis diagnosis;               // its envelope_spectrum is the SES of its band
  std::vector<Peak> peaks;           // of the spectrum
  std::vector<Peak> envelope_peaks;  // of the diagnosis's squared envelope spectrum
};

// Analyses a measured signal: statistics, amplitude spectrum, DiagnoseSignal, and the peaks of
// both spectra from their 3rd bin up (below is the 0 Hz line's Hann lobe), labelled on the
// found fundamentals.
// @throws InvalidParameter as CalcAmplitudeSpectrum ("signal", "sample_rate") and DiagnoseSignal
//   ("band", "slip_band", "frequencies"); std::invalid_argument for a record DiagnoseSignal
//   cannot take (under kMinDiagnosisSamples).
SignalAnalysis AnalyzeSignal(const SignalAnalysisSpec& spec);

}  // namespace srblab::engine
