#include "internal/rotor_model.h"

#include <cmath>
#include <string>

#include "srblab/engine/errors.h"

namespace srblab::engine::internal {
namespace {

constexpr const char* kNonNegative = "must be finite and >= 0";

std::string Indexed(const char* array, std::size_t i, const char* field) {
  return IndexedName(array, i) + "." + field;
}

// Each component of a per-direction vector (x, y, z) must be finite and > 0 (or >= 0).
void ValidateComponents(const Eigen::Vector3d& v, const std::string& field, bool positive) {
  static constexpr const char* kAxis[] = {".x", ".y", ".z"};
  for (int c = 0; c < 3; ++c) {
    const bool ok = std::isfinite(v(c)) && (positive ? v(c) > 0 : v(c) >= 0);
    RequireParameter(ok, field + kAxis[c], v(c),
                     positive ? "must be finite and > 0" : kNonNegative);
  }
}

void ValidateUnbalance(const Unbalance& ub, double shaft_length) {
  RequireParameter(std::isfinite(ub.mass) && ub.mass >= 0, "unbalance.mass", ub.mass, kNonNegative);
  RequireParameter(std::isfinite(ub.eccentricity) && ub.eccentricity >= 0, "unbalance.eccentricity",
                   ub.eccentricity, kNonNegative);
  RequireParameter(std::isfinite(ub.phase), "unbalance.phase", ub.phase, "must be finite");
  if (ub.position) {
    RequireParameter(*ub.position >= 0 && *ub.position <= shaft_length, "unbalance.position",
                     *ub.position, "must lie on the shaft, within [0, total segment length]");
  }
}

void ValidateBearingSupports(const std::array<RotorBearing, 2>& bearings, double shaft_length) {
  for (std::size_t k = 0; k < bearings.size(); ++k) {
    const RotorBearing& b = bearings[k];
    RequireParameter(b.position >= 0 && b.position <= shaft_length,
                     Indexed("bearings", k, "position"), b.position,
                     "must lie on the shaft, within [0, total segment length]");
    ValidateComponents(b.damping, Indexed("bearings", k, "damping"), false);
    const HousingSupport& h = b.housing;
    RequireParameter(std::isfinite(h.mass) && h.mass >= 0, Indexed("bearings", k, "housing.mass"),
                     h.mass, "must be finite and >= 0 (0: rigid housing)");
    if (h.mass > 0) {
      ValidateComponents(h.stiffness, Indexed("bearings", k, "housing.stiffness"), true);
      ValidateComponents(h.damping, Indexed("bearings", k, "housing.damping"), false);
    }
  }
  RequireParameter(bearings[1].position > bearings[0].position, "bearings[1].position",
                   bearings[1].position, "must be greater than bearings[0].position");
}

// Every field of the spec the equations of motion use, except the rotor (CalcMassProperties).
void ValidateRotorSpec(const TransientSpec& spec, double shaft_length) {
  RequireParameter(std::isfinite(spec.speed), "speed", spec.speed, "must be finite");
  RequireParameter(std::isfinite(spec.gravity), "gravity", spec.gravity, "must be finite");
  RequireParameter(
      std::isfinite(spec.linear_bearing_stiffness) && spec.linear_bearing_stiffness >= 0,
      "linear_bearing_stiffness", spec.linear_bearing_stiffness, kNonNegative);
  ValidateUnbalance(spec.unbalance, shaft_length);
  for (std::size_t i = 0; i < spec.loads.size(); ++i) {
    const RotorLoad& load = spec.loads[i];
    RequireParameter(
        std::isfinite(load.position) && load.position >= 0 && load.position <= shaft_length,
        Indexed("loads", i, "position"), load.position,
        "must lie on the shaft, within [0, total segment length]");
    static constexpr const char* kAxis[] = {".x", ".y", ".z"};
    for (int c = 0; c < 3; ++c) {
      RequireParameter(std::isfinite(load.force(c)), Indexed("loads", i, "force") + kAxis[c],
                       load.force(c), "must be finite");
    }
  }
  for (int c = 0; c < kRotorDofs; ++c) {
    RequireParameter(std::isfinite(spec.initial_displacement_offset(c)),
                     "initial_displacement_offset", spec.initial_displacement_offset(c),
                     "must be finite");
    RequireParameter(std::isfinite(spec.initial_velocity(c)), "initial_velocity",
                     spec.initial_velocity(c), "must be finite");
  }
  ValidateBearingSupports(spec.bearings, shaft_length);
  if (spec.speed_profile) {
    for (std::size_t k = 0; k < spec.bearings.size(); ++k) {
      if (spec.bearings[k].setup.speed_effects.centrifugal) {
        RefuseParameter("speed_profile", "set",
                        "cannot be combined with speed effects (" +
                            Indexed("bearings", k, "setup.speed_effects") +
                            "): they are evaluated at one speed");
      }
    }
  }
}

}  // namespace

RotorModel::RotorModel(const TransientSpec& spec) : mass_(CalcMassProperties(spec.rotor)) {
  ValidateRotorSpec(spec, mass_.length);
  const Unbalance& ub = spec.unbalance;
  speeds_ = {.inner = spec.speed, .outer = 0};
  gravity_ = spec.gravity;
  linear_stiffness_ = spec.linear_bearing_stiffness;
  speed_profile_ = spec.speed_profile;
  unbalance_moment_ = ub.mass * ub.eccentricity;
  unbalance_force_ = unbalance_moment_ * spec.speed * spec.speed;
  unbalance_phase_ = ub.phase;
  unbalance_offset_ = ub.position.value_or(mass_.centre_of_mass) - mass_.centre_of_mass;
  for (const RotorLoad& load : spec.loads) {
    const double z = load.position - mass_.centre_of_mass;
    load_force_ += load.force;
    load_moment_x_ -= z * load.force.y();  // like a bearing force: M_x = −z F_y, M_y = z F_x
    load_moment_y_ += z * load.force.x();
  }
  for (std::size_t k = 0; k < spec.bearings.size(); ++k) {
    const RotorBearing& b = spec.bearings[k];
    try {
      bearings_.push_back({.model = BearingForceModel(b.setup, speeds_),
                           .motion = BearingMotion(b.setup.geometry, speeds_, b.setup.cage_slip,
                                                   spec.run_in + spec.duration, speed_profile_),
                           .z = b.position - mass_.centre_of_mass,
                           .housing = -1,
                           .damping = b.damping,
                           .support = b.housing});
    } catch (const InvalidParameter& e) {
      throw e.Within(Indexed("bearings", k, "setup"));
    }
    if (b.housing.mass > 0) {
      bearings_.back().housing = dofs_;
      dofs_ += 3;
    }
  }
}

void RotorModel::CalcAcceleration(double t, const double* u, const double* v, double* a,
                                  bool with_unbalance,
                                  std::array<Eigen::Vector3d, 2>* forces) const {
  Eigen::Vector3d total = Eigen::Vector3d::Zero();
  double moment_x = 0, moment_y = 0;
  for (std::size_t k = 0; k < bearings_.size(); ++k) {
    const Bearing& b = bearings_[k];
    const Eigen::Vector3d e = BearingPoint(u, b.z, b.housing);
    const Eigen::Vector3d e_dot = BearingPoint(v, b.z, b.housing);
    Eigen::Vector3d f = linear_stiffness_ > 0 ? Eigen::Vector3d(-linear_stiffness_ * e)
                                              : b.model.CalcForce(e, b.motion.PoseAt(t));
    f -= b.damping.cwiseProduct(e_dot);
    total += f;
    moment_x -= b.z * f.y();  // M_x = −Σ z_k F_y,k
    moment_y += b.z * f.x();  // M_y = Σ z_k F_x,k
    if (b.housing >= 0) {
      const HousingSupport& s = b.support;
      for (int c = 0; c < 3; ++c) {
        const int i = b.housing + c;
        a[i] = (-f(c) - s.stiffness(c) * u[i] - s.damping(c) * v[i]) / s.mass;
      }
      a[b.housing + 1] -= gravity_;
    }
    if (forces) (*forces)[k] = f;
  }
  if (with_unbalance && speed_profile_ && unbalance_moment_ > 0) {
    // F = m_u e_u (Ω² r̂ + Ω̇ t̂) of the unbalance at angle θ(t) + phase.
    const double angle = speed_profile_->AngleAt(t) + unbalance_phase_;
    const double omega = speed_profile_->SpeedAt(t), alpha = speed_profile_->AccelerationAt(t);
    const double radial = unbalance_moment_ * omega * omega, tangential = unbalance_moment_ * alpha;
    const double c = std::cos(angle), s = std::sin(angle);
    const double fx = radial * c - tangential * s, fy = radial * s + tangential * c;
    total.x() += fx;
    total.y() += fy;
    moment_x -= unbalance_offset_ * fy;
    moment_y += unbalance_offset_ * fx;
  } else if (with_unbalance && unbalance_force_ > 0) {
    const double angle = speeds_.inner * t + unbalance_phase_;
    const double fx = unbalance_force_ * std::cos(angle), fy = unbalance_force_ * std::sin(angle);
    total.x() += fx;
    total.y() += fy;
    moment_x -= unbalance_offset_ * fy;
    moment_y += unbalance_offset_ * fx;
  }
  total += load_force_;
  moment_x += load_moment_x_;
  moment_y += load_moment_y_;
  const double shaft_speed = speed_profile_ ? speed_profile_->SpeedAt(t) : speeds_.inner;
  const double gyro = mass_.polar_inertia * shaft_speed;  // I_p Ω
  a[0] = total.x() / mass_.mass;
  a[1] = total.y() / mass_.mass - gravity_;
  a[2] = total.z() / mass_.mass;
  a[3] = (moment_x - gyro * v[4]) / mass_.transverse_inertia;  // I_t θ̈x + I_p Ω θ̇y = M_x
  a[4] = (moment_y + gyro * v[3]) / mass_.transverse_inertia;  // I_t θ̈y − I_p Ω θ̇x = M_y
}

}  // namespace srblab::engine::internal
