// The rigid rotor's equations of motion (docs/MODEL.md §8, rotor.h), shared by the static
// solver (rotor_static.cc) and the integrator (rotor_integrator.cc).
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "srblab/engine/bearing_force.h"
#include "srblab/engine/rotor.h"

namespace srblab::engine::internal {

inline constexpr int kRotorDofs = 5;  // x, y, z, θx, θy
// Rotor plus up to two housings with three translations each.
inline constexpr int kMaxRotorDofs = kRotorDofs + 2 * 3;

// Inner-ring displacement of bearing point z (from the CoM) for generalised coordinates u:
// e = (x + z θy, y − z θx, z) − h, h the housing translation at u[housing] (none if < 0).
// Also maps velocities and accelerations (the relation is linear).
inline Eigen::Vector3d BearingPoint(const double* u, double z, int housing) {
  Eigen::Vector3d e(u[0] + z * u[4], u[1] - z * u[3], u[2]);
  if (housing >= 0) e -= Eigen::Vector3d(u[housing], u[housing + 1], u[housing + 2]);
  return e;
}

// The rotor's equations of motion in a form the integrator and the static solver share.
class RotorModel {
 public:
  // @throws InvalidParameter naming an invalid field of spec (rotor, bearings, unbalance, speed,
  //   gravity, initial state; not the integration settings, see ValidateIntegration).
  explicit RotorModel(const TransientSpec& spec);

  int dofs() const { return dofs_; }
  const MassProperties& mass_properties() const { return mass_; }
  double bearing_offset(int k) const { return bearings_[k].z; }
  int housing_index(int k) const { return bearings_[k].housing; }

  // Accelerations a = M⁻¹(F − (C + ΩG) v − K u) at time t (s) for coordinates u and velocities v
  // (arrays of dofs()); forces, if given, receives the bearing forces on the rotor (N).
  void CalcAcceleration(double t, const double* u, const double* v, double* a, bool with_unbalance,
                        std::array<Eigen::Vector3d, 2>* forces) const;

  // Static equilibrium under gravity at the pose of t = 0 (rotor_static.cc).
  RotorEquilibrium SolveStatic() const;

 private:
  struct Bearing {
    BearingForceModel model;
    BearingMotion motion;  // its pose over time: the cage may slip (docs/MODEL.md §12)
    double z = 0;          // axial offset from the centre of mass, in m
    int housing = -1;      // index of the housing's x in u, or −1 for a rigid housing
    Eigen::Vector3d damping;
    HousingSupport support;
  };

  // ∂(M⁻¹R)/∂u at v = 0, t = 0, with each bearing's analytic Jacobian.
  Eigen::MatrixXd CalcStaticJacobian(const Eigen::VectorXd& u) const;
  Eigen::VectorXd InitialGuess() const;
  // 3 × dofs map u ↦ e_k.
  Eigen::MatrixXd BearingMap(int k) const;

  MassProperties mass_;
  std::vector<Bearing> bearings_;
  int dofs_ = kRotorDofs;
  RingSpeeds speeds_;
  std::optional<SpeedProfile> speed_profile_;  // Ω(t) when the spec gives one
  double unbalance_moment_ = 0;                // m_u e_u, in kg·m
  double gravity_ = 0;
  double linear_stiffness_ = 0;
  double unbalance_force_ = 0;   // m_u e_u Ω², in N
  double unbalance_phase_ = 0;   // in rad
  double unbalance_offset_ = 0;  // z_u from the CoM, in m
  // Σ of the static loads on the rotor (N) and their moments about the CoM (N·m), x and y.
  Eigen::Vector3d load_force_ = Eigen::Vector3d::Zero();
  double load_moment_x_ = 0, load_moment_y_ = 0;
};

}  // namespace srblab::engine::internal
