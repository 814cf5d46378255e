#include "srblab/engine/force_profile.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <sstream>
#include <string>
#include <utility>

#include "srblab/engine/errors.h"

namespace srblab::engine {
namespace {

// Samples between progress callbacks: ~1 ms of work, so cancelling is prompt and cheap.
constexpr int kProgressInterval = 4096;

std::string VectorText(const Eigen::Vector3d& v) {
  std::ostringstream os;
  os << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return os.str();
}

// Checks the spec's own fields and returns the number of samples.
int ValidateProfileSpec(const ForceProfileSpec& spec) {
  if (!std::isfinite(spec.speeds.inner) || !std::isfinite(spec.speeds.outer)) {
    std::ostringstream os;
    os << "(inner " << spec.speeds.inner << ", outer " << spec.speeds.outer << ")";
    RefuseParameter("speeds", os.str(), "ring speeds must be finite, in rad/s");
  }
  if (!spec.displacement.allFinite()) {
    RefuseParameter("displacement", VectorText(spec.displacement), "must be finite, in m");
  }
  if (spec.load && !spec.load->allFinite()) {
    RefuseParameter("load", VectorText(*spec.load), "must be finite, in N");
  }
  if (!std::isfinite(spec.duration) || spec.duration <= 0) {
    RefuseParameter("duration", spec.duration, "must be positive and finite, in s");
  }
  if (!std::isfinite(spec.sample_rate) || spec.sample_rate <= 0) {
    RefuseParameter("sample_rate", spec.sample_rate, "must be positive and finite, in Hz");
  }
  if (spec.speed_profile && (spec.bearing.speed_effects.centrifugal || spec.load)) {
    RefuseParameter("speed_profile", "set",
                    "cannot be combined with speed effects or a load: both are evaluated at one "
                    "speed; give a displacement and no speed effects");
  }
  const double samples = std::round(spec.duration * spec.sample_rate);
  if (!(samples >= 2) || samples > kMaxProfileSamples) {
    RefuseParameter("duration", spec.duration,
                    "times sample_rate gives " + std::to_string(samples) +
                        " samples, which must lie in [2, " + std::to_string(kMaxProfileSamples) +
                        "]");
  }
  return static_cast<int>(samples);
}

// The displacement of a spec that prescribes a load: the healthy bearing's static equilibrium
// (docs/MODEL.md §7), kept in out.
void SolveLoadedDisplacement(const ForceProfileSpec& spec, ForceProfile* out) {
  BearingSetup healthy = spec.bearing;
  healthy.defects.clear();
  EquilibriumResult eq =
      SolveStaticEquilibrium(BearingForceModel(healthy, spec.speeds), *spec.load);
  if (!eq.IsSolutionUsable()) {
    RefuseParameter("load", VectorText(*spec.load),
                    std::string("has no usable static equilibrium (") + ToString(eq.status) +
                        "): " + eq.message + " (load in N)");
  }
  if (eq.status == EquilibriumStatus::kExceedsStaticCapacity) {
    out->warnings.push_back("load: " + eq.message);
  }
  for (const std::string& w : eq.warnings) out->warnings.push_back("load: " + w);
  out->displacement = eq.displacement;
  out->equilibrium = std::move(eq);
}

// Poses over one roller pitch at which the contact-ellipse check looks for the largest loads.
constexpr int kTruncationPoses = 16;

// docs/MODEL.md §10 at the profile's displacement: the pose of one roller pitch with the most
// loaded roller (found from the loads alone), then its full roller state.
void AddTruncationWarning(const BearingForceModel& model, const Eigen::Vector3d& e,
                          ForceProfile* out) {
  const BearingGeometry& g = model.setup().geometry;
  RollerArray loads;
  BearingPose worst;
  double worst_load = -1;
  for (int k = 0; k < kTruncationPoses; ++k) {
    const BearingPose pose{.cage_angle =
                               2 * std::numbers::pi / g.rollers_per_row * k / kTruncationPoses};
    model.CalcForceAndRollerLoads(e, pose, &loads);
    const double load = loads.head(model.roller_count()).maxCoeff();
    if (load > worst_load) worst_load = load, worst = pose;
  }
  RollerLoads rollers;
  model.CalcForce(e, worst, &rollers);
  if (auto warning = CheckContactTruncation(model, rollers)) out->warnings.push_back(*warning);
}

// Everything of a profile but its samples: rate, frequencies, defect geometry and warnings, and the
// displacement (solved from the load when the spec gives one).
ForceProfile StartProfile(const ForceProfileSpec& spec, const BearingForceModel& model,
                          const BearingMotion& motion) {
  ForceProfile out;
  out.sample_rate = spec.sample_rate;
  RingSpeeds speeds = spec.speeds;
  if (spec.speed_profile) speeds.inner = spec.speed_profile->MeanSpeed(0, spec.duration);
  out.frequencies = CalcCharacteristicFrequencies(spec.bearing.geometry, speeds);
  out.realised_frequencies = out.frequencies;
  out.cage_speed = motion.CageSpeedOver(0, spec.duration);
  if (spec.bearing.cage_slip.IsActive()) {
    out.realised_frequencies =
        CalcFrequenciesAtCageSpeed(spec.bearing.geometry, speeds, out.cage_speed.mean);
  }
  out.clearance = model.operating_clearance();
  out.centrifugal_force = model.centrifugal_force();
  out.defect_geometry = model.defect_geometry();
  for (size_t i = 0; i < out.defect_geometry.size(); ++i) {
    for (const std::string& w : out.defect_geometry[i].warnings) {
      out.warnings.push_back(IndexedName("defects", i) + ": " + w);
    }
  }
  out.displacement = spec.displacement;
  if (spec.load) SolveLoadedDisplacement(spec, &out);
  AddTruncationWarning(model, out.displacement, &out);
  return out;
}

}  // namespace

ForceProfile CalcForceProfile(const ForceProfileSpec& spec, const ProgressCallback& progress) {
  const int n = ValidateProfileSpec(spec);
  const BearingForceModel model = [&] {
    try {
      return BearingForceModel(spec.bearing, spec.speeds);  // validates the setup
    } catch (const InvalidParameter& e) {
      throw e.Within("bearing");
    }
  }();
  const int rollers = model.roller_count();
  const double roller_entries = static_cast<double>(n) * rollers;
  if (spec.keep_roller_loads && roller_entries > kMaxRollerLoadEntries) {
    RefuseParameter("keep_roller_loads", "true",
                    "would keep " + std::to_string(roller_entries) + " roller loads, more than " +
                        std::to_string(kMaxRollerLoadEntries));
  }
  const BearingMotion motion = [&] {
    try {
      return BearingMotion(spec.bearing.geometry, spec.speeds, spec.bearing.cage_slip,
                           spec.duration, spec.speed_profile);
    } catch (const InvalidParameter& e) {
      throw e.Within("bearing.cage_slip");
    }
  }();
  ForceProfile out = StartProfile(spec, model, motion);
  // The sampling loop stays here, on the profile it fills: through a pointer the compiler would
  // reload the arrays' storage after every (opaque) force evaluation (measured, a few %). For the
  // same reason a constant cage speed is read into locals: PoseAt(t) without a walk, exactly.
  const bool varying = motion.HasVaryingCageSpeed();
  const double cage_speed = motion.constant_cage_speed();
  const RingSpeeds speeds = spec.speeds;
  const double sample_rate = spec.sample_rate;
  const auto pose_at = [&](int sample) {
    const double t = sample / sample_rate;
    return varying ? motion.PoseAt(t)
                   : BearingPose{.cage_angle = cage_speed * t,
                                 .inner_ring_angle = speeds.inner * t,
                                 .outer_ring_angle = speeds.outer * t};
  };
  out.fx.resize(n);
  out.fy.resize(n);
  out.fz.resize(n);
  if (spec.keep_roller_loads) out.roller_loads.resize(n, rollers);
  const Eigen::Vector3d e = out.displacement;
  RollerArray loads;
  int done = 0;
  // Blocks of instants through the SIMD kernel; a block never straddles a progress check.
  static_assert(kProgressInterval % BearingForceModel::kForceBlock == 0);
  for (int i = 0; i < n && !spec.keep_roller_loads; i += BearingForceModel::kForceBlock) {
    if (progress && i % kProgressInterval == 0 && i > 0 && !progress(static_cast<double>(i) / n)) {
      out.cancelled = true;
      break;
    }
    const int count = std::min(BearingForceModel::kForceBlock, n - i);
    std::array<BearingPose, BearingForceModel::kForceBlock> poses;
    for (int j = 0; j < count; ++j) poses[j] = pose_at(i + j);
    model.CalcForceBlock(e, poses.data(), count, &out.fx(i), &out.fy(i), &out.fz(i));
    done = i + count;
  }
  for (int i = 0; i < n && spec.keep_roller_loads; ++i) {
    if (progress && i % kProgressInterval == 0 && i > 0 && !progress(static_cast<double>(i) / n)) {
      out.cancelled = true;
      break;
    }
    const Eigen::Vector3d f = model.CalcForceAndRollerLoads(e, pose_at(i), &loads);
    out.roller_loads.row(i) = loads.head(rollers).matrix().transpose();
    out.fx(i) = f.x();
    out.fy(i) = f.y();
    out.fz(i) = f.z();
    done = i + 1;
  }
  out.sample_count = done;
  if (out.cancelled) {
    out.fx.conservativeResize(done);
    out.fy.conservativeResize(done);
    out.fz.conservativeResize(done);
    if (spec.keep_roller_loads) out.roller_loads.conservativeResize(done, rollers);
  } else if (progress) {
    progress(1.0);
  }
  return out;
}

}  // namespace srblab::engine
