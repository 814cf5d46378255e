// Static equilibrium of a loaded bearing, docs/MODEL.md §7 (beyond the paper).
//
// Given an applied load W on the inner ring, find the displacement e with F(e) + W = 0 by damped
// Newton on the 3×3 system with the analytic Jacobian, starting outside the clearance in the load
// direction. The outcome is a result, not an exception (like Ceres' Solver::Summary): a load of
// zero with clearance has no unique solution, and a load may exceed what the races can carry
// elastically (ISO 76 static limit on the contact pressure).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "srblab/engine/bearing_force.h"

namespace srblab::engine {

enum class EquilibriumStatus {
  kConverged,              // F(e) + W = 0 to tolerance (with a preload and no load: e = 0)
  kZeroLoad,               // no load: with clearance the ring floats anywhere inside it
  kExceedsStaticCapacity,  // converged, but the peak contact pressure exceeds the ISO 76 limit
  kNoConvergence,          // Newton stalled or ran out of iterations
};

struct EquilibriumOptions {
  int max_iterations = 100;
  // |F(e) + W| ≤ tol · |W|; δ loses ~5 digits to cancellation, so ~1e-12 is the rounding floor.
  double relative_tolerance = 1e-10;
};

struct EquilibriumResult {
  EquilibriumStatus status = EquilibriumStatus::kNoConvergence;
  std::string message;
  int iterations = 0;
  Eigen::Vector3d displacement = Eigen::Vector3d::Zero();   // e, in m
  Eigen::Vector3d bearing_force = Eigen::Vector3d::Zero();  // F(e), in N
  double residual = 0;                                      // |F(e) + W|, in N
  Eigen::Matrix3d stiffness = Eigen::Matrix3d::Zero();      // K = −∂F/∂e, in N/m
  RollerLoads rollers;
  double max_roller_load = 0;  // in N, over both contacts
  // Peak pressure over both contacts of every roller, truncated by the roller length (§10), in Pa.
  double max_contact_pressure = 0;
  // Allowed but worth knowing: contact ellipses longer than the roller (CheckContactTruncation).
  std::vector<std::string> warnings;

  // A displacement that satisfies the equations (possibly beyond the static capacity).
  bool IsSolutionUsable() const {
    return status == EquilibriumStatus::kConverged ||
           status == EquilibriumStatus::kExceedsStaticCapacity;
  }
};

const char* ToString(EquilibriumStatus status);

// Peak contact pressure over both contacts of every roller of an evaluation (CalcForce with
// rollers), each contact at its own load, truncated by the roller length (§10), in Pa.
double CalcPeakContactPressure(const BearingForceModel& model, const RollerLoads& rollers);

// docs/MODEL.md §10: when a contact's ellipse (2a, CalcContactEllipse) is longer than the roller,
// a warning naming how many rollers are truncated and the most loaded one, its row, index, load
// and ellipse; empty when every ellipse fits.
std::optional<std::string> CheckContactTruncation(const BearingForceModel& model,
                                                  const RollerLoads& rollers);

// Solves F(e) + load = 0 for the healthy bearing at the given pose; load in N.
EquilibriumResult SolveStaticEquilibrium(const BearingForceModel& model,
                                         const Eigen::Vector3d& load, const BearingPose& pose = {},
                                         const EquilibriumOptions& options = {});

}  // namespace srblab::engine
