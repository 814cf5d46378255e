// Static equilibrium of the rotor under gravity (docs/MODEL.md §8): Newton with each bearing's
// analytic Jacobian from the lever-rule load share, with a backtracking line search.
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "internal/rotor_model.h"
#include "srblab/engine/equilibrium.h"

namespace srblab::engine {
namespace internal {
namespace {

// Static Newton: iterate to |M⁻¹R|∞ ≤ kStaticTargetTolerance · a_ref, accept up to
// kStaticAcceptTolerance · a_ref when rounding stalls the line search (the bearing force loses
// ~5 digits to the cancellation in δ = A − (r_out + r_in − d_r), docs/MODEL.md §4), with
// a_ref = max(g, 1 m/s²).
constexpr double kStaticTargetTolerance = 1e-11;
constexpr double kStaticAcceptTolerance = 1e-7;
constexpr int kStaticMaxIterations = 100;
constexpr int kStaticMaxLineSearchHalvings = 40;
// Levenberg–Marquardt shift of a singular Jacobian relative to its norm (bearing in its clearance).
constexpr double kStaticRegularisation = 1e-8;

}  // namespace

Eigen::MatrixXd RotorModel::BearingMap(int k) const {
  const Bearing& b = bearings_[k];
  Eigen::MatrixXd s = Eigen::MatrixXd::Zero(3, dofs_);
  s(0, 0) = 1;
  s(0, 4) = b.z;
  s(1, 1) = 1;
  s(1, 3) = -b.z;
  s(2, 2) = 1;
  if (b.housing >= 0) s.middleCols(b.housing, 3) = -Eigen::Matrix3d::Identity();
  return s;
}

Eigen::MatrixXd RotorModel::CalcStaticJacobian(const Eigen::VectorXd& u) const {
  // R = Σ S_kᵀ F_k(S_k u) − K_S h + W, so ∂R/∂u = Σ S_kᵀ J_k S_k − K_S; then scale rows by M⁻¹.
  Eigen::MatrixXd jacobian = Eigen::MatrixXd::Zero(dofs_, dofs_);
  for (int k = 0; k < static_cast<int>(bearings_.size()); ++k) {
    const Eigen::MatrixXd s = BearingMap(k);
    Eigen::Matrix3d j = -linear_stiffness_ * Eigen::Matrix3d::Identity();
    if (linear_stiffness_ == 0) {
      const BearingForceModel& m = bearings_[k].model;
      m.CalcForceAndJacobian(s * u, PoseAtTime(m.setup().geometry, speeds_, 0.0), &j);
    }
    jacobian += s.transpose() * j * s;
    if (bearings_[k].housing >= 0) {
      jacobian.diagonal().segment(bearings_[k].housing, 3) -= bearings_[k].support.stiffness;
    }
  }
  Eigen::VectorXd inverse_mass(dofs_);
  inverse_mass.head<3>().setConstant(1 / mass_.mass);
  inverse_mass.segment<2>(3).setConstant(1 / mass_.transverse_inertia);
  for (const Bearing& b : bearings_) {
    if (b.housing >= 0) inverse_mass.segment<3>(b.housing).setConstant(1 / b.support.mass);
  }
  return inverse_mass.asDiagonal() * jacobian;
}

Eigen::VectorXd RotorModel::InitialGuess() const {
  // Lever rule: the bearing forces B_k on the rotor balance the weight and the static loads W
  // (acting at the CoM with moments M): B_0 + B_1 = −W and z_0 B_0 + z_1 B_1 = −(moment arm sum)
  // per radial direction, the axial load shared equally. Each bearing's own static equilibrium
  // then gives e_k, and h_k = −(B_k + m_h g ŷ) / K_S.
  Eigen::VectorXd u = Eigen::VectorXd::Zero(dofs_);
  const Eigen::Vector3d applied = load_force_ - Eigen::Vector3d(0, mass_.mass * gravity_, 0);
  // Σ z_l F_l per direction: M_y = z F_x and M_x = −z F_y (rotor_model.cc).
  const Eigen::Vector2d arm_sum(load_moment_y_, -load_moment_x_);
  std::array<Eigen::Vector3d, 2> e, h;
  for (int k = 0; k < 2; ++k) {
    const Bearing& b = bearings_[k];
    const double z_other = bearings_[1 - k].z;
    Eigen::Vector3d share;  // force on the rotor
    for (int c = 0; c < 2; ++c) {
      share(c) = (z_other * applied(c) - arm_sum(c)) / (b.z - z_other);
    }
    share.z() = -0.5 * applied.z();
    e[k].setZero();
    if (linear_stiffness_ > 0) {
      e[k] = -share / linear_stiffness_;
    } else if (share.norm() > 0) {
      const EquilibriumResult r = SolveStaticEquilibrium(
          b.model, -share, PoseAtTime(b.model.setup().geometry, speeds_, 0.0));
      if (r.IsSolutionUsable()) e[k] = r.displacement;
    }
    h[k].setZero();
    if (b.housing >= 0) {
      h[k] = -(share + Eigen::Vector3d(0, b.support.mass * gravity_, 0))
                  .cwiseQuotient(b.support.stiffness);
      u.segment<3>(b.housing) = h[k];
    }
  }
  // Rotor coordinates from the two bearing points: p_k = e_k + h_k = (x + z θy, y − z θx, z).
  const Eigen::Vector3d p0 = e[0] + h[0], p1 = e[1] + h[1];
  const double span = bearings_[1].z - bearings_[0].z;
  u(4) = (p1.x() - p0.x()) / span;
  u(3) = -(p1.y() - p0.y()) / span;
  u(0) = p0.x() - bearings_[0].z * u(4);
  u(1) = p0.y() + bearings_[0].z * u(3);
  u(2) = 0.5 * (p0.z() + p1.z());
  return u;
}

RotorEquilibrium RotorModel::SolveStatic() const {
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(dofs_);
  auto residual = [&](const Eigen::VectorXd& u) {
    Eigen::VectorXd a(dofs_);
    CalcAcceleration(0.0, u.data(), zero.data(), a.data(), false, nullptr);
    return a;
  };
  const double reference = std::max(std::abs(gravity_), 1.0);
  Eigen::VectorXd u = InitialGuess();
  Eigen::VectorXd r = residual(u);
  double r_norm = r.lpNorm<Eigen::Infinity>();
  RotorEquilibrium result;
  for (; result.iterations < kStaticMaxIterations && r_norm > kStaticTargetTolerance * reference;
       ++result.iterations) {
    const Eigen::MatrixXd jacobian = CalcStaticJacobian(u);
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(jacobian);
    Eigen::VectorXd step;
    if (lu.rank() == dofs_) {
      step = -lu.solve(r);
    } else {
      // A bearing inside its clearance fixes no direction: a Levenberg–Marquardt step.
      const double mu = kStaticRegularisation * jacobian.norm() + 1e-300;
      step = (-jacobian + mu * Eigen::MatrixXd::Identity(dofs_, dofs_)).lu().solve(r);
    }
    bool improved = false;
    double scale = 1;
    for (int h = 0; h < kStaticMaxLineSearchHalvings; ++h, scale *= 0.5) {
      const Eigen::VectorXd trial = u + scale * step;
      const Eigen::VectorXd trial_r = residual(trial);
      const double trial_norm = trial_r.lpNorm<Eigen::Infinity>();
      if (trial_norm < r_norm) {
        u = trial;
        r = trial_r;
        r_norm = trial_norm;
        improved = true;
        break;
      }
    }
    if (!improved) break;
  }
  result.residual = r_norm;
  result.converged = r_norm <= kStaticAcceptTolerance * reference;
  result.displacement = u.head<kRotorDofs>();
  std::array<Eigen::Vector3d, 2> forces;
  Eigen::VectorXd a(dofs_);
  CalcAcceleration(0.0, u.data(), zero.data(), a.data(), false, &forces);
  for (int k = 0; k < 2; ++k) {
    const Bearing& b = bearings_[k];
    result.bearing_displacement[k] = BearingPoint(u.data(), b.z, b.housing);
    result.bearing_force[k] = forces[k];
    result.housing_displacement[k] =
        b.housing >= 0 ? Eigen::Vector3d(u.segment<3>(b.housing)) : Eigen::Vector3d::Zero();
  }
  std::ostringstream os;
  os << (result.converged ? "static equilibrium converged in " : "static equilibrium not found: ")
     << result.iterations << " Newton iterations, residual " << r_norm << " (m/s², rad/s²)";
  result.message = os.str();
  return result;
}

}  // namespace internal

RotorEquilibrium SolveRotorStaticEquilibrium(const TransientSpec& spec) {
  return internal::RotorModel(spec).SolveStatic();
}

}  // namespace srblab::engine
