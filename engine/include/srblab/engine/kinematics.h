// Bearing kinematics: cage speed, roller positions and characteristic defect frequencies,
// docs/MODEL.md §3 (paper Appendix B), and the bearing's pose over time with cage slip (§12).
//
//   ω_c = [ω_in (1 − γ) + ω_out (1 + γ)] / 2,   β_ji(t) = 2π i / N + θ_c(t) + β_0 + s_j Δ
//   with f_R = |ω_in − ω_out| / 2π:  FTF = f_R/2 (1 − γ), BPFO = N f_R/2 (1 − γ),
//   BPFI = N f_R/2 (1 + γ), BSF = d_p/(2 d_r) f_R (1 − γ²).
// The cage angle θ_c(t) = ∫ ω_c(t') dt' integrates a cage speed that may vary (BearingMotion):
// ω_c t for a constant speed without slip, ω_c (1 − s(t)) with the slip s(t) of CageSlip. With a
// shaft speed profile (speed_profile.h) the inner ring turns θ_in(t) = ∫ ω_in dt, closed form per
// linear segment, and the kinematic cage angle is [(1 − γ) θ_in + (1 + γ) θ_out] / 2.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "srblab/engine/bearing.h"
#include "srblab/engine/speed_profile.h"

namespace srblab::engine {

// Ring angular speeds, in rad/s (counter-clockwise about +z positive).
struct RingSpeeds {
  double inner = 0;
  double outer = 0;
};

// Cage angular speed ω_c, in rad/s.
double CalcCageSpeed(const BearingGeometry& g, const RingSpeeds& speeds);

struct CharacteristicFrequencies {
  double shaft_hz = 0;  // f_R, relative ring rotation frequency
  double ftf_hz = 0;    // fundamental train (cage) frequency
  double bpfo_hz = 0;   // ball (roller) pass frequency, outer race
  double bpfi_hz = 0;   // ball (roller) pass frequency, inner race
  double bsf_hz = 0;    // ball (roller) spin frequency
};

CharacteristicFrequencies CalcCharacteristicFrequencies(const BearingGeometry& g,
                                                        const RingSpeeds& speeds);

// Angular state of the bearing at an instant (rad).
struct BearingPose {
  double cage_angle = 0;        // θ_c(t), ∫ ω_c dt
  double inner_ring_angle = 0;  // ω_in t
  double outer_ring_angle = 0;  // ω_out t
};

// Pose at time t (s) for constant ring speeds and no slip: θ_c = ω_c t.
BearingPose PoseAtTime(const BearingGeometry& g, const RingSpeeds& speeds, double t);

// Spin angle of every roller relative to the cage, in rad, measured like β (counter-clockwise
// seen along +z): the roller rolls on the outer race, (R_out / (d_r/2)) (θ_out − θ_c). Its rate is
// ∓2π BSF without slip (§3); with cage slip the roller keeps rolling on the outer race (§12).
double CalcRollerSpinAngle(const BearingGeometry& g, const BearingPose& pose);

// Cage slip (docs/MODEL.md §12): the cage turns at ω_c (1 − s(t)), with the slip
//   s(t) = mean + spread · X(t),  dX = −X/τ dt + sqrt(2/τ) dW  (Ornstein–Uhlenbeck, unit variance)
// drawn from `seed`, so that a run repeats exactly. mean = spread = 0: no slip.
struct CageSlip {
  double mean = 0;                // s̄, the mean fraction the cage lags its kinematic speed
  double spread = 0;              // σ, the standard deviation of s about s̄
  double correlation_time = 0.1;  // τ, in s
  std::uint64_t seed = 1;

  bool IsActive() const { return mean != 0 || spread != 0; }
};

// Grid of the slip's random walk: steps of τ / kSlipStepsPerCorrelationTime, integrated exactly
// (the cage speed is linear between grid points); at most kMaxSlipSteps steps per run.
inline constexpr int kSlipStepsPerCorrelationTime = 16;
inline constexpr long kMaxSlipSteps = 4'000'000;
// Largest slip accepted, |s̄| + 4σ: beyond it the cage is not rolling, it is sliding.
inline constexpr double kMaxSlip = 0.5;

// @throws InvalidParameter naming the field: non-finite values, |mean| + 4 spread above kMaxSlip,
//   spread < 0, correlation_time not positive; "correlation_time" when a walk over end_time (s)
//   would take more than kMaxSlipSteps steps of τ/16.
void ValidateCageSlip(const CageSlip& slip, double end_time = 0);

// The realised cage speed over a time window.
struct CageSpeedStatistics {
  double mean = 0;    // (θ_c(t1) − θ_c(t0)) / (t1 − t0), in rad/s
  double spread = 0;  // standard deviation of ω_c over the window's grid points, in rad/s
};

// The bearing's pose over time: ring speeds constant, or the inner ring's from a speed profile;
// the cage angle the integral of its speed. Without slip and profile PoseAt(t) is
// PoseAtTime(g, speeds, t) exactly.
class BearingMotion {
 public:
  // The slip's random walk is drawn on [0, end_time] (s); beyond, the cage keeps its last speed.
  // inner_speed, when given, replaces speeds.inner: the inner ring follows the profile. With a
  // slip walk the cage speed ω_c,kin(t)(1 − s(t)) is then linear between the walk's grid points
  // (τ/16 apart), a second-order approximation of the product.
  // @throws InvalidParameter as ValidateCageSlip(slip, end_time).
  BearingMotion(const BearingGeometry& g, const RingSpeeds& speeds, const CageSlip& slip = {},
                double end_time = 0, std::optional<SpeedProfile> inner_speed = std::nullopt);

  BearingPose PoseAt(double t) const {
    if (inner_speed_) return PoseOnProfile(t);
    const double cage = steps_.empty() ? cage_speed_ * t : CageAngleOnGrid(t);
    return {.cage_angle = cage,
            .inner_ring_angle = speeds_.inner * t,
            .outer_ring_angle = speeds_.outer * t};
  }
  double CageSpeedAt(double t) const;                         // ω_c(t), in rad/s
  double kinematic_cage_speed() const { return kinematic_; }  // ω_c without slip, in rad/s
  // True when the cage speed varies (a slip with a spread, or a speed profile); else it is
  // constant_cage_speed().
  bool HasVaryingCageSpeed() const { return !steps_.empty() || inner_speed_.has_value(); }
  double constant_cage_speed() const { return cage_speed_; }  // in rad/s
  CageSpeedStatistics CageSpeedOver(double t0, double t1) const;
  const std::optional<SpeedProfile>& inner_speed() const { return inner_speed_; }

 private:
  double CageAngleOnGrid(double t) const;
  BearingPose PoseOnProfile(double t) const;
  // ω_c without slip at t, in rad/s.
  double KinematicCageSpeedAt(double t) const;

  RingSpeeds speeds_;
  std::optional<SpeedProfile> inner_speed_;
  double gamma_ = 0;      // γ of the geometry
  double slip_mean_ = 0;  // s̄
  double kinematic_ = 0;
  double cage_speed_ = 0;           // ω_c (1 − s̄): the constant speed when there is no walk
  double step_ = 0;                 // Δt of the walk's grid, in s
  std::vector<double> steps_;       // ω_c at t_k = k Δt (empty: constant speed)
  std::vector<double> step_angle_;  // θ_c(t_k)
};

// Characteristic frequencies with the cage at cage_speed (rad/s) instead of its kinematic speed:
// FTF = |ω_c − ω_out|/2π, BPFO = N FTF, BPFI = N |ω_in − ω_c|/2π, BSF = the spin rate of
// CalcRollerSpinAngle / 2π; f_R unchanged. At the kinematic speed these are §3's.
CharacteristicFrequencies CalcFrequenciesAtCageSpeed(const BearingGeometry& g,
                                                     const RingSpeeds& speeds, double cage_speed);

// Sign s_j of row j (0-based: row 0 is the paper's row 1 with s = −1, row 1 has s = +1).
inline double RowSign(int row) { return row == 0 ? -1.0 : 1.0; }

// Angles β_ji of all rollers, row by row (index j·N + i), in rad, for the cage at cage_angle.
// row_stagger is Δ, roller0_angle is β_0 (both rad).
Eigen::ArrayXd CalcRollerAngles(const BearingGeometry& g, double cage_angle, double row_stagger = 0,
                                double roller0_angle = 0);

}  // namespace srblab::engine
