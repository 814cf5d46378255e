#include "srblab/engine/order_tracking.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "srblab/engine/errors.h"

namespace srblab::engine {
namespace {

constexpr double kTurn = 2 * std::numbers::pi;
// The trigger level's percentiles: robust to a few spikes of noise on the pulse channel.
constexpr double kLowPercentile = 0.05, kHighPercentile = 0.95;
// Re-armed below low + kRearmFraction (high − low): noise smaller than a quarter of the pulse
// height cannot trigger twice on one edge.
constexpr double kRearmFraction = 0.25;

double Percentile(std::vector<double> v, double p) {
  const auto k = static_cast<std::ptrdiff_t>(p * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

// Fritsch–Carlson slope at an interior knot from the secants on either side (Fritsch & Butland's
// weighted harmonic mean): keeps the interpolant monotone; the secants here are all positive.
double MonotoneSlope(double h0, double s0, double h1, double s1) {
  const double w0 = 2 * h1 + h0, w1 = h1 + 2 * h0;
  return (w0 + w1) / (w0 / s0 + w1 / s1);
}

// End slope from the two secants nearest the end, the three-point formula exact on a quadratic
// (a linear run-up), limited so the interpolant stays monotone (Moler, "Numerical Computing with
// MATLAB", §3.4, pchip's end condition).
double EndSlope(double h0, double s0, double h1, double s1) {
  const double d = ((2 * h0 + h1) * s0 - h0 * s1) / (h0 + h1);
  if (!(d > 0)) return 0;
  return std::min(d, 3 * s0);
}

}  // namespace

std::vector<double> FindTachometerPulses(std::span<const double> tachometer, double sample_rate) {
  RequireParameter(std::isfinite(sample_rate) && sample_rate > 0, "sample_rate", sample_rate,
                   "must be positive and finite, in Hz");
  for (size_t i = 0; i < tachometer.size(); ++i) {
    if (!std::isfinite(tachometer[i])) {
      RefuseParameter(IndexedName("tachometer", i), tachometer[i], "must be finite");
    }
  }
  std::vector<double> pulses;
  if (tachometer.size() >= 2) {
    const std::vector<double> copy(tachometer.begin(), tachometer.end());
    const double low = Percentile(copy, kLowPercentile), high = Percentile(copy, kHighPercentile);
    const double level = 0.5 * (low + high), rearm = low + kRearmFraction * (high - low);
    bool armed = tachometer[0] < level;
    for (size_t i = 1; i < tachometer.size() && high > low; ++i) {
      if (tachometer[i] < rearm) armed = true;
      if (armed && tachometer[i - 1] < level && tachometer[i] >= level) {
        const double f = (level - tachometer[i - 1]) / (tachometer[i] - tachometer[i - 1]);
        pulses.push_back((static_cast<double>(i - 1) + f) / sample_rate);
        armed = false;
      }
    }
  }
  if (pulses.size() < static_cast<size_t>(kMinTachometerPulses)) {
    RefuseParameter("tachometer", static_cast<double>(pulses.size()),
                    "pulses found: a once-per-revolution channel needs at least " +
                        std::to_string(kMinTachometerPulses) +
                        " (upward crossings of the level halfway between its 5th and 95th "
                        "percentiles)");
  }
  return pulses;
}

std::vector<double> ShaftAngleFromPulses(std::span<const double> pulse_times, int samples,
                                         double sample_rate) {
  const int p = static_cast<int>(pulse_times.size());
  if (p < kMinTachometerPulses) {
    RefuseParameter("tachometer", p, "pulses: at least 3 are needed");
  }
  std::vector<double> secant(p - 1), slope(p);
  for (int k = 0; k + 1 < p; ++k) {
    const double h = pulse_times[k + 1] - pulse_times[k];
    if (!(h > 0)) RefuseParameter("tachometer", pulse_times[k + 1], "pulse times must increase");
    secant[k] = kTurn / h;
  }
  const auto gap = [&](int k) { return pulse_times[k + 1] - pulse_times[k]; };
  slope[0] = EndSlope(gap(0), secant[0], gap(1), secant[1]);
  slope[p - 1] = EndSlope(gap(p - 2), secant[p - 2], gap(p - 3), secant[p - 3]);
  for (int k = 1; k + 1 < p; ++k) {
    slope[k] = MonotoneSlope(pulse_times[k] - pulse_times[k - 1], secant[k - 1],
                             pulse_times[k + 1] - pulse_times[k], secant[k]);
  }
  std::vector<double> angle(samples);
  int k = 0;
  for (int i = 0; i < samples; ++i) {
    const double t = i / sample_rate;
    if (t < pulse_times[0]) {
      angle[i] = slope[0] * (t - pulse_times[0]);
      continue;
    }
    if (t >= pulse_times[p - 1]) {
      angle[i] = kTurn * (p - 1) + slope[p - 1] * (t - pulse_times[p - 1]);
      continue;
    }
    while (t >= pulse_times[k + 1]) ++k;
    // Cubic Hermite on [t_k, t_{k+1}] through 2πk and 2π(k+1) with the knots' slopes.
    const double h = pulse_times[k + 1] - pulse_times[k], s = (t - pulse_times[k]) / h;
    const double h00 = (1 + 2 * s) * (1 - s) * (1 - s), h10 = s * (1 - s) * (1 - s);
    const double h01 = s * s * (3 - 2 * s), h11 = s * s * (s - 1);
    angle[i] =
        kTurn * k * h00 + h * slope[k] * h10 + kTurn * (k + 1) * h01 + h * slope[k + 1] * h11;
  }
  return angle;
}

std::vector<double> ShaftAngleFromProfile(const SpeedProfile& profile, int samples,
                                          double sample_rate, double start_time) {
  std::vector<double> angle(samples);
  for (int i = 0; i < samples; ++i) angle[i] = profile.AngleAt(start_time + i / sample_rate);
  return angle;
}

AngleDomainSignal ResampleToAngle(std::span<const double> x, double x_rate,
                                  std::span<const double> shaft_angle, double record_rate,
                                  double samples_per_revolution) {
  const int n = static_cast<int>(shaft_angle.size());
  // θ at time t: linear between the record's samples (the angle is smooth on their scale).
  auto angle_at = [&](double t) {
    const double u = std::clamp(t * record_rate, 0.0, n - 1.0);
    const int i = std::min(static_cast<int>(u), n - 2);
    return shaft_angle[i] + (u - i) * (shaft_angle[i + 1] - shaft_angle[i]);
  };
  AngleDomainSignal out;
  out.samples_per_revolution = samples_per_revolution;
  const double t_end = (x.size() - 1) / x_rate;
  const double theta0 = angle_at(0), theta_end = angle_at(t_end);
  out.revolutions = (theta_end - theta0) / kTurn;
  const double step = kTurn / samples_per_revolution;
  const long count = static_cast<long>(std::floor((theta_end - theta0) / step)) + 1;
  out.samples.reserve(count);
  size_t j = 0;
  double a0 = theta0, a1 = angle_at(1 / x_rate);
  for (long k = 0; k < count; ++k) {
    const double target = theta0 + k * step;
    while (a1 < target && j + 2 < x.size()) {
      ++j;
      a0 = a1;
      a1 = angle_at((j + 1) / x_rate);
    }
    const double f = a1 > a0 ? std::clamp((target - a0) / (a1 - a0), 0.0, 1.0) : 0.0;
    out.samples.push_back(x[j] + f * (x[j + 1] - x[j]));
  }
  return out;
}

}  // namespace srblab::engine
