// One roller between its races with speed effects, docs/MODEL.md §11: the centrifugal force F_c
// pushes it onto the outer race, so its two contacts no longer carry one load.
//
// In the roller's axial plane (r radial along β, z axial), the outer race's curvature centre O is
// the origin and the inner race's is I = (δr, δz) (eq. 4), A = |I|.
//   shared     (the paper's single contact angle) the roller stays on the line OI, n = I/A; along
//              it Q_o = Q_i + F_c n_r, and δ = A − (r_out + r_in − d_r) − h_in − h_out splits as
//              δ = (Q_i/k_in)^(2/3) + (Q_o/k_out)^(2/3); F_c's component across the line goes to
//              the cage and guide ring. δ ≤ (F_c n_r / k_out)^(2/3): Q_i = 0, the outer race alone
//              carries F_c n_r.
//   separate   the roller's centre P moves freely in the plane: δ_o = |P| − ρ_o − h_out,
//              δ_i = |I − P| − ρ_i − h_in (ρ = r − d_r/2, so that δ_o + δ_i = δ on the line), and
//              Q_i n_i − Q_o n_o + F_c e_r = 0 with n_o = P/|P|, n_i = (I − P)/|I − P|: the inner
//              and outer contact angles differ. P minimises the convex energy
//              U = (2/5) k_out δ_o₊^(5/2) + (2/5) k_in δ_i₊^(5/2) − F_c P_r (damped Newton).
// The ring feels −Q_i n_i; ring_stiffness is ∂(Q_i n_i)/∂I (N/m), the roller's equilibrium
// included.
#pragma once

#include <Eigen/Core>

namespace srblab::engine::internal {

struct SpeedContactLaw {
  double centrifugal = 0;        // F_c, in N
  bool separate_angles = false;  // the second model above
  double inner_offset = 0;       // ρ_i = r_in − d_r/2, in m
  double outer_offset = 0;       // ρ_o = r_out − d_r/2, in m
};

struct RollerContactState {
  double inner_load = 0;        // Q_i ≥ 0, in N: what the roller puts on the inner ring
  double outer_load = 0;        // Q_o ≥ 0, in N
  double inner_deflection = 0;  // δ_i, in m (negative: a gap)
  double outer_deflection = 0;  // δ_o, in m
  Eigen::Vector2d inner_normal = Eigen::Vector2d::Zero();  // n_i, unit (r, z)
  Eigen::Vector2d outer_normal = Eigen::Vector2d::Zero();  // n_o, unit (r, z)
  Eigen::Matrix2d ring_stiffness = Eigen::Matrix2d::Zero();
};

// The state of a roller whose inner race curvature centre is at I = (radial, axial) (m), with
// contact stiffnesses k_inner, k_outer (N/m^1.5) and extra gaps h (m) at each contact. The ring
// stiffness is computed when with_stiffness.
RollerContactState SolveRollerContact(const SpeedContactLaw& law, double k_inner, double k_outer,
                                      double radial, double axial, double depth_inner,
                                      double depth_outer, bool with_stiffness);

}  // namespace srblab::engine::internal
