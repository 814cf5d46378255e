#include "srblab/engine/kinematics.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <utility>

#include "srblab/engine/errors.h"

namespace srblab::engine {

double CalcCageSpeed(const BearingGeometry& g, const RingSpeeds& speeds) {
  const double gamma = Gamma(g);
  return 0.5 * (speeds.inner * (1 - gamma) + speeds.outer * (1 + gamma));
}

CharacteristicFrequencies CalcCharacteristicFrequencies(const BearingGeometry& g,
                                                        const RingSpeeds& speeds) {
  const double gamma = Gamma(g);
  const double n = g.rollers_per_row;
  CharacteristicFrequencies f;
  f.shaft_hz = std::abs(speeds.inner - speeds.outer) / (2 * std::numbers::pi);
  f.ftf_hz = 0.5 * f.shaft_hz * (1 - gamma);
  f.bpfo_hz = 0.5 * n * f.shaft_hz * (1 - gamma);
  f.bpfi_hz = 0.5 * n * f.shaft_hz * (1 + gamma);
  f.bsf_hz = g.pitch_diameter / (2 * g.roller_diameter) * f.shaft_hz * (1 - gamma * gamma);
  return f;
}

namespace {

// A standard normal deviate from a 64-bit Mersenne Twister by Box–Muller, written out so that a
// seed gives the same walk with every standard library (std::normal_distribution's algorithm is
// the library's choice).
class NormalDeviates {
 public:
  explicit NormalDeviates(std::uint64_t seed) : engine_(seed) {}
  double Next() {
    constexpr double kUnit = 0x1.0p-53;  // 53 random bits → [0, 1)
    const double u1 = (static_cast<double>(engine_() >> 11) + 1) * kUnit;  // (0, 1]
    const double u2 = static_cast<double>(engine_() >> 11) * kUnit;
    return std::sqrt(-2 * std::log(u1)) * std::cos(2 * std::numbers::pi * u2);
  }

 private:
  std::mt19937_64 engine_;
};

}  // namespace

BearingPose PoseAtTime(const BearingGeometry& g, const RingSpeeds& speeds, double t) {
  return {.cage_angle = CalcCageSpeed(g, speeds) * t,
          .inner_ring_angle = speeds.inner * t,
          .outer_ring_angle = speeds.outer * t};
}

double CalcRollerSpinAngle(const BearingGeometry& g, const BearingPose& pose) {
  return OuterRollingRadius(g) / (0.5 * g.roller_diameter) *
         (pose.outer_ring_angle - pose.cage_angle);
}

namespace {

// Grid points of a walk over end_time (s), +1 for the end.
double SlipSteps(const CageSlip& slip, double end_time) {
  return std::ceil(std::max(0.0, end_time) /
                   (slip.correlation_time / kSlipStepsPerCorrelationTime)) +
         1;
}

}  // namespace

void ValidateCageSlip(const CageSlip& slip, double end_time) {
  RequireParameter(std::isfinite(slip.mean), "mean", slip.mean, "must be finite");
  RequireParameter(std::isfinite(slip.spread) && slip.spread >= 0, "spread", slip.spread,
                   "must be finite and >= 0");
  RequireParameter(std::isfinite(slip.correlation_time) && slip.correlation_time > 0,
                   "correlation_time", slip.correlation_time, "must be positive and finite, in s");
  RequireParameter(std::abs(slip.mean) + 4 * slip.spread <= kMaxSlip, "mean", slip.mean,
                   "with 4 times the spread must stay within 0.5: beyond, the cage slides");
  if (slip.spread > 0 && !(SlipSteps(slip, end_time) <= kMaxSlipSteps)) {
    RefuseParameter("correlation_time", slip.correlation_time,
                    "is too short for " + std::to_string(end_time) +
                        " s: the slip's walk would take more than " +
                        std::to_string(kMaxSlipSteps) + " steps of tau/16");
  }
}

BearingMotion::BearingMotion(const BearingGeometry& g, const RingSpeeds& speeds,
                             const CageSlip& slip, double end_time,
                             std::optional<SpeedProfile> inner_speed)
    : speeds_(speeds),
      inner_speed_(std::move(inner_speed)),
      gamma_(Gamma(g)),
      slip_mean_(slip.mean),
      kinematic_(CalcCageSpeed(g, speeds)) {
  ValidateCageSlip(slip, end_time);
  cage_speed_ = slip.mean == 0 ? kinematic_ : kinematic_ * (1 - slip.mean);
  if (slip.spread == 0) return;
  step_ = slip.correlation_time / kSlipStepsPerCorrelationTime;
  const double steps = SlipSteps(slip, end_time);
  // The exact update of the Ornstein–Uhlenbeck process over one step, from its stationary law.
  const double decay = std::exp(-step_ / slip.correlation_time);
  const double kick = std::sqrt(1 - decay * decay);
  NormalDeviates normal(slip.seed);
  const int n = static_cast<int>(steps) + 1;
  steps_.resize(n);
  step_angle_.resize(n);
  double x = normal.Next();
  for (int k = 0; k < n; ++k) {
    const double kinematic = inner_speed_ ? KinematicCageSpeedAt(k * step_) : kinematic_;
    steps_[k] = kinematic * (1 - slip.mean - slip.spread * x);
    x = decay * x + kick * normal.Next();
  }
  step_angle_[0] = 0;
  for (int k = 1; k < n; ++k) {
    step_angle_[k] = step_angle_[k - 1] + 0.5 * step_ * (steps_[k - 1] + steps_[k]);
  }
}

double BearingMotion::KinematicCageSpeedAt(double t) const {
  if (!inner_speed_) return kinematic_;
  return 0.5 * (inner_speed_->SpeedAt(t) * (1 - gamma_) + speeds_.outer * (1 + gamma_));
}

BearingPose BearingMotion::PoseOnProfile(double t) const {
  const double inner = inner_speed_->AngleAt(t);
  const double outer = speeds_.outer * t;
  const double cage = steps_.empty()
                          ? (1 - slip_mean_) * 0.5 * ((1 - gamma_) * inner + (1 + gamma_) * outer)
                          : CageAngleOnGrid(t);
  return {.cage_angle = cage, .inner_ring_angle = inner, .outer_ring_angle = outer};
}

double BearingMotion::CageAngleOnGrid(double t) const {
  const int last = static_cast<int>(steps_.size()) - 1;
  if (!(t > 0)) return steps_[0] * t;
  const int k = std::min(static_cast<int>(t / step_), last);
  const double dt = t - k * step_;
  if (k == last) return step_angle_[last] + steps_[last] * dt;
  // ω_c linear between grid points: θ = θ_k + ω_k δ + (ω_{k+1} − ω_k) δ² / (2 Δt).
  return step_angle_[k] + steps_[k] * dt + (steps_[k + 1] - steps_[k]) * dt * dt / (2 * step_);
}

double BearingMotion::CageSpeedAt(double t) const {
  if (steps_.empty())
    return inner_speed_ ? (1 - slip_mean_) * KinematicCageSpeedAt(t) : cage_speed_;
  const int last = static_cast<int>(steps_.size()) - 1;
  if (!(t > 0)) return steps_[0];
  const int k = std::min(static_cast<int>(t / step_), last);
  if (k == last) return steps_[last];
  const double f = (t - k * step_) / step_;
  return steps_[k] + f * (steps_[k + 1] - steps_[k]);
}

CageSpeedStatistics BearingMotion::CageSpeedOver(double t0, double t1) const {
  CageSpeedStatistics s;
  s.mean = (PoseAt(t1).cage_angle - PoseAt(t0).cage_angle) / (t1 - t0);
  if (steps_.empty()) return s;
  const int last = static_cast<int>(steps_.size()) - 1;
  const int first = std::clamp(static_cast<int>(std::ceil(t0 / step_)), 0, last);
  const int end = std::clamp(static_cast<int>(std::floor(t1 / step_)), first, last);
  double sum = 0, squares = 0;
  for (int k = first; k <= end; ++k) {
    sum += steps_[k];
    squares += steps_[k] * steps_[k];
  }
  const double n = end - first + 1;
  s.spread = std::sqrt(std::max(0.0, squares / n - (sum / n) * (sum / n)));
  return s;
}

CharacteristicFrequencies CalcFrequenciesAtCageSpeed(const BearingGeometry& g,
                                                     const RingSpeeds& speeds, double cage_speed) {
  constexpr double kTurn = 2 * std::numbers::pi;
  const double n = g.rollers_per_row;
  CharacteristicFrequencies f;
  f.shaft_hz = std::abs(speeds.inner - speeds.outer) / kTurn;
  f.ftf_hz = std::abs(cage_speed - speeds.outer) / kTurn;
  f.bpfo_hz = n * f.ftf_hz;
  f.bpfi_hz = n * std::abs(speeds.inner - cage_speed) / kTurn;
  f.bsf_hz = OuterRollingRadius(g) / (0.5 * g.roller_diameter) * f.ftf_hz;
  return f;
}

Eigen::ArrayXd CalcRollerAngles(const BearingGeometry& g, double cage_angle, double row_stagger,
                                double roller0_angle) {
  const int n = g.rollers_per_row;
  Eigen::ArrayXd beta(g.rows * n);
  for (int j = 0; j < g.rows; ++j) {
    for (int i = 0; i < n; ++i) {
      beta(j * n + i) =
          2 * std::numbers::pi * i / n + cage_angle + roller0_angle + RowSign(j) * row_stagger;
    }
  }
  return beta;
}

}  // namespace srblab::engine
