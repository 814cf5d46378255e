#include "srblab/engine/bearing_force.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "internal/defect_location.h"
#include "internal/healthy_block.h"
#include "internal/roller_contact.h"
#include "srblab/engine/errors.h"

namespace srblab::engine {
namespace {

// Everything of a setup but its defects, checked; returns the stiffness and clearance budget.
void ValidateSetupWithoutDefects(const BearingSetup& setup, ContactStiffness* stiffness,
                                 OperatingClearance* clearance) {
  const BearingGeometry& g = setup.geometry;
  try {
    ValidateGeometry(g);
  } catch (const InvalidParameter& e) {
    throw e.Within("geometry");
  }
  try {
    ValidateMounting(setup.mounting, g);
  } catch (const InvalidParameter& e) {
    throw e.Within("mounting");
  }
  try {
    ValidateCageSlip(setup.cage_slip);
  } catch (const InvalidParameter& e) {
    throw e.Within("cage_slip");
  }
  *stiffness = CalcContactStiffness(g, setup.contact_model);
  *clearance = CalcOperatingClearance(g, setup.mounting, *stiffness);
  if (!(clearance->operating >= clearance->minimum)) {
    const bool mounted = !IsUnmounted(setup.mounting);
    RefuseParameter(mounted ? "mounting" : "geometry.diametral_clearance", clearance->operating,
                    std::string(mounted ? "gives an operating clearance" : "is a preload") +
                        " below the bound c_min = " + std::to_string(clearance->minimum * 1e6) +
                        " um: at zero load the preload alone would take the contacts past the "
                        "ISO 76 static limit of 4000 MPa (docs/MODEL.md §9)");
  }
}

internal::SpeedContactLaw MakeSpeedLaw(const BearingSetup& setup, double centrifugal_force) {
  const BearingGeometry& g = setup.geometry;
  return {.centrifugal = centrifugal_force,
          .separate_angles = setup.speed_effects.separate_contact_angles,
          .inner_offset = g.inner_race_radius - 0.5 * g.roller_diameter,
          .outer_offset = g.outer_race_radius - 0.5 * g.roller_diameter};
}

// Roller k's state in *rollers, all but its angle β.
void StoreRoller(const internal::RollerContactState& s, int k, RollerLoads* rollers) {
  rollers->deflection(k) = s.inner_deflection + s.outer_deflection;
  rollers->load(k) = s.inner_load;
  rollers->contact_angle(k) = std::atan2(s.inner_normal.y(), s.inner_normal.x());
  rollers->outer_load(k) = s.outer_load;
  rollers->outer_contact_angle(k) = std::atan2(s.outer_normal.y(), s.outer_normal.x());
  rollers->outer_deflection(k) = s.outer_deflection;
}

void ResizeRollers(int n, RollerLoads* rollers) {
  for (RollerArray* a :
       {&rollers->angle, &rollers->deflection, &rollers->load, &rollers->contact_angle,
        &rollers->outer_load, &rollers->outer_contact_angle, &rollers->outer_deflection}) {
    a->resize(n);
  }
}

// A roller's contact force on the inner ring, −Q_i n_i, from its axial plane to x, y, z.
Eigen::Vector3d RingForce(const internal::RollerContactState& s, double cos_beta, double sin_beta) {
  const double radial = s.inner_load * s.inner_normal.x();
  return -Eigen::Vector3d(radial * cos_beta, radial * sin_beta, s.inner_load * s.inner_normal.y());
}

}  // namespace
// One roller inside one or more defects: per roller contact (RollerContact) the deepest defect's
// depth h there, that contact's defected point-contact stiffness, its k_con,D (in series with the
// healthy other contact) and cos ψ.
struct BearingForceModel::DefectContact {
  int roller;
  std::array<double, 2> depth;
  std::array<double, 2> contact_stiffness;
  std::array<double, 2> total_stiffness;
  std::array<double, 2> cos_tilt;
};

void ValidateBearingSetup(const BearingSetup& setup) {
  ContactStiffness stiffness;
  OperatingClearance clearance;
  ValidateSetupWithoutDefects(setup, &stiffness, &clearance);
  for (size_t i = 0; i < setup.defects.size(); ++i) {
    try {
      ValidateDefect(setup.defects[i], setup.geometry);
    } catch (const InvalidParameter& e) {
      throw e.Within(IndexedName("defects", i));
    }
  }
}

BearingForceModel::BearingForceModel(const BearingSetup& setup, const RingSpeeds& speeds)
    : setup_(setup) {
  const BearingGeometry& g = setup_.geometry;
  ValidateSetupWithoutDefects(setup_, &stiffness_, &clearance_);
  speed_effects_ = setup_.speed_effects.centrifugal;
  if (speed_effects_) {
    // At the mean cage speed: a slip's walk changes F_c by twice its spread, which is left out.
    const double cage = CalcCageSpeed(g, speeds) * (1 - setup_.cage_slip.mean);
    centrifugal_force_ = RollerMass(g) * cage * cage * 0.5 * g.pitch_diameter;
  }
  roller_count_ = g.rows * g.rollers_per_row;
  deflection_offset_ = g.outer_race_radius + g.inner_race_radius - g.roller_diameter;
  BearingGeometry operating = g;
  operating.diametral_clearance = clearance_.operating;
  const double a0 = CurvatureCentreDistance(operating);
  radial0_ = a0 * std::cos(g.contact_angle);
  const Eigen::ArrayXd beta0 = CalcRollerAngles(g, 0.0, setup_.row_stagger, setup_.roller0_angle);
  base_cos_ = beta0.cos();
  base_sin_ = beta0.sin();
  axial0_.resize(roller_count_);
  for (int j = 0; j < g.rows; ++j) {
    axial0_.segment(j * g.rollers_per_row, g.rollers_per_row) =
        RowSign(j) * a0 * std::sin(g.contact_angle);
    row_offset_[j] = setup_.roller0_angle + RowSign(j) * setup_.row_stagger;
  }
  defect_geometry_.reserve(setup_.defects.size());
  for (size_t i = 0; i < setup_.defects.size(); ++i) {
    try {
      defect_geometry_.push_back(CalcDefectGeometry(setup_.defects[i], g, setup_.contact_model));
    } catch (const InvalidParameter& e) {
      throw e.Within(IndexedName("defects", i));
    }
    defect_locations_.push_back(&internal::FindDefectLocationModel(setup_.defects[i].location));
  }
}

template <bool kKeepLoads>
Eigen::Vector3d BearingForceModel::SumHealthyForces(const Eigen::Vector3d& e, double cos_cage,
                                                    double sin_cage, RollerArray* loads) const {
  const double offset = deflection_offset_, offset_squared = offset * offset;
  const double k = stiffness_.total;
  double fx = 0, fy = 0, fz = 0;
  for (int i = 0; i < roller_count_; ++i) {
    if constexpr (kKeepLoads) (*loads)(i) = 0;
    const auto [cos_beta, sin_beta, radial, axial] = RollerAt(i, e, cos_cage, sin_cage);
    const double distance_squared = radial * radial + axial * axial;
    if (distance_squared <= offset_squared) continue;     // in its clearance: no load
    const double distance = std::sqrt(distance_squared);  // A (eq. 3)
    const double delta = distance - offset;               // δ = d_r − d (eqs. 5, 6)
    if (!(delta > 0)) continue;
    const double load = k * delta * std::sqrt(delta);  // eq. 1
    if constexpr (kKeepLoads) (*loads)(i) = load;
    // F/A turns (δr, δz) into (F cos φ, F sin φ) without trig (eqs. 7, 8).
    const double load_per_distance = load / distance;
    fx -= load_per_distance * radial * cos_beta;
    fy -= load_per_distance * radial * sin_beta;
    fz -= load_per_distance * axial;
  }
  return {fx, fy, fz};
}

// Inlined into its one caller: it runs once per evaluation with defects.
[[gnu::always_inline]] inline int BearingForceModel::FindDefectContacts(
    const BearingPose& pose, DefectContact* contacts) const {
  const BearingGeometry& g = setup_.geometry;
  std::array<internal::DefectHit, internal::kMaxDefectHitsPerRow> hits;
  int count = 0;
  for (std::size_t d = 0; d < defect_geometry_.size(); ++d) {
    const DefectGeometry& dg = defect_geometry_[d];
    for (int j = 0; j < g.rows; ++j) {
      if (!DefectOnRow(dg.defect, j)) continue;
      const internal::RowPose row{.row = j,
                                  .rollers_per_row = g.rollers_per_row,
                                  .row_offset = row_offset_[j],
                                  .pose = pose};
      const int found = defect_locations_[d]->find_hits(dg, row, hits.data());
      for (int k = 0; k < found; ++k) {
        const internal::DefectHit& hit = hits[k];
        const double s = hit.arc_length;
        const double h = dg.DepthAt(s, hit.contact_law);
        if (!(h > 0)) continue;
        int c = 0;
        while (c < count && contacts[c].roller != hit.roller) ++c;
        if (c == count) contacts[count++] = {hit.roller, {0, 0}, {0, 0}, {0, 0}, {1, 1}};
        DefectContact& contact = contacts[c];
        const DefectContactLaw& law = dg.contacts[hit.contact_law];
        const int slot = static_cast<int>(law.contact);
        if (h > contact.depth[slot]) {  // overlapping defects at one contact: the deepest wins
          contact.depth[slot] = h;
          contact.contact_stiffness[slot] = law.ContactStiffnessAt(s);
          contact.total_stiffness[slot] = law.StiffnessAt(s);
          contact.cos_tilt[slot] = law.CosTiltAt(s);
        }
      }
    }
  }
  return count;
}

Eigen::Vector3d BearingForceModel::CalcDefectCorrection(const Eigen::Vector3d& e,
                                                        const BearingPose& pose, double cos_cage,
                                                        double sin_cage, RollerArray* deflection,
                                                        RollerArray* load) const {
  std::array<DefectContact, kMaxRollers> contacts;
  const int count = FindDefectContacts(pose, contacts.data());
  Eigen::Vector3d correction = Eigen::Vector3d::Zero();
  for (int c = 0; c < count; ++c) {
    const DefectContact& contact = contacts[c];
    const int k = contact.roller;
    const auto [cos_beta, sin_beta, radial, axial] = RollerAt(k, e, cos_cage, sin_cage);
    const double distance = std::sqrt(radial * radial + axial * axial);
    const double healthy_delta = distance - deflection_offset_;
    const double healthy_load =
        healthy_delta > 0 ? stiffness_.total * healthy_delta * std::sqrt(healthy_delta) : 0.0;
    const double delta = healthy_delta - contact.depth[0] - contact.depth[1];  // eq. 9
    double defect_load = 0;
    if (delta > 0) {
      // Defects at both contacts: their defected stiffnesses in series; at one contact: its
      // k_con,D, already in series with the healthy other contact.
      const bool both = contact.depth[0] > 0 && contact.depth[1] > 0;
      const int defected = contact.depth[0] > 0 ? 0 : 1;
      const double stiffness =
          both ? SeriesStiffness(contact.contact_stiffness[0], contact.contact_stiffness[1])
               : contact.total_stiffness[defected];
      defect_load = stiffness * delta * std::sqrt(delta) * contact.cos_tilt[0] *
                    contact.cos_tilt[1];  // eq. 12
    }
    const double change_per_distance = (defect_load - healthy_load) / distance;
    correction -=
        change_per_distance * Eigen::Vector3d(radial * cos_beta, radial * sin_beta, axial);
    if (deflection != nullptr) (*deflection)(k) = delta;
    if (load != nullptr) (*load)(k) = defect_load;
  }
  return correction;
}

Eigen::Vector3d BearingForceModel::SumSpeedForces(const Eigen::Vector3d& e, double cos_cage,
                                                  double sin_cage, RollerLoads* rollers,
                                                  RollerArray* loads) const {
  const internal::SpeedContactLaw law = MakeSpeedLaw(setup_, centrifugal_force_);
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  for (int i = 0; i < roller_count_; ++i) {
    const auto [cos_beta, sin_beta, radial, axial] = RollerAt(i, e, cos_cage, sin_cage);
    // On its line of centres a roller in its clearance leaves the inner ring alone: only the
    // roller table needs its outer contact solved.
    if (rollers == nullptr && !law.separate_angles &&
        radial * radial + axial * axial <= deflection_offset_ * deflection_offset_) {
      if (loads != nullptr) (*loads)(i) = 0;
      continue;
    }
    const internal::RollerContactState state = internal::SolveRollerContact(
        law, stiffness_.inner.stiffness, stiffness_.outer.stiffness, radial, axial, 0, 0, false);
    force += RingForce(state, cos_beta, sin_beta);
    if (loads != nullptr) (*loads)(i) = state.inner_load;
    if (rollers != nullptr) StoreRoller(state, i, rollers);
  }
  return force;
}

Eigen::Vector3d BearingForceModel::CalcSpeedDefectCorrection(const Eigen::Vector3d& e,
                                                             const BearingPose& pose,
                                                             double cos_cage, double sin_cage,
                                                             RollerLoads* rollers,
                                                             RollerArray* loads) const {
  std::array<DefectContact, kMaxRollers> contacts;
  const int count = FindDefectContacts(pose, contacts.data());
  const internal::SpeedContactLaw law = MakeSpeedLaw(setup_, centrifugal_force_);
  const double healthy_k[] = {stiffness_.inner.stiffness, stiffness_.outer.stiffness};
  Eigen::Vector3d correction = Eigen::Vector3d::Zero();
  for (int c = 0; c < count; ++c) {
    const DefectContact& contact = contacts[c];
    const int k = contact.roller;
    const auto [cos_beta, sin_beta, radial, axial] = RollerAt(k, e, cos_cage, sin_cage);
    const internal::RollerContactState healthy =
        internal::SolveRollerContact(law, healthy_k[0], healthy_k[1], radial, axial, 0, 0, false);
    // Each defected contact with its own stiffness and gap h (eq. 9), both scaled by cos ψ (eq.
    // 12).
    double k_defect[2];
    for (int slot = 0; slot < 2; ++slot) {
      k_defect[slot] = contact.depth[slot] > 0 ? contact.contact_stiffness[slot] : healthy_k[slot];
    }
    internal::RollerContactState defect = internal::SolveRollerContact(
        law, k_defect[0], k_defect[1], radial, axial, contact.depth[0], contact.depth[1], false);
    const double tilt = contact.cos_tilt[0] * contact.cos_tilt[1];
    defect.inner_load *= tilt;
    defect.outer_load *= tilt;
    correction += RingForce(defect, cos_beta, sin_beta) - RingForce(healthy, cos_beta, sin_beta);
    if (loads != nullptr) (*loads)(k) = defect.inner_load;
    if (rollers != nullptr) StoreRoller(defect, k, rollers);
  }
  return correction;
}

Eigen::Vector3d BearingForceModel::CalcSpeedForce(const Eigen::Vector3d& e, const BearingPose& pose,
                                                  double cos_cage, double sin_cage,
                                                  RollerLoads* rollers, RollerArray* loads) const {
  Eigen::Vector3d force = SumSpeedForces(e, cos_cage, sin_cage, rollers, loads);
  if (!defect_geometry_.empty()) {
    force += CalcSpeedDefectCorrection(e, pose, cos_cage, sin_cage, rollers, loads);
  }
  return force;
}

void BearingForceModel::CalcRollerGeometry(const Eigen::Vector3d& e, const BearingPose& pose,
                                           RollerGeometry* out) const {
  // Rotating precomputed base angles by the cage angle avoids 2N trig calls per sample.
  const double c = std::cos(pose.cage_angle), s = std::sin(pose.cage_angle);
  out->cos_beta = base_cos_ * c - base_sin_ * s;
  out->sin_beta = base_sin_ * c + base_cos_ * s;
  out->radial = radial0_ + e.x() * out->cos_beta + e.y() * out->sin_beta;
  out->axial = axial0_ + e.z();
  out->distance = (out->radial.square() + out->axial.square()).sqrt();
}

Eigen::Vector3d BearingForceModel::CalcForce(const Eigen::Vector3d& e,
                                             const BearingPose& pose) const {
  const double c = std::cos(pose.cage_angle), s = std::sin(pose.cage_angle);
  if (HasSpeedEffects()) [[unlikely]] {
    return CalcSpeedForce(e, pose, c, s, nullptr, nullptr);
  }
  Eigen::Vector3d force = SumHealthyForces<false>(e, c, s, nullptr);
  if (!defect_geometry_.empty()) force += CalcDefectCorrection(e, pose, c, s, nullptr, nullptr);
  return force;
}

void BearingForceModel::CalcForceBlock(const Eigen::Vector3d& e, const BearingPose* poses,
                                       int count, double* fx, double* fy, double* fz) const {
  if (HasSpeedEffects()) [[unlikely]] {
    for (int j = 0; j < count; ++j) {
      const Eigen::Vector3d force = CalcForce(e, poses[j]);
      fx[j] = force.x();
      fy[j] = force.y();
      fz[j] = force.z();
    }
    return;
  }
  static_assert(kForceBlock == internal::kHealthyBlockLanes);
  std::array<double, kForceBlock> c, s;
  for (int j = 0; j < kForceBlock; ++j) {
    const double angle = poses[std::min(j, count - 1)].cage_angle;  // spare lanes repeat the last
    c[j] = std::cos(angle);
    s[j] = std::sin(angle);
  }
  const internal::HealthyBlockLaw law{.base_cos = base_cos_.data(),
                                      .base_sin = base_sin_.data(),
                                      .axial0 = axial0_.data(),
                                      .rollers = roller_count_,
                                      .radial0 = radial0_,
                                      .ex = e.x(),
                                      .ey = e.y(),
                                      .ez = e.z(),
                                      .offset = deflection_offset_,
                                      .stiffness = stiffness_.total};
  internal::HealthyBlockSums sums;
  internal::HealthyBlockKernelForThisCpu()(law, c.data(), s.data(), &sums);
  for (int j = 0; j < count; ++j) {
    Eigen::Vector3d force(sums.x[j], sums.y[j], sums.z[j]);
    if (!defect_geometry_.empty())
      force += CalcDefectCorrection(e, poses[j], c[j], s[j], nullptr, nullptr);
    fx[j] = force.x();
    fy[j] = force.y();
    fz[j] = force.z();
  }
}

Eigen::Vector3d BearingForceModel::CalcForceAndRollerLoads(const Eigen::Vector3d& e,
                                                           const BearingPose& pose,
                                                           RollerArray* loads) const {
  const double c = std::cos(pose.cage_angle), s = std::sin(pose.cage_angle);
  loads->resize(roller_count_);
  if (HasSpeedEffects()) [[unlikely]] {
    return CalcSpeedForce(e, pose, c, s, nullptr, loads);
  }
  Eigen::Vector3d force = SumHealthyForces<true>(e, c, s, loads);
  if (!defect_geometry_.empty()) force += CalcDefectCorrection(e, pose, c, s, nullptr, loads);
  return force;
}

Eigen::Vector3d BearingForceModel::CalcForce(const Eigen::Vector3d& e, const BearingPose& pose,
                                             RollerLoads* rollers) const {
  RollerGeometry r;
  CalcRollerGeometry(e, pose, &r);
  ResizeRollers(roller_count_, rollers);
  if (HasSpeedEffects()) {
    for (int k = 0; k < roller_count_; ++k) {
      rollers->angle(k) = std::atan2(r.sin_beta(k), r.cos_beta(k));
    }
    return CalcSpeedForce(e, pose, std::cos(pose.cage_angle), std::sin(pose.cage_angle), rollers,
                          nullptr);
  }
  rollers->deflection = r.distance - deflection_offset_;
  const RollerArray compression = rollers->deflection.max(0.0);
  rollers->load = stiffness_.total * compression * compression.sqrt();
  for (int k = 0; k < roller_count_; ++k) {
    rollers->angle(k) = std::atan2(r.sin_beta(k), r.cos_beta(k));
    rollers->contact_angle(k) = std::atan2(r.axial(k), r.radial(k));
  }
  const RollerArray load_per_distance = rollers->load / r.distance;
  const RollerArray radial_part = load_per_distance * r.radial;
  Eigen::Vector3d force(-(radial_part * r.cos_beta).sum(), -(radial_part * r.sin_beta).sum(),
                        -(load_per_distance * r.axial).sum());
  if (!defect_geometry_.empty()) {
    force += CalcDefectCorrection(e, pose, std::cos(pose.cage_angle), std::sin(pose.cage_angle),
                                  &rollers->deflection, &rollers->load);
  }
  // One load through both contacts in series: the outer contact's share of the approach.
  rollers->outer_load = rollers->load;
  rollers->outer_contact_angle = rollers->contact_angle;
  rollers->outer_deflection = (rollers->load / stiffness_.outer.stiffness).pow(2.0 / 3.0);
  return force;
}

Eigen::Vector3d BearingForceModel::CalcForceAndJacobian(const Eigen::Vector3d& e,
                                                        const BearingPose& pose,
                                                        Eigen::Matrix3d* jacobian) const {
  RollerGeometry r;
  CalcRollerGeometry(e, pose, &r);
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  jacobian->setZero();
  if (HasSpeedEffects()) {
    const internal::SpeedContactLaw law = MakeSpeedLaw(setup_, centrifugal_force_);
    for (int i = 0; i < roller_count_; ++i) {
      const internal::RollerContactState state =
          internal::SolveRollerContact(law, stiffness_.inner.stiffness, stiffness_.outer.stiffness,
                                       r.radial(i), r.axial(i), 0, 0, true);
      if (!(state.inner_load > 0)) continue;
      force += RingForce(state, r.cos_beta(i), r.sin_beta(i));
      // I = (δr, δz) = I0 + P e with P = [[cos β, sin β, 0], [0, 0, 1]].
      Eigen::Matrix<double, 2, 3> p;
      p << r.cos_beta(i), r.sin_beta(i), 0, 0, 0, 1;
      *jacobian -= p.transpose() * state.ring_stiffness * p;
    }
    return force;
  }
  const double k = stiffness_.total;
  for (int i = 0; i < roller_count_; ++i) {
    const double delta = r.distance(i) - deflection_offset_;
    if (delta <= 0) continue;
    // A = |u| with u = (δr, δz) = u0 + P e, P = [[cos β, sin β, 0], [0, 0, 1]]:
    // ∇A = Pᵀû = n and ∇²A = Pᵀ(I − ûûᵀ)P / A; F_vec = −k δ^1.5 n, δ = A − const.
    const double a = r.distance(i);
    const Eigen::Vector3d n(r.radial(i) * r.cos_beta(i) / a, r.radial(i) * r.sin_beta(i) / a,
                            r.axial(i) / a);
    Eigen::Matrix<double, 2, 3> p;
    p << r.cos_beta(i), r.sin_beta(i), 0, 0, 0, 1;
    const Eigen::Vector2d u_hat(r.radial(i) / a, r.axial(i) / a);
    const Eigen::Matrix3d hessian =
        p.transpose() * (Eigen::Matrix2d::Identity() - u_hat * u_hat.transpose()) * p / a;
    const double load = k * delta * std::sqrt(delta);
    force -= load * n;
    *jacobian -= 1.5 * k * std::sqrt(delta) * n * n.transpose() + load * hessian;
  }
  return force;
}

}  // namespace srblab::engine
