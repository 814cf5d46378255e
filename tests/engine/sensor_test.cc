// The sensor model (engine/sensor.h): each mode's bilinear discretisation against the closed-form
// frequency and impulse responses of the continuous mode, the measured-FRF table against its
// interpolation written out, the noise's SNR and seed, the shaft harmonics, the refusals.
#include "srblab/engine/sensor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include "srblab/engine/errors.h"

namespace srblab::engine {
namespace {

constexpr double kPi = std::numbers::pi;

// Discrete-time frequency response Σ h[n] e^{−jωn} of the filter's impulse response, truncated
// where h has decayed below double rounding.
std::complex<double> DigitalResponse(const std::vector<double>& h, double f, double fs) {
  std::complex<double> sum = 0;
  for (std::size_t n = 0; n < h.size(); ++n) {
    sum += h[n] * std::polar(1.0, -2 * kPi * f / fs * static_cast<double>(n));
  }
  return sum;
}

std::vector<double> Impulse(std::size_t n) {
  std::vector<double> x(n, 0.0);
  x[0] = 1;
  return x;
}

double Rms(const std::vector<double>& x) {
  double s = 0;
  for (double v : x) s += v * v;
  return std::sqrt(s / static_cast<double>(x.size()));
}

// 3 kHz, ζ = 0.05 at 20 kHz: e^{−ζωT} per sample, 8000 samples decay to e^{−377}.
const StructuralMode kMode{.frequency = 3000, .damping_ratio = 0.05, .peak_gain = 2.5};
constexpr double kFs = 20000;
constexpr std::size_t kDecayed = 8000;
// Rounding of a few thousand summed terms of order 1.
constexpr double kSumTolerance = 1e-10;

TEST(StructuralMode, DigitalResponseAtTheModeIsItsPeakGainExactly) {
  const std::vector<double> h = FilterThroughMode(Impulse(kDecayed), kFs, kMode);
  const std::complex<double> at_mode = DigitalResponse(h, kMode.frequency, kFs);
  EXPECT_NEAR(at_mode.real(), kMode.peak_gain, kSumTolerance);
  EXPECT_NEAR(at_mode.imag(), 0, kSumTolerance);
  EXPECT_NEAR(std::abs(DigitalResponse(h, 0, kFs)), 0, kSumTolerance);  // no DC: a band-pass
}

// The bilinear map: the digital response at f is the analogue one at the prewarped frequency
// Ω/2π = K tan(πf/f_s)/2π with K = ω_k / tan(ω_k T/2); below f_s/10 that is within 5 % of f.
TEST(StructuralMode, DigitalResponseIsTheAnalogueOneAtThePrewarpedFrequency) {
  const std::vector<double> h = FilterThroughMode(Impulse(kDecayed), kFs, kMode);
  const double k = 2 * kPi * kMode.frequency / std::tan(kPi * kMode.frequency / kFs);
  for (double f : {50.0, 700.0, 2500.0, 3100.0, 6000.0, 9500.0}) {
    const double warped = k * std::tan(kPi * f / kFs) / (2 * kPi);
    const std::complex<double> d = DigitalResponse(h, f, kFs);
    const std::complex<double> a = ModeFrequencyResponse(kMode, warped);
    EXPECT_NEAR(d.real(), a.real(), kSumTolerance) << f;
    EXPECT_NEAR(d.imag(), a.imag(), kSumTolerance) << f;
  }
}

// The continuous impulse response of G 2ζω s/(s² + 2ζω s + ω²):
//   h(t) = G 2ζω e^{−ζωt} [cos ω_d t − ζ/√(1−ζ²) sin ω_d t],  ω_d = ω√(1−ζ²).
// The bilinear filter's response to a unit sample is T·h(nT) (trapezoidal integration) to
// O((ωT)²): at f = 500 Hz, f_s = 100 kHz, (ωT)² = 1e-3.
TEST(StructuralMode, ImpulseResponseFollowsTheClosedFormOfTheContinuousMode) {
  const StructuralMode mode{.frequency = 500, .damping_ratio = 0.02, .peak_gain = 1};
  constexpr double fs = 100000;
  const std::size_t n = 20000;  // 100 ms, six time constants 1/(ζω)
  const std::vector<double> y = FilterThroughMode(Impulse(n), fs, mode);
  const double w = 2 * kPi * mode.frequency, z = mode.damping_ratio, wd = w * std::sqrt(1 - z * z);
  double peak = 0, worst = 0;
  for (std::size_t i = 1; i < n; ++i) {
    const double t = static_cast<double>(i) / fs;
    const double h = 2 * z * w * std::exp(-z * w * t) *
                     (std::cos(wd * t) - z / std::sqrt(1 - z * z) * std::sin(wd * t));
    peak = std::max(peak, std::abs(h / fs));
    worst = std::max(worst, std::abs(y[i] - h / fs));
  }
  // Observed 1.6e-4 of the peak (the O((ωT)²) phase drift over fifty periods); bound ~10× that.
  constexpr double kRelativeTolerance = 2e-3;
  EXPECT_LT(worst, kRelativeTolerance * peak);
}

TEST(StructuralMode, RefusesAModeAtOrAboveNyquistAndADampingOutsideZeroToOne) {
  const std::vector<double> x = Impulse(16);
  EXPECT_THROW(FilterThroughMode(x, kFs, {.frequency = 10000}), InvalidParameter);
  EXPECT_THROW(FilterThroughMode(x, kFs, {.frequency = 1000, .damping_ratio = 1}),
               InvalidParameter);
  EXPECT_THROW(FilterThroughMode(x, kFs, {.frequency = 1000, .damping_ratio = 0}),
               InvalidParameter);
}

const FrequencyResponseTable kTable{
    .frequency = {100, 1000, 3000}, .magnitude = {0.5, 2.0, 1.0}, .phase = {0, -kPi / 2, -kPi}};

TEST(FrequencyResponseTable, InterpolatesLinearlyInMagnitudeAndPhaseAndIsZeroOutside) {
  const std::complex<double> mid = InterpolateFrequencyResponse(kTable, 2000);
  EXPECT_NEAR(std::abs(mid), 1.5, 1e-15);
  EXPECT_NEAR(std::arg(mid), -0.75 * kPi, 1e-15);
  EXPECT_NEAR(std::abs(InterpolateFrequencyResponse(kTable, 100)), 0.5, 1e-15);
  EXPECT_NEAR(std::abs(InterpolateFrequencyResponse(kTable, 3000)), 1.0, 1e-15);
  EXPECT_EQ(InterpolateFrequencyResponse(kTable, 99.9), std::complex<double>(0));
  EXPECT_EQ(InterpolateFrequencyResponse(kTable, 3000.1), std::complex<double>(0));
}

// A tone on a DFT bin comes out as |H| cos(ωt + ∠H) exactly; a tone outside the table vanishes.
TEST(FrequencyResponseTable, ATonePassesWithTheInterpolatedGainAndPhase) {
  constexpr int n = 2000;  // 10 Hz bins at 20 kHz
  constexpr double f = 550, f_out = 5000;
  std::vector<double> x(n);
  for (int i = 0; i < n; ++i) {
    x[i] = std::cos(2 * kPi * f * i / kFs) + std::cos(2 * kPi * f_out * i / kFs);
  }
  const std::vector<double> y = FilterThroughTable(x, kFs, kTable);
  const double u = (f - 100) / 900, magnitude = 0.5 + 1.5 * u, phase = -kPi / 2 * u;
  constexpr double kTolerance = 1e-12;  // FFT rounding over 2000 points
  for (int i = 0; i < n; ++i) {
    EXPECT_NEAR(y[i], magnitude * std::cos(2 * kPi * f * i / kFs + phase), kTolerance) << i;
  }
}

TEST(FrequencyResponseTable, RefusesADescendingFrequency) {
  FrequencyResponseTable t = kTable;
  t.frequency[2] = 500;
  EXPECT_THROW(FilterThroughTable(Impulse(16), kFs, t), InvalidParameter);
}

TEST(SensorNoise, HasTheSetSnrAndTheSameSamplesForTheSameSeed) {
  SensorSpec spec;
  spec.sample_rate = kFs;
  spec.input.resize(20000);
  for (std::size_t i = 0; i < spec.input.size(); ++i) spec.input[i] = std::sin(0.37 * i);
  spec.modes = {kMode};
  spec.snr_db = 6;
  spec.seed = 42;
  const SensorSignal noisy = CalcSensorSignal(spec);
  spec.snr_db.reset();
  const SensorSignal clean = CalcSensorSignal(spec);
  EXPECT_EQ(noisy.clean_rms, clean.clean_rms);
  std::vector<double> noise(clean.output.size());
  for (std::size_t i = 0; i < noise.size(); ++i) noise[i] = noisy.output[i] - clean.output[i];
  const double snr = 20 * std::log10(clean.clean_rms / Rms(noise));
  // The sample variance of n Gaussian values has relative standard deviation √(2/n) = 1 % for
  // n = 20 000, 0.043 dB of SNR; five of them.
  constexpr double kSnrToleranceDb = 5 * 10 * std::log10(1 + 0.01);
  EXPECT_NEAR(snr, 6, kSnrToleranceDb);
  spec.snr_db = 6;
  EXPECT_EQ(CalcSensorSignal(spec).output, noisy.output);
  spec.seed = 43;
  EXPECT_NE(CalcSensorSignal(spec).output, noisy.output);
}

TEST(SensorNoise, IsZeroMeanWithTheGivenSigma) {
  const std::vector<double> v = GaussianNoise(100001, 3, 7);
  double mean = 0;
  for (double x : v) mean += x;
  mean /= static_cast<double>(v.size());
  // Standard error of the mean σ/√n ≈ 0.0095, of σ ≈ σ/√(2n) ≈ 0.0067; five of each.
  EXPECT_NEAR(mean, 0, 5 * 3 / std::sqrt(1e5));
  EXPECT_NEAR(Rms(v), 3, 5 * 3 / std::sqrt(2e5));
}

// A constant input (a static load) gives no structural output: the sensor sees the harmonics.
TEST(ShaftHarmonics, AreAddedAtMultiplesOfTheShaftFrequency) {
  SensorSpec spec;
  spec.sample_rate = kFs;
  spec.input.assign(1000, 5000.0);
  spec.modes = {kMode};
  spec.shaft_frequency = 12.5;
  spec.shaft_harmonics = {{.order = 1, .amplitude = 0.2, .phase = 0.3},
                          {.order = 3, .amplitude = 0.05, .phase = 0}};
  const SensorSignal s = CalcSensorSignal(spec);
  for (std::size_t i = 0; i < s.output.size(); i += 97) {
    const double t = static_cast<double>(i) / kFs;
    const double expected =
        0.2 * std::cos(2 * kPi * 12.5 * t + 0.3) + 0.05 * std::cos(2 * kPi * 37.5 * t);
    EXPECT_NEAR(s.output[i], expected, 1e-12) << i;
  }
}

TEST(SensorSignal, RefusesNoStructureNamingModes) {
  SensorSpec spec;
  spec.sample_rate = kFs;
  spec.input.assign(16, 1.0);
  try {
    CalcSensorSignal(spec);
    FAIL();
  } catch (const InvalidParameter& e) {
    EXPECT_EQ(e.parameter(), "modes");
  }
  spec.modes = {{.frequency = 12000}};
  try {
    CalcSensorSignal(spec);
    FAIL();
  } catch (const InvalidParameter& e) {
    EXPECT_EQ(e.parameter(), "modes[0].frequency");
  }
}

}  // namespace
}  // namespace srblab::engine
