// Computed order tracking (docs/SIGNALS.md §2): a record taken at a
// varying shaft speed resampled to uniform shaft angle, so that a fault at a fixed multiple of
// the shaft speed (an order: BPFO / f_R, BPFI / f_R, ...) is one line in the order spectrum,
// where the plain spectrum smears it over the speed range (Fyfe & Munck 1997, MSSP 11(2);
// Borghesani et al. 2013, MSSP 38(1) for the envelope order spectrum).
//
// The shaft angle θ(t_i) at every sample comes from a speed profile (its closed-form integral,
// speed_profile.h) or from a once-per-revolution tachometer: its pulses at t_k are θ = 2π k,
// joined by a monotone cubic (Fritsch & Carlson 1980) so that the speed is continuous.
#pragma once

#include <span>
#include <vector>

#include "srblab/engine/speed_profile.h"

namespace srblab::engine {

// Fewest tachometer pulses (revolutions + 1) an angle is built from.
inline constexpr int kMinTachometerPulses = 3;

// Times (s) of a once-per-revolution tachometer's pulses: upward crossings of the level halfway
// between the channel's 5th and 95th percentiles, re-armed only after the signal falls below a
// quarter of that range (hysteresis against noise), each placed between its two samples by linear
// interpolation.
// @throws InvalidParameter ("tachometer") for a channel without kMinTachometerPulses pulses or
//   with a non-finite sample; ("sample_rate") for a rate not positive and finite.
std::vector<double> FindTachometerPulses(std::span<const double> tachometer, double sample_rate);

// θ(t_i), t_i = i / sample_rate, i < samples, from pulse times (strictly increasing): 2π k at
// pulse k, the monotone cubic between pulses (end slopes exact on a linear run-up), straight
// lines at the end knots' slopes beyond them.
// @throws InvalidParameter ("tachometer") for fewer than kMinTachometerPulses pulses or times
//   that do not increase.
std::vector<double> ShaftAngleFromPulses(std::span<const double> pulse_times, int samples,
                                         double sample_rate);

// θ(t_i) = profile.AngleAt(start_time + t_i), in rad.
std::vector<double> ShaftAngleFromProfile(const SpeedProfile& profile, int samples,
                                          double sample_rate, double start_time = 0);

// Most samples an angle-domain record may have (64 MB of doubles).
inline constexpr long kMaxAngleSamples = 8'000'000;

// A signal resampled to uniform shaft angle: samples[k] at θ_0 + 2π k / samples_per_revolution.
struct AngleDomainSignal {
  std::vector<double> samples;
  double samples_per_revolution = 0;
  double revolutions = 0;  // (θ_end − θ_0) / 2π of the record
};

// Resamples x (sampled uniformly over the record at x_rate, Hz, from t = 0) to uniform shaft
// angle, the angle of each x sample interpolated from shaft_angle (one value per record sample at
// record_rate) and the signal linearly between its samples at the times the target angles are
// reached. x must be band-limited well under the target rate (the caller's anti-aliasing).
AngleDomainSignal ResampleToAngle(std::span<const double> x, double x_rate,
                                  std::span<const double> shaft_angle, double record_rate,
                                  double samples_per_revolution);

}  // namespace srblab::engine
