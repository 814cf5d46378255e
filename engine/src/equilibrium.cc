#include "srblab/engine/equilibrium.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

namespace srblab::engine {
namespace {

// Backtracking halvings per Newton step before the step is declared stalled.
constexpr int kMaxLineSearchHalvings = 40;
// Contact search along the load direction: 60 doublings of the clearance reach any geometry,
// 60 bisections resolve the contact point to rounding.
constexpr int kMaxContactSearchDoublings = 60;
constexpr int kContactSearchBisections = 60;
// Regularisation of a rank-deficient Jacobian relative to its size (few rollers in contact).
constexpr double kJacobianRegularisation = 1e-8;

// Start outside the clearance in the load direction: find where the first roller touches along
// that direction (doubling, then bisection; the axial play is several times the radial one), then
// add the compression of a quarter of the rollers sharing the load equally (a Stribeck-like
// guess; Newton does the rest).
Eigen::Vector3d InitialGuess(const BearingForceModel& model, const Eigen::Vector3d& load,
                             const BearingPose& pose) {
  const Eigen::Vector3d direction = load.normalized();
  RollerLoads rollers;
  auto touches = [&](double t) {
    model.CalcForce(direction * t, pose, &rollers);
    return rollers.deflection.maxCoeff() > 0;
  };
  double lo = 0, hi = std::max(model.operating_clearance().operating, 1e-9);
  for (int i = 0; i < kMaxContactSearchDoublings && !touches(hi); ++i) {
    lo = hi;
    hi *= 2;
  }
  for (int i = 0; i < kContactSearchBisections; ++i) {
    const double mid = 0.5 * (lo + hi);
    (touches(mid) ? hi : lo) = mid;
  }
  const double sharing = std::max(1.0, model.roller_count() / 4.0);
  const double per_roller = load.norm() / sharing;
  const double compression = std::pow(per_roller / model.contact_stiffness().total, 2.0 / 3.0);
  return direction * (hi + compression);
}

// Status, message, peak loads and pressure and the warnings of a solved displacement (result's
// rollers, residual and iterations filled).
void FinishResult(const BearingForceModel& model, double load_norm, double tolerance,
                  EquilibriumResult* result) {
  result->max_roller_load =
      std::max(result->rollers.load.maxCoeff(), result->rollers.outer_load.maxCoeff());
  result->max_contact_pressure = CalcPeakContactPressure(model, result->rollers);
  if (auto warning = CheckContactTruncation(model, result->rollers)) {
    result->warnings.push_back(*warning);
  }
  std::ostringstream os;
  if (result->residual > tolerance && load_norm > 0) {
    result->status = EquilibriumStatus::kNoConvergence;
    os << "no equilibrium found: residual " << result->residual << " N after " << result->iterations
       << " Newton iterations (load " << load_norm << " N)";
  } else if (result->max_contact_pressure > kIso76RollerPressureLimit) {
    result->status = EquilibriumStatus::kExceedsStaticCapacity;
    os << "load exceeds the static capacity: peak contact pressure "
       << result->max_contact_pressure / 1e6 << " MPa > " << kIso76RollerPressureLimit / 1e6
       << " MPa (ISO 76), the races would deform permanently";
  } else {
    result->status = EquilibriumStatus::kConverged;
    os << (load_norm > 0 ? "converged in " + std::to_string(result->iterations) + " iterations"
                         : std::string("preloaded and unloaded: centred, e = 0"));
  }
  result->message = os.str();
}

}  // namespace

double CalcPeakContactPressure(const BearingForceModel& model, const RollerLoads& rollers) {
  const BearingGeometry& g = model.setup().geometry;
  const double e_eff = EffectiveModulus(g.roller_material, g.ring_material);
  const ContactStiffness& s = model.contact_stiffness();
  return std::max(
      CalcRollerContactPressure(s.inner, e_eff, rollers.load.maxCoeff(), g.roller_length),
      CalcRollerContactPressure(s.outer, e_eff, rollers.outer_load.maxCoeff(), g.roller_length));
}

std::optional<std::string> CheckContactTruncation(const BearingForceModel& model,
                                                  const RollerLoads& rollers) {
  const BearingGeometry& g = model.setup().geometry;
  const double e_eff = EffectiveModulus(g.roller_material, g.ring_material);
  const ContactStiffness& s = model.contact_stiffness();
  const double limits[] = {CalcTruncationLoad(s.inner, e_eff, g.roller_length),
                           CalcTruncationLoad(s.outer, e_eff, g.roller_length)};
  const RollerArray* loads[] = {&rollers.load, &rollers.outer_load};
  int truncated = 0, worst = -1, worst_contact = 0;
  double worst_ratio = 1;
  for (int k = 0; k < rollers.load.size(); ++k) {
    bool counted = false;
    for (int c = 0; c < 2; ++c) {
      const double ratio = (*loads[c])(k) / limits[c];
      if (!(ratio > 1)) continue;
      if (!counted) ++truncated;
      counted = true;
      if (ratio > worst_ratio) worst_ratio = ratio, worst = k, worst_contact = c;
    }
  }
  if (truncated == 0) return std::nullopt;
  const PointContact& contact = worst_contact == 0 ? s.inner : s.outer;
  const double load = (*loads[worst_contact])(worst);
  const double length = 2 * CalcContactEllipse(contact, e_eff, load).semi_axis_along_roller;
  std::ostringstream os;
  os.precision(4);
  os << truncated
     << " roller(s) have a contact ellipse longer than the roller (l = " << g.roller_length * 1e3
     << " mm); the most loaded, roller " << worst % g.rollers_per_row << " of row "
     << worst / g.rollers_per_row + 1 << " at " << load << " N, has 2a = " << length * 1e3
     << " mm at the " << (worst_contact == 0 ? "inner" : "outer")
     << " race: Hertz's point contact does not hold there (the real contact is a truncated, "
        "stiffer line contact with edge stresses); its forces are those of the untruncated "
        "ellipse (docs/MODEL.md §10)";
  return os.str();
}

const char* ToString(EquilibriumStatus status) {
  switch (status) {
    case EquilibriumStatus::kConverged:
      return "converged";
    case EquilibriumStatus::kZeroLoad:
      return "zero_load";
    case EquilibriumStatus::kExceedsStaticCapacity:
      return "exceeds_static_capacity";
    case EquilibriumStatus::kNoConvergence:
      return "no_convergence";
  }
  return "unknown";
}

EquilibriumResult SolveStaticEquilibrium(const BearingForceModel& model,
                                         const Eigen::Vector3d& load, const BearingPose& pose,
                                         const EquilibriumOptions& options) {
  EquilibriumResult result;
  const double load_norm = load.norm();
  if (!(load_norm > 0) && model.operating_clearance().operating < 0) {
    // A preloaded bearing is centred: every roller of a row is compressed alike and e = 0 has
    // no net force (the rows balance each other axially).
    result.bearing_force = model.CalcForce(Eigen::Vector3d::Zero(), pose, &result.rollers);
    Eigen::Matrix3d jacobian;
    model.CalcForceAndJacobian(Eigen::Vector3d::Zero(), pose, &jacobian);
    result.stiffness = -jacobian;
    result.residual = result.bearing_force.norm();
    FinishResult(model, load_norm, 0.0, &result);
    return result;
  }
  if (!(load_norm > 0)) {
    result.status = EquilibriumStatus::kZeroLoad;
    result.message =
        "zero load: with clearance the inner ring has no unique position (e = 0 returned)";
    model.CalcForce(Eigen::Vector3d::Zero(), pose, &result.rollers);
    return result;
  }
  const double tolerance = options.relative_tolerance * load_norm;
  Eigen::Vector3d e = InitialGuess(model, load, pose);
  Eigen::Matrix3d jacobian;
  Eigen::Vector3d residual = model.CalcForceAndJacobian(e, pose, &jacobian) + load;
  double residual_norm = residual.norm();
  for (result.iterations = 0;
       result.iterations < options.max_iterations && residual_norm > tolerance;
       ++result.iterations) {
    const Eigen::FullPivLU<Eigen::Matrix3d> lu(jacobian);
    Eigen::Vector3d step;
    if (lu.rank() == 3) {
      step = -lu.solve(residual);
    } else {
      // Too few rollers in contact to fix every direction: a Levenberg–Marquardt step.
      const double mu = kJacobianRegularisation * jacobian.norm() + 1e-300;
      step = (-jacobian + mu * Eigen::Matrix3d::Identity()).lu().solve(residual);
    }
    double scale = 1.0;
    bool improved = false;
    for (int h = 0; h < kMaxLineSearchHalvings; ++h, scale *= 0.5) {
      const Eigen::Vector3d trial = e + scale * step;
      Eigen::Matrix3d trial_jacobian;
      const Eigen::Vector3d trial_residual =
          model.CalcForceAndJacobian(trial, pose, &trial_jacobian) + load;
      if (trial_residual.norm() < residual_norm) {
        e = trial;
        jacobian = trial_jacobian;
        residual = trial_residual;
        residual_norm = residual.norm();
        improved = true;
        break;
      }
    }
    if (!improved) break;
  }
  result.displacement = e;
  result.residual = residual_norm;
  result.stiffness = -jacobian;
  result.bearing_force = model.CalcForce(e, pose, &result.rollers);
  FinishResult(model, load_norm, tolerance, &result);
  return result;
}

}  // namespace srblab::engine
