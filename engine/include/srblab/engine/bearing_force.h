// Roller deformations and the bearing force on the inner ring, docs/MODEL.md §4 (eqs. 2–8).
//
// For an inner-ring displacement e = (e_x, e_y, e_z) relative to the outer ring (y up, z the
// shaft axis), each roller j,i at angle β_ji is compressed by
//   δz_j = s_j A0 sin φ0 + e_z,   δr_ji = A0 cos φ0 + e_x cos β_ji + e_y sin β_ji     (eq. 4)
//   A_ji = sqrt(δz_j² + δr_ji²),  δ_ji = d_r − (r_out + r_in − A_ji)            (eqs. 3, 5, 6)
// carries F_ji = k_tot δ_ji^(3/2) when δ_ji > 0 (eq. 1) at contact angle φ_ji = atan(δz/δr)
// (eq. 7), and the bearing pushes the inner ring with
//   F = −Σ F_ji (cos φ_ji cos β_ji, cos φ_ji sin β_ji, sin φ_ji)                      (eq. 8).
// All rollers of both rows are evaluated in one vectorised pass: this is the hot path of every
// force profile and rotor step, so per-roller arrays have a fixed maximum size (no allocation).
//
// Localized defects (docs/MODEL.md §5, eqs. 9–12; defect.h) are tabulated once in the
// constructor. Per evaluation, each defect's location finds the roller contacts under it in O(1)
// from the angles (no per-roller work for rollers far from every defect), and those rollers' loads
// are replaced by k_con,D(s) δ^(3/2) cos ψ(s) with δ = d_r − d − h(s), along the same contact
// normal. With no defects the healthy path is unchanged. Constructing a model with defects costs a
// table per defect (µs with Hamrock–Brewe, ms with the exact contact model): build a model once and
// evaluate it many times.
//
// Beyond the paper, a setup may carry (each off by default, the paper's model unchanged):
//   mounting       the fits, drive-up and ring temperatures that set the operating clearance the
//                  model runs on, c_op (mounting.h, docs/MODEL.md §9); c_op < 0 is a preload;
//   speed_effects  the rollers' centrifugal force at the cage speed of the speeds the model is
//                  built for, with one shared or separate inner and outer contact angles (§11):
//                  each roller's two contacts then carry different loads, solved per roller and
//                  sample;
//   cage_slip      the cage's slip (kinematics.h, §12): poses come from a BearingMotion.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "srblab/engine/bearing.h"
#include "srblab/engine/contact.h"
#include "srblab/engine/defect.h"
#include "srblab/engine/kinematics.h"
#include "srblab/engine/mounting.h"

namespace srblab::engine {

namespace internal {
struct DefectLocationModel;
}  // namespace internal

// Speed effects on the rollers (docs/MODEL.md §11); both off: the paper's quasi-static model.
struct SpeedEffects {
  bool centrifugal = false;  // F_c = m_r ω_c² d_p/2 pushes every roller onto the outer race
  // With centrifugal: let each roller settle in its axial plane with its own inner and outer
  // contact angle, instead of keeping the paper's one line of centres.
  bool separate_contact_angles = false;
};

// Everything that fixes a bearing's force law.
struct BearingSetup {
  BearingGeometry geometry;
  ContactModel contact_model = ContactModel::kHamrockBrewe;
  double row_stagger = 0;       // Δ, in rad: row j is turned by s_j Δ
  double roller0_angle = 0;     // β_0, angle of roller 0 at t = 0, in rad
  std::vector<Defect> defects;  // localized defects (docs/MODEL.md §5); empty: healthy bearing
  Mounting mounting;            // docs/MODEL.md §9; default: the nominal clearance
  SpeedEffects speed_effects;   // docs/MODEL.md §11; default: none
  CageSlip cage_slip;           // docs/MODEL.md §12; default: none
};

// Checks everything a BearingForceModel would refuse, without tabulating the defects.
// @throws InvalidParameter naming the field: "geometry.<field>" (ValidateGeometry),
//   "mounting.<field>" (ValidateMounting), "cage_slip.<field>" (ValidateCageSlip),
//   "defects[i].<field>" (ValidateDefect), and an operating clearance below the preload bound
//   c_min as "geometry.diametral_clearance" (no mounting) or "mounting" (docs/MODEL.md §9).
void ValidateBearingSetup(const BearingSetup& setup);

inline constexpr int kMaxRollers = 2 * kMaxRollersPerRow;
// Per-roller values, row by row (index j·N + i); fixed capacity so the hot path never allocates.
using RollerArray = Eigen::Array<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxRollers, 1>;

// Per-roller state of one evaluation. Without speed effects both contacts carry one load along
// one contact angle; with them, `load` and `contact_angle` are the inner contact's (what the inner
// ring feels) and the outer_ fields the outer contact's.
struct RollerLoads {
  RollerArray angle;                // β_ji, in rad
  RollerArray deflection;           // δ_ji = δ_in + δ_out, in m (negative: a gap)
  RollerArray load;                 // F_ji ≥ 0, in N
  RollerArray contact_angle;        // φ_ji, in rad
  RollerArray outer_load;           // Q_out ≥ 0, in N
  RollerArray outer_contact_angle;  // in rad
  RollerArray outer_deflection;     // δ_out, in m
};

class BearingForceModel {
 public:
  // speeds are the ring speeds the bearing runs at: they set the centrifugal force when
  // setup.speed_effects asks for it (at the mean slipped cage speed), and nothing else.
  // @throws InvalidParameter as ValidateBearingSetup.
  explicit BearingForceModel(const BearingSetup& setup, const RingSpeeds& speeds = {});

  const BearingSetup& setup() const { return setup_; }
  const ContactStiffness& contact_stiffness() const { return stiffness_; }
  int roller_count() const { return roller_count_; }
  // The clearance the model runs on and how mounting got there (docs/MODEL.md §9).
  const OperatingClearance& operating_clearance() const { return clearance_; }
  // F_c of every roller, in N (0 without speed_effects.centrifugal).
  double centrifugal_force() const { return centrifugal_force_; }
  // Derived geometry of setup().defects, in the same order.
  const std::vector<DefectGeometry>& defect_geometry() const { return defect_geometry_; }

  // Bearing force on the inner ring (eq. 8, with the defects of eqs. 9–12), in N, for
  // displacement e (m) at the given pose.
  Eigen::Vector3d CalcForce(const Eigen::Vector3d& e, const BearingPose& pose) const;
  // The same, also filling the per-roller state (deflection includes −h(s) in a defect).
  Eigen::Vector3d CalcForce(const Eigen::Vector3d& e, const BearingPose& pose,
                            RollerLoads* rollers) const;
  // The same, filling only the roller loads F_ji (N): no per-roller trig, for sampled profiles.
  Eigen::Vector3d CalcForceAndRollerLoads(const Eigen::Vector3d& e, const BearingPose& pose,
                                          RollerArray* loads) const;
  // Force and its Jacobian ∂F/∂e (N/m), analytic, for the healthy races: defects are ignored
  // here (the static equilibrium of docs/MODEL.md §7 is that of the healthy bearing).
  Eigen::Vector3d CalcForceAndJacobian(const Eigen::Vector3d& e, const BearingPose& pose,
                                       Eigen::Matrix3d* jacobian) const;

  // CalcForce at `count` (1 ... kForceBlock) poses at once, into fx, fy, fz: the healthy sum runs
  // over the instants of a roller in SIMD lanes (rollers in roller order, so each instant's force
  // is CalcForce's bit for bit; that one-pose path stays the oracle), and a roller unloaded at
  // every instant of the block costs no square root. The lanes are AVX2 where the CPU has it,
  // SSE2 elsewhere (internal/healthy_block.h). With speed effects: CalcForce per pose.
  static constexpr int kForceBlock = 16;
  void CalcForceBlock(const Eigen::Vector3d& e, const BearingPose* poses, int count, double* fx,
                      double* fy, double* fz) const;

 private:
  // Roller geometry at an instant: cos β, sin β, δr, δz and A per roller.
  struct RollerGeometry {
    RollerArray cos_beta, sin_beta, radial, axial, distance;
  };
  void CalcRollerGeometry(const Eigen::Vector3d& e, const BearingPose& pose,
                          RollerGeometry* out) const;
  // The same for roller i alone, the cage rotated by (cos, sin): rotating the precomputed base
  // angles avoids 2N trig calls per sample (eqs. 3, 4).
  struct RollerPlace {
    double cos_beta, sin_beta, radial, axial;
  };
  RollerPlace RollerAt(int i, const Eigen::Vector3d& e, double cos_cage, double sin_cage) const {
    const double cos_beta = base_cos_(i) * cos_cage - base_sin_(i) * sin_cage;
    const double sin_beta = base_sin_(i) * cos_cage + base_cos_(i) * sin_cage;
    return {cos_beta, sin_beta, radial0_ + e.x() * cos_beta + e.y() * sin_beta, axial0_(i) + e.z()};
  }
  // Healthy force of all rollers in one fused pass for the cage rotated by (cos, sin); rollers
  // inside their clearance cost no square root. With kKeepLoads, F_ji goes to *loads.
  template <bool kKeepLoads>
  Eigen::Vector3d SumHealthyForces(const Eigen::Vector3d& e, double cos_cage, double sin_cage,
                                   RollerArray* loads) const;
  // The same with speed effects: each roller's contacts solved on their own (§11). With
  // rollers, every field of *rollers but the angles; with loads, F_ji.
  Eigen::Vector3d SumSpeedForces(const Eigen::Vector3d& e, double cos_cage, double sin_cage,
                                 RollerLoads* rollers, RollerArray* loads) const;
  // A roller inside one or more defects (bearing_force.cc).
  struct DefectContact;
  // The rollers inside a defect at the pose, each with the deepest defect per contact, into
  // contacts (room for every roller); returns their number.
  int FindDefectContacts(const BearingPose& pose, DefectContact* contacts) const;
  // Change of the force when every roller inside a defect carries its defect load (eqs. 9–12)
  // instead of its healthy one; when not null, δ and F of those rollers go to deflection, load.
  Eigen::Vector3d CalcDefectCorrection(const Eigen::Vector3d& e, const BearingPose& pose,
                                       double cos_cage, double sin_cage, RollerArray* deflection,
                                       RollerArray* load) const;
  // The same with speed effects; when not null, the defect rollers' state goes to *rollers.
  Eigen::Vector3d CalcSpeedDefectCorrection(const Eigen::Vector3d& e, const BearingPose& pose,
                                            double cos_cage, double sin_cage, RollerLoads* rollers,
                                            RollerArray* loads) const;
  // The whole evaluation with speed effects; kept out of line, so that the paper's path stays
  // as compact as it was.
  [[gnu::noinline]] Eigen::Vector3d CalcSpeedForce(const Eigen::Vector3d& e,
                                                   const BearingPose& pose, double cos_cage,
                                                   double sin_cage, RollerLoads* rollers,
                                                   RollerArray* loads) const;
  bool HasSpeedEffects() const { return speed_effects_; }

  BearingSetup setup_;
  ContactStiffness stiffness_;
  OperatingClearance clearance_;
  double centrifugal_force_ = 0;  // F_c, in N
  bool speed_effects_ = false;    // setup_.speed_effects.centrifugal, next to the hot members
  int roller_count_ = 0;
  double deflection_offset_ = 0;     // r_out + r_in − d_r: δ = A − this
  RollerArray base_cos_, base_sin_;  // cos, sin of 2πi/N + β_0 + s_j Δ
  RollerArray axial0_;               // s_j A0 sin φ0
  double radial0_ = 0;               // A0 cos φ0
  std::vector<DefectGeometry> defect_geometry_;
  // The placement of each defect (where it is at a pose), from its location.
  std::vector<const internal::DefectLocationModel*> defect_locations_;
  double row_offset_[2] = {0, 0};  // β_0 + s_j Δ per row, in rad
};

}  // namespace srblab::engine
