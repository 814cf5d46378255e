// A shaft speed that varies over time: a run-up, a coast-down or a measured speed trace
// (docs/SIGNALS.md §1).
//
// The speed is linear between the points (t_k, ω_k); before the first point it is ω_0, after the
// last it holds ω_last. Its angle θ(t) = ∫₀ᵗ ω dt' is integrated in closed form per segment:
//   θ(t) = θ_k + ω_k δ + (ω_{k+1} − ω_k) δ² / (2 (t_{k+1} − t_k)),  δ = t − t_k,
// so a ramp's angle is exact to rounding and a constant profile turns ω t.
#pragma once

#include <string>
#include <vector>

namespace srblab::engine {

struct SpeedPoint {
  double time = 0;   // t_k, in s
  double speed = 0;  // ω_k, in rad/s
};

// Most points a profile may have (a measured trace at 1 kHz over 100 s).
inline constexpr int kMaxSpeedPoints = 100'000;

// @throws InvalidParameter naming the field ("points", "points[k].time", "points[k].speed"):
//   no point or more than kMaxSpeedPoints, a time that is negative, not finite or not strictly
//   after the previous one, a speed that is not finite.
void ValidateSpeedPoints(const std::vector<SpeedPoint>& points);

class SpeedProfile {
 public:
  // @throws InvalidParameter as ValidateSpeedPoints.
  explicit SpeedProfile(std::vector<SpeedPoint> points);
  // A linear ramp from start to end speed (rad/s) over duration (s), then holding the end speed.
  static SpeedProfile Ramp(double start_speed, double end_speed, double duration);

  double SpeedAt(double t) const;               // ω(t), in rad/s
  double AccelerationAt(double t) const;        // dω/dt, in rad/s² (0 outside the points)
  double AngleAt(double t) const;               // θ(t) = ∫₀ᵗ ω dt', in rad
  double MinSpeed(double t0, double t1) const;  // least ω on [t0, t1], in rad/s
  double MaxSpeed(double t0, double t1) const;  // largest ω on [t0, t1], in rad/s
  // Mean ω over [t0, t1], (θ(t1) − θ(t0)) / (t1 − t0), in rad/s.
  double MeanSpeed(double t0, double t1) const;
  const std::vector<SpeedPoint>& points() const { return points_; }

 private:
  // Index k of the segment [t_k, t_{k+1}) holding t, −1 before the first point, last after.
  int SegmentOf(double t) const;

  std::vector<SpeedPoint> points_;
  std::vector<double> angle_;  // θ(t_k)
};

}  // namespace srblab::engine
