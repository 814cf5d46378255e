#include "srblab/engine/order_tracking.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "srblab/engine/diagnosis.h"
#include "srblab/engine/errors.h"
#include "srblab/engine/kinematics.h"

namespace srblab::engine {
namespace {

using std::numbers::pi;

// A run-up 600 → 1200 rpm (10 → 20 rev/s) over a 2 s record at 20 kHz: 30 revolutions.
constexpr double kFs = 20000, kDuration = 2.0;
constexpr int kN = static_cast<int>(kFs * kDuration);
constexpr double kF0 = 10, kF1 = 20;  // shaft speed at the ends, in rev/s

// θ(t) = 2π (f0 t + (f1 − f0) t² / 2T), the ramp's closed-form angle.
double RampAngle(double t) { return 2 * pi * (kF0 * t + (kF1 - kF0) * t * t / (2 * kDuration)); }
// The time the ramp reaches angle θ: the root of the quadratic.
double RampTime(double theta) {
  const double a = pi * (kF1 - kF0) / kDuration, b = 2 * pi * kF0;
  return (-b + std::sqrt(b * b + 4 * a * theta)) / (2 * a);
}

// Impulses at a constant order (once every 1/order revolution) ring a 4 kHz resonance (damping
// ratio 0.05), with white noise of the impulses' power (SNR 0 dB).
std::vector<double> ConstantOrderRecord(double order, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  std::vector<double> x(kN, 0.0);
  const double wn = 2 * pi * 4000, zeta = 0.05, wd = wn * std::sqrt(1 - zeta * zeta);
  const int ring = static_cast<int>(8 / (zeta * wn) * kFs);
  for (int k = 1;; ++k) {
    const double t0 = RampTime(2 * pi * k / order);
    if (t0 >= kDuration) break;
    const int i0 = static_cast<int>(std::ceil(t0 * kFs));
    for (int j = 0; j < ring && i0 + j < kN; ++j) {
      const double t = i0 + j - t0 * kFs;
      x[i0 + j] += std::exp(-zeta * wn * t / kFs) * std::sin(wd * t / kFs);
    }
  }
  double power = 0;
  for (double v : x) power += v * v / kN;
  for (double& v : x) v += std::sqrt(power) * normal(rng);
  return x;
}

// Largest amplitude in [lo, hi] of the spectrum's axis, and the count of bins at or above half
// of it there (the line's width in bins).
struct Line {
  double height = 0, position = 0;
  int width_bins = 0;
};
Line LineIn(const Spectrum& s, double lo, double hi) {
  Line l;
  for (size_t k = 0; k < s.amplitude.size(); ++k) {
    if (s.frequency_hz[k] >= lo && s.frequency_hz[k] <= hi && s.amplitude[k] > l.height) {
      l.height = s.amplitude[k];
      l.position = s.frequency_hz[k];
    }
  }
  for (size_t k = 0; k < s.amplitude.size(); ++k) {
    if (s.frequency_hz[k] >= lo && s.frequency_hz[k] <= hi && s.amplitude[k] >= 0.5 * l.height) {
      ++l.width_bins;
    }
  }
  return l;
}

TEST(OrderTracking, RunUpOuterRaceFaultIsOneSharpOrderLineWhereTheSpectrumSmears) {
  const BearingGeometry g;
  const CharacteristicFrequencies unit = CalcCharacteristicFrequencies(g, {.inner = 2 * pi});
  const double order = unit.bpfo_hz;  // BPFO / f_R
  DiagnosisSpec spec;
  spec.signal = ConstantOrderRecord(order, 7);
  spec.sample_rate = kFs;
  spec.frequencies = CalcCharacteristicFrequencies(g, {.inner = 2 * pi * 0.5 * (kF0 + kF1)});
  spec.shaft_angle.resize(kN);
  for (int i = 0; i < kN; ++i) spec.shaft_angle[i] = RampAngle(i / kFs);
  const Diagnosis d = DiagnoseSignal(spec);
  ASSERT_TRUE(d.orders.has_value());
  const OrderDiagnosis& o = *d.orders;
  EXPECT_EQ(o.verdict, Verdict::kOuterRace) << o.summary;
  EXPECT_EQ(d.verdict, Verdict::kOuterRace);
  const FaultFamily& outer = *std::find_if(o.families.begin(), o.families.end(), [](const auto& f) {
    return f.type == FaultType::kOuterRace;
  });
  // The found order to a tenth of the order spectrum's bin (1/30 order), refined over harmonics.
  EXPECT_NEAR(outer.found_hz, order, 0.1 / o.revolutions);
  EXPECT_NEAR(o.revolutions, 30, 0.01);
  EXPECT_NEAR(o.min_shaft_hz, kF0, 0.01);
  EXPECT_NEAR(o.max_shaft_hz, kF1, 0.01);

  // The plain SES sweeps BPFO from order·f0 to order·f1: Δf T = order (f1 − f0) T ≈ 158 bins of
  // 0.5 Hz. By Parseval a line of amplitude A spread evenly over M bins has amplitude ≈ A/√M
  // per bin, and about M of its bins stand at or above half of that. In orders the same line
  // fills one Hann main lobe: at most 3 bins reach half its height (−6 dB width 2 bins).
  const double spread_bins = order * (kF1 - kF0) * kDuration;
  const Line hz = LineIn(d.envelope_spectrum, 0.97 * order * kF0, 1.03 * order * kF1);
  const Line orders = LineIn(o.envelope_spectrum, 0.97 * order, 1.03 * order);
  EXPECT_NEAR(orders.position, order, 1.0 / o.revolutions);
  EXPECT_LE(orders.width_bins, 3);
  // Smeared: at least a quarter of the swept bins stand at half the highest (the sweep is not
  // flat: the impulses' rate doubles while their envelope stays the same).
  EXPECT_GE(hz.width_bins, spread_bins / 4);
  // Height: the sharp line stands at least √M / 4 above the smeared one (a factor 4 for the
  // uneven sweep and the envelope's area per impulse changing with speed).
  EXPECT_GT(orders.height / hz.height, std::sqrt(spread_bins) / 4);
  // Width over height, the sharpness, improves by at least their product.
  const double sharpness_gain = (hz.width_bins / hz.height) / (orders.width_bins / orders.height);
  EXPECT_GT(sharpness_gain, spread_bins / 4 / 3 * std::sqrt(spread_bins) / 4);
}

TEST(OrderTracking, TachometerPulsesGiveTheShaftAngle) {
  // One pulse per revolution: high for the first tenth of each turn, edges at θ = 2π k.
  std::vector<double> tach(kN);
  for (int i = 0; i < kN; ++i) {
    const double turns = RampAngle(i / kFs) / (2 * pi);
    tach[i] = turns - std::floor(turns) < 0.1 ? 5.0 : 0.0;
  }
  const std::vector<double> pulses = FindTachometerPulses(tach, kFs);
  // t = 0 is no upward crossing and turn 30 falls at the record's end: turns 1..29.
  ASSERT_EQ(pulses.size(), 29u);
  // A step between two samples is placed at the crossing of the line joining them: within one
  // sample of the true edge.
  for (size_t k = 0; k < pulses.size(); ++k) {
    EXPECT_NEAR(pulses[k], RampTime(2 * pi * (k + 1)), 1 / kFs) << k;
  }
  const std::vector<double> angle = ShaftAngleFromPulses(pulses, kN, kFs);
  // θ from pulses counts from the first pulse: θ_true − 2π. Pulse timing errs by one sample,
  // ω_max / f_s = 2π 20 / 20000 = 6.3 mrad; the monotone cubic on a quadratic errs far less.
  const double tolerance = 2 * pi * kF1 / kFs;
  for (int i = static_cast<int>(pulses.front() * kFs) + 1; i < pulses.back() * kFs; i += 97) {
    EXPECT_NEAR(angle[i], RampAngle(i / kFs) - 2 * pi, tolerance) << i;
  }
}

TEST(OrderTracking, RefusesAnAngleThatDoesNotTurnNamingIt) {
  DiagnosisSpec spec;
  spec.signal = ConstantOrderRecord(5, 1);
  spec.sample_rate = kFs;
  spec.frequencies = CalcCharacteristicFrequencies(BearingGeometry{}, {.inner = 2 * pi * 15});
  spec.shaft_angle.assign(kN, 1.0);
  try {
    DiagnoseSignal(spec);
    FAIL() << "accepted";
  } catch (const InvalidParameter& e) {
    EXPECT_EQ(e.parameter(), "shaft_angle[1]");
  }
  spec.shaft_angle.resize(10);
  EXPECT_THROW(DiagnoseSignal(spec), InvalidParameter);
  EXPECT_THROW(FindTachometerPulses(std::vector<double>(1000, 1.0), kFs), InvalidParameter);
}

}  // namespace
}  // namespace srblab::engine
