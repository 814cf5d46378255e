// Quasi-static bearing force profile over time, docs/MODEL.md §4–5 (the paper's section 4).
//
// For a prescribed inner-ring displacement e (or a prescribed load W, turned into e once by the
// static equilibrium of the healthy bearing, docs/MODEL.md §7) the bearing force
//   F(t_i) = F(e, pose(t_i)),  t_i = i / f_s,  i = 0 .. n−1,  n = round(duration · f_s)
// is sampled with constant ring speeds or an inner ring speed profile (poses from a BearingMotion:
// the ring and cage angles integrate their speeds, the cage slipped when the setup says so,
// docs/MODEL.md §3, §12, docs/SIGNALS.md §1) and the setup's defects
// (eqs. 9–12), mounting (§9) and speed effects (§11). This is the signal whose spectrum shows BPFO
// for an outer race defect and BPFI ± f_R for an inner one (spectrum.h). 20 000 samples × 42
// rollers take a few ms.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "srblab/engine/bearing_force.h"
#include "srblab/engine/equilibrium.h"
#include "srblab/engine/kinematics.h"

namespace srblab::engine {

// Called with the fraction done (0..1) every few thousand samples; return false to cancel.
using ProgressCallback = std::function<bool(double fraction_done)>;

struct ForceProfileSpec {
  BearingSetup bearing;
  RingSpeeds speeds;  // in rad/s
  // When set, the inner ring's speed over time (rad/s), replacing speeds.inner; the outer ring
  // keeps speeds.outer. The force follows the integrated angles (a quasi-static profile).
  std::optional<SpeedProfile> speed_profile;
  Eigen::Vector3d displacement = Eigen::Vector3d::Zero();  // e of the inner ring, in m
  // When set, the applied load W on the inner ring (N): e is solved from F(e) + W = 0 for the
  // healthy bearing at t = 0 and replaces `displacement`.
  std::optional<Eigen::Vector3d> load;
  double duration = 1.0;           // in s
  double sample_rate = 20000;      // f_s, in Hz
  bool keep_roller_loads = false;  // also return F_ji(t_i) of every roller
};

struct ForceProfile {
  double sample_rate = 0;                                  // f_s, in Hz
  int sample_count = 0;                                    // n samples, t_i = i / f_s
  Eigen::Vector3d displacement = Eigen::Vector3d::Zero();  // e used, in m
  std::optional<EquilibriumResult> equilibrium;            // set when the spec gave a load
  Eigen::ArrayXd fx, fy, fz;  // bearing force on the inner ring at t_i, in N
  // F_ji(t_i) in N, samples × rollers (column j·N + i), when keep_roller_loads; else empty.
  Eigen::MatrixXd roller_loads;
  // Of the spec's speeds (docs/MODEL.md §3); with a speed profile, of the record's mean speeds.
  CharacteristicFrequencies frequencies;
  // At the realised mean cage speed (§12): the lines a slipping bearing shows; = frequencies
  // without slip. Peaks are labelled against these.
  CharacteristicFrequencies realised_frequencies;
  CageSpeedStatistics cage_speed;               // realised over the record, in rad/s
  OperatingClearance clearance;                 // the model's (docs/MODEL.md §9)
  double centrifugal_force = 0;                 // F_c of every roller, in N (§11)
  std::vector<DefectGeometry> defect_geometry;  // of bearing.defects, in order
  std::vector<std::string> warnings;
  bool cancelled = false;  // the callback stopped it: arrays hold the first sample_count samples
};

// Most samples one profile may have (memory and time guard; 1e7 = 500 s at 20 kHz).
inline constexpr long kMaxProfileSamples = 10'000'000;
// Most roller-load entries (samples × rollers) one profile may keep, 400 MB of doubles.
inline constexpr long kMaxRollerLoadEntries = 50'000'000;

// Samples the bearing force of the spec (see the header comment).
// @throws InvalidParameter naming the field: non-finite speeds, displacement or load;
//   duration or sample_rate not positive and finite; fewer than 2 or more than
//   kMaxProfileSamples samples (or kMaxRollerLoadEntries roller loads); a speed profile with
//   speed effects ("speed_profile": they are for one speed) or a load (solved at one speed);
//   an invalid bearing setup
//   ("bearing.<field>" as ValidateBearingSetup); a load whose static equilibrium is not usable
//   (zero load, no convergence).
ForceProfile CalcForceProfile(const ForceProfileSpec& spec, const ProgressCallback& progress = {});

}  // namespace srblab::engine
