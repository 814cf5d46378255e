// What an accelerometer on the bearing housing records (docs/SIGNALS.md, "Sensor model"): the
// bearing force (or a housing motion) passed through the structure between the bearing and the
// sensor, plus shaft harmonics and sensor noise.
//
// Structure: either a sum of structural modes, each a second-order band-pass
//   H_k(s) = G_k · 2ζ_k ω_k s / (s² + 2ζ_k ω_k s + ω_k²),   |H_k(jω_k)| = G_k,
// (a mode of natural frequency ω_k and damping ratio ζ_k seen through its velocity, so a static
// load gives no output, as on a real accelerometer), discretised with the bilinear transform
// prewarped at ω_k: s = K (1 − z⁻¹)/(1 + z⁻¹), K = ω_k / tan(ω_k T/2), which maps the analogue
// response at Ω = K tan(ωT/2) to the digital one at ω exactly, so the peak gain and frequency
// are kept and nothing aliases (Oppenheim and Schafer, Discrete-Time Signal Processing, §7.2);
// or a measured frequency response table H(f) (magnitude, phase), linearly interpolated between
// its points and zero outside them, applied to the record's DFT (a circular convolution: the
// record is treated as one period).
// The input's mean is removed first (the structure blocks DC; without it the filters would ring
// at the start with the step from rest to the static load).
// Shaft harmonics: Σ A_m cos(2π m f_shaft t + φ_m). Noise: white Gaussian of standard deviation
// σ = RMS(clean) · 10^(−SNR/20), from a seeded 64-bit Mersenne Twister and Box–Muller, so a
// seed gives the same samples on every platform.
#pragma once

#include <complex>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace srblab::engine {

struct StructuralMode {
  double frequency = 3000;      // f_k, natural frequency, in Hz
  double damping_ratio = 0.05;  // ζ_k, 0 < ζ < 1
  double peak_gain = 1;         // G_k: output per input unit at f_k (m/s² per N for a force)
};

// A measured frequency response: H(f_i) = magnitude_i · e^{j phase_i}, f ascending.
struct FrequencyResponseTable {
  std::vector<double> frequency;  // in Hz, strictly ascending, ≥ 2 points
  std::vector<double> magnitude;  // output per input unit, ≥ 0
  std::vector<double> phase;      // in rad (unwrapped: it is interpolated linearly)
};

struct ShaftHarmonic {
  int order = 1;         // m: multiple of the shaft frequency
  double amplitude = 0;  // A_m, in the output unit (m/s²)
  double phase = 0;      // φ_m, in rad
};

struct SensorSpec {
  std::vector<double> input;          // bearing force (N) or housing acceleration (m/s²), at f_s
  double sample_rate = 0;             // f_s, in Hz
  std::vector<StructuralMode> modes;  // summed; ignored when frf is set
  std::optional<FrequencyResponseTable> frf;  // replaces the modes
  double shaft_frequency = 0;                 // f_shaft, in Hz
  std::vector<ShaftHarmonic> shaft_harmonics;
  std::optional<double> snr_db;  // noise relative to the clean signal; none: no noise
  std::uint64_t seed = 0;        // of the noise
};

struct SensorSignal {
  std::vector<double> output;  // the sensor's signal, in m/s²
  double clean_rms = 0;        // RMS of the noiseless signal (structure + harmonics)
  double noise_sigma = 0;      // σ of the added noise (0 without snr_db)
};

// Continuous H_k(j 2π f) of a mode (the closed form the discretisation is tested against).
std::complex<double> ModeFrequencyResponse(const StructuralMode& mode, double frequency_hz);

// H(f) of a table: linear in magnitude and phase between points, 0 outside [f_0, f_last].
std::complex<double> InterpolateFrequencyResponse(const FrequencyResponseTable& table,
                                                  double frequency_hz);

// One mode's response to x (zero initial state), bilinear transform prewarped at the mode.
// @throws InvalidParameter ("frequency_hz" not in (0, f_s/2), "damping_ratio" not in (0, 1)).
std::vector<double> FilterThroughMode(std::span<const double> x, double sample_rate,
                                      const StructuralMode& mode);

// x through the table's H(f) via the DFT of the whole record (see the header comment).
// @throws InvalidParameter ("frf") for a table that is not ascending, finite and non-negative.
std::vector<double> FilterThroughTable(std::span<const double> x, double sample_rate,
                                       const FrequencyResponseTable& table);

// n samples of N(0, σ²) from `seed` (deterministic across platforms).
std::vector<double> GaussianNoise(std::size_t n, double sigma, std::uint64_t seed);

// The sensor signal of the spec (see the header comment).
// @throws InvalidParameter naming the field: fewer than 2 input samples, non-finite input,
//   sample_rate not positive, no mode and no table, a mode or table as above, a harmonic order
//   below 1 or non-finite amplitude/phase, snr_db not finite.
SensorSignal CalcSensorSignal(const SensorSpec& spec);

}  // namespace srblab::engine
