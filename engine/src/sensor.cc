#include "srblab/engine/sensor.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include "internal/fftw_plans.h"
#include "srblab/engine/errors.h"

namespace srblab::engine {

namespace {

using internal::FftwBuffer;

constexpr double kTwoPi = 2 * std::numbers::pi;

void ValidateMode(const StructuralMode& mode, double sample_rate) {
  RequireParameter(
      std::isfinite(mode.frequency) && mode.frequency > 0 && mode.frequency < 0.5 * sample_rate,
      "frequency", mode.frequency, "must lie in (0, sample_rate/2) Hz");
  RequireParameter(
      std::isfinite(mode.damping_ratio) && mode.damping_ratio > 0 && mode.damping_ratio < 1,
      "damping_ratio", mode.damping_ratio, "must lie in (0, 1)");
  RequireParameter(std::isfinite(mode.peak_gain), "peak_gain", mode.peak_gain, "must be finite");
}

void ValidateTable(const FrequencyResponseTable& t) {
  const std::size_t n = t.frequency.size();
  RequireParameter(n >= 2 && t.magnitude.size() == n && t.phase.size() == n, "frf",
                   static_cast<double>(n),
                   "needs at least 2 points and as many magnitudes and phases as frequencies");
  for (std::size_t i = 0; i < n; ++i) {
    const bool ascending = i == 0 || t.frequency[i] > t.frequency[i - 1];
    if (!(std::isfinite(t.frequency[i]) && t.frequency[i] >= 0 && ascending)) {
      RefuseParameter(IndexedName("frf.frequency", i), t.frequency[i],
                      "must be finite, non-negative and strictly ascending, in Hz");
    }
    if (!(std::isfinite(t.magnitude[i]) && t.magnitude[i] >= 0)) {
      RefuseParameter(IndexedName("frf.magnitude", i), t.magnitude[i],
                      "must be finite and non-negative");
    }
    if (!std::isfinite(t.phase[i])) {
      RefuseParameter(IndexedName("frf.phase", i), t.phase[i], "must be finite, in rad");
    }
  }
}

std::vector<double> WithoutMean(std::span<const double> x) {
  double mean = 0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(x.size());
  std::vector<double> out(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) out[i] = x[i] - mean;
  return out;
}

double Rms(const std::vector<double>& x) {
  double sum = 0;
  for (double v : x) sum += v * v;
  return std::sqrt(sum / static_cast<double>(x.size()));
}

// The structure's response to the (mean-free) input: the table, or the modes summed.
std::vector<double> StructureResponse(const SensorSpec& spec) {
  const std::vector<double> x = WithoutMean(spec.input);
  if (spec.frf) return FilterThroughTable(x, spec.sample_rate, *spec.frf);
  std::vector<double> y(x.size(), 0.0);
  for (std::size_t k = 0; k < spec.modes.size(); ++k) {
    try {
      const std::vector<double> yk = FilterThroughMode(x, spec.sample_rate, spec.modes[k]);
      for (std::size_t i = 0; i < y.size(); ++i) y[i] += yk[i];
    } catch (const InvalidParameter& e) {
      throw e.Within(IndexedName("modes", k));
    }
  }
  return y;
}

void AddShaftHarmonics(const SensorSpec& spec, std::vector<double>& y) {
  for (std::size_t k = 0; k < spec.shaft_harmonics.size(); ++k) {
    const ShaftHarmonic& h = spec.shaft_harmonics[k];
    if (!(h.order >= 1 && std::isfinite(h.amplitude) && std::isfinite(h.phase))) {
      RefuseParameter(IndexedName("shaft_harmonics", k), static_cast<double>(h.order),
                      "needs order >= 1 and a finite amplitude and phase");
    }
    const double w = kTwoPi * h.order * spec.shaft_frequency / spec.sample_rate;
    for (std::size_t i = 0; i < y.size(); ++i) {
      y[i] += h.amplitude * std::cos(w * static_cast<double>(i) + h.phase);
    }
  }
}

}  // namespace

std::complex<double> ModeFrequencyResponse(const StructuralMode& mode, double frequency_hz) {
  const std::complex<double> s(0, kTwoPi * frequency_hz);
  const double w = kTwoPi * mode.frequency, z = mode.damping_ratio;
  return mode.peak_gain * 2 * z * w * s / (s * s + 2 * z * w * s + w * w);
}

std::complex<double> InterpolateFrequencyResponse(const FrequencyResponseTable& table,
                                                  double frequency_hz) {
  const std::vector<double>& f = table.frequency;
  if (!(frequency_hz >= f.front() && frequency_hz <= f.back())) return 0;
  const auto hi = std::upper_bound(f.begin(), f.end(), frequency_hz);
  const std::size_t j = hi == f.end() ? f.size() - 1 : static_cast<std::size_t>(hi - f.begin());
  const std::size_t i = j - 1;
  const double u = (frequency_hz - f[i]) / (f[j] - f[i]);
  const double magnitude = table.magnitude[i] + u * (table.magnitude[j] - table.magnitude[i]);
  const double phase = table.phase[i] + u * (table.phase[j] - table.phase[i]);
  return std::polar(magnitude, phase);
}

std::vector<double> FilterThroughMode(std::span<const double> x, double sample_rate,
                                      const StructuralMode& mode) {
  ValidateMode(mode, sample_rate);
  const double w = kTwoPi * mode.frequency, z = mode.damping_ratio;
  const double k = w / std::tan(0.5 * w / sample_rate);  // prewarped at the mode
  // H(s) = G 2ζω s / (s² + 2ζω s + ω²) with s = K (1 − z⁻¹)/(1 + z⁻¹), times (1 + z⁻¹)²:
  const double a0 = k * k + 2 * z * w * k + w * w;
  const double a1 = (2 * w * w - 2 * k * k) / a0;
  const double a2 = (k * k - 2 * z * w * k + w * w) / a0;
  const double b0 = mode.peak_gain * 2 * z * w * k / a0;  // b1 = 0, b2 = −b0
  std::vector<double> y(x.size());
  double x1 = 0, x2 = 0, y1 = 0, y2 = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double yi = b0 * (x[i] - x2) - a1 * y1 - a2 * y2;
    x2 = x1;
    x1 = x[i];
    y2 = y1;
    y1 = yi;
    y[i] = yi;
  }
  return y;
}

std::vector<double> FilterThroughTable(std::span<const double> x, double sample_rate,
                                       const FrequencyResponseTable& table) {
  ValidateTable(table);
  const int n = static_cast<int>(x.size());
  auto in = FftwBuffer<double>(n);
  auto half = FftwBuffer<fftw_complex>(n / 2 + 1);
  std::copy(x.begin(), x.end(), in.get());
  fftw_execute_dft_r2c(internal::RealForwardPlan(n), in.get(), half.get());
  // The whole Hermitian spectrum for the complex backward plan the engine keeps.
  auto full = FftwBuffer<fftw_complex>(n);
  auto out = FftwBuffer<fftw_complex>(n);
  for (int k = 0; k <= n / 2; ++k) {
    const std::complex<double> h = InterpolateFrequencyResponse(table, k * sample_rate / n);
    const std::complex<double> v = h * std::complex<double>(half[k][0], half[k][1]);
    full[k][0] = v.real();
    full[k][1] = v.imag();
    if (k > 0 && k < n - k) {
      full[n - k][0] = v.real();
      full[n - k][1] = -v.imag();
    }
  }
  if (n % 2 == 0) full[n / 2][1] = 0;  // the Nyquist bin of a real signal is real
  fftw_execute_dft(internal::ComplexBackwardPlan(n), full.get(), out.get());
  std::vector<double> y(x.size());
  for (int i = 0; i < n; ++i) y[i] = out[i][0] / n;
  return y;
}

std::vector<double> GaussianNoise(std::size_t n, double sigma, std::uint64_t seed) {
  // std::normal_distribution differs between standard libraries; Box–Muller on the fully
  // specified mt19937_64 does not.
  std::mt19937_64 rng(seed);
  constexpr double kUnit = 1.0 / 9007199254740992.0;  // 2⁻⁵³
  std::vector<double> out(n);
  for (std::size_t i = 0; i < n; i += 2) {
    const double u1 = (static_cast<double>(rng() >> 11) + 1) * kUnit;  // (0, 1]
    const double u2 = static_cast<double>(rng() >> 11) * kUnit;        // [0, 1)
    const double r = sigma * std::sqrt(-2 * std::log(u1));
    out[i] = r * std::cos(kTwoPi * u2);
    if (i + 1 < n) out[i + 1] = r * std::sin(kTwoPi * u2);
  }
  return out;
}

SensorSignal CalcSensorSignal(const SensorSpec& spec) {
  RequireParameter(std::isfinite(spec.sample_rate) && spec.sample_rate > 0, "sample_rate",
                   spec.sample_rate, "must be positive and finite, in Hz");
  RequireParameter(spec.input.size() >= 2, "input", static_cast<double>(spec.input.size()),
                   "needs at least 2 samples");
  for (std::size_t i = 0; i < spec.input.size(); ++i) {
    if (!std::isfinite(spec.input[i])) {
      RefuseParameter(IndexedName("input", i), spec.input[i], "must be finite");
    }
  }
  RequireParameter(spec.frf || !spec.modes.empty(), "modes", 0,
                   "give at least one structural mode or a frequency response table");
  RequireParameter(std::isfinite(spec.shaft_frequency), "shaft_frequency", spec.shaft_frequency,
                   "must be finite, in Hz");
  SensorSignal out;
  out.output = StructureResponse(spec);
  AddShaftHarmonics(spec, out.output);
  out.clean_rms = Rms(out.output);
  if (spec.snr_db) {
    RequireParameter(std::isfinite(*spec.snr_db), "snr_db", *spec.snr_db, "must be finite, in dB");
    out.noise_sigma = out.clean_rms * std::pow(10.0, -*spec.snr_db / 20);
    const std::vector<double> noise = GaussianNoise(out.output.size(), out.noise_sigma, spec.seed);
    for (std::size_t i = 0; i < noise.size(); ++i) out.output[i] += noise[i];
  }
  return out;
}

}  // namespace srblab::engine
