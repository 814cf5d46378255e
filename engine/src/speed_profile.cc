#include "srblab/engine/speed_profile.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "srblab/engine/errors.h"

namespace srblab::engine {

void ValidateSpeedPoints(const std::vector<SpeedPoint>& points) {
  if (points.empty() || points.size() > static_cast<size_t>(kMaxSpeedPoints)) {
    RefuseParameter("points", static_cast<double>(points.size()),
                    "a speed profile needs 1 to " + std::to_string(kMaxSpeedPoints) + " points");
  }
  for (size_t k = 0; k < points.size(); ++k) {
    const double t = points[k].time;
    if (!(std::isfinite(t) && t >= 0)) {
      RefuseParameter(IndexedName("points", k) + ".time", t, "must be finite and >= 0, in s");
    }
    if (k > 0 && !(t > points[k - 1].time)) {
      RefuseParameter(IndexedName("points", k) + ".time", t,
                      "must come after the previous point's time, in s");
    }
    if (!std::isfinite(points[k].speed)) {
      RefuseParameter(IndexedName("points", k) + ".speed", points[k].speed,
                      "must be finite, in rad/s");
    }
  }
}

SpeedProfile::SpeedProfile(std::vector<SpeedPoint> points) : points_(std::move(points)) {
  ValidateSpeedPoints(points_);
  angle_.resize(points_.size());
  // θ(t_0): the speed holds ω_0 before the first point.
  angle_[0] = points_[0].speed * points_[0].time;
  for (size_t k = 1; k < points_.size(); ++k) {
    angle_[k] = angle_[k - 1] + 0.5 * (points_[k - 1].speed + points_[k].speed) *
                                    (points_[k].time - points_[k - 1].time);
  }
}

SpeedProfile SpeedProfile::Ramp(double start_speed, double end_speed, double duration) {
  RequireParameter(std::isfinite(duration) && duration > 0, "duration", duration,
                   "must be positive and finite, in s");
  return SpeedProfile({{0, start_speed}, {duration, end_speed}});
}

int SpeedProfile::SegmentOf(double t) const {
  if (!(t >= points_[0].time)) return -1;
  const auto it = std::upper_bound(points_.begin(), points_.end(), t,
                                   [](double v, const SpeedPoint& p) { return v < p.time; });
  return static_cast<int>(it - points_.begin()) - 1;
}

double SpeedProfile::SpeedAt(double t) const {
  const int k = SegmentOf(t);
  const int last = static_cast<int>(points_.size()) - 1;
  if (k < 0) return points_[0].speed;
  if (k >= last) return points_[last].speed;
  const SpeedPoint& a = points_[k];
  const SpeedPoint& b = points_[k + 1];
  return a.speed + (b.speed - a.speed) * (t - a.time) / (b.time - a.time);
}

double SpeedProfile::AccelerationAt(double t) const {
  const int k = SegmentOf(t);
  if (k < 0 || k >= static_cast<int>(points_.size()) - 1) return 0;
  const SpeedPoint& a = points_[k];
  const SpeedPoint& b = points_[k + 1];
  return (b.speed - a.speed) / (b.time - a.time);
}

double SpeedProfile::AngleAt(double t) const {
  const int k = SegmentOf(t);
  const int last = static_cast<int>(points_.size()) - 1;
  if (k < 0) return points_[0].speed * t;
  const double dt = t - points_[k].time;
  if (k >= last) return angle_[last] + points_[last].speed * dt;
  const SpeedPoint& a = points_[k];
  const SpeedPoint& b = points_[k + 1];
  return angle_[k] + a.speed * dt + (b.speed - a.speed) * dt * dt / (2 * (b.time - a.time));
}

double SpeedProfile::MinSpeed(double t0, double t1) const {
  double v = std::min(SpeedAt(t0), SpeedAt(t1));
  for (const SpeedPoint& p : points_) {
    if (p.time > t0 && p.time < t1) v = std::min(v, p.speed);
  }
  return v;
}

double SpeedProfile::MeanSpeed(double t0, double t1) const {
  return (AngleAt(t1) - AngleAt(t0)) / (t1 - t0);
}

double SpeedProfile::MaxSpeed(double t0, double t1) const {
  double v = std::max(SpeedAt(t0), SpeedAt(t1));
  for (const SpeedPoint& p : points_) {
    if (p.time > t0 && p.time < t1) v = std::max(v, p.speed);
  }
  return v;
}

}  // namespace srblab::engine
