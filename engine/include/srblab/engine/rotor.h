// Rigid rotor on two spherical roller bearings: mass properties, static equilibrium under gravity
// and the transient response, docs/MODEL.md §8 (the paper's section 5, eq. 15) and docs/ROTOR.md.
//
// The rotor is a rigid body built from coaxial cylindrical segments and optional rigid discs, with
// five degrees of freedom at its centre of mass, q = (x, y, z, θx, θy) (y up, z the shaft axis):
//   m ẍ = Σ F_x,k + F_u,x          m ÿ = Σ F_y,k + F_u,y − m g        m z̈ = Σ F_z,k
//   I_t θ̈x + I_p Ω θ̇y = M_x = −Σ z_k F_y,k − z_u F_u,y
//   I_t θ̈y − I_p Ω θ̇x = M_y =  Σ z_k F_x,k + z_u F_u,x
// i.e. M q̈ + (C + Ω G) q̇ + K q = F(t, q, q̇) with the bearings' nonlinear forces in F. Bearing k
// sits at z_k from the centre of mass; its inner ring moves by e_x = x + z_k θy, e_y = y − z_k θx,
// e_z = z relative to the outer ring (minus the housing's displacement h_k when the housing has its
// own mass on a spring–damper support: m_h ḧ_k = −F_k − K_S h_k − C_S ḣ_k − m_h g ŷ). The bearing
// force is F_k = BearingForceModel::CalcForce(e_k, PoseAtTime(t)) − c_b ∘ ė_k (docs/MODEL.md §4–5,
// the inner ring turning at Ω, the outer ring stationary), F_u = m_u e_u Ω² (cos, sin)(Ω t + φ_u)
// the unbalance. The first-order state is integrated with Boost.Odeint's Dormand–Prince 5(4) with
// dense output sampled at a fixed rate, starting from the static equilibrium under gravity (solved
// by Newton with each bearing's analytic Jacobian); a run-in is discarded.
//
// Numerical outcomes (cancelled, wall time exceeded, step size underflow, static equilibrium not
// found) are reported in TransientSummary, like Ceres' Solver::Summary; invalid inputs throw
// InvalidParameter (errors.h) naming the field (e.g. "bearings[1].position").
#pragma once

#include <Eigen/Core>
#include <array>
#include <functional>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "srblab/engine/bearing_force.h"
#include "srblab/engine/speed_profile.h"

namespace srblab::engine {

// Density of the paper's shaft steel, in kg/m³ (Table 4).
inline constexpr double kSteelDensity = 7850;
// Standard gravity, in m/s² (docs/MODEL.md §8).
inline constexpr double kStandardGravity = 9.81;
// Default viscous bearing damping c_b in each of x, y, z, in N·s/m (docs/MODEL.md §8).
inline constexpr double kDefaultBearingDamping = 2000;

// A coaxial hollow or solid cylinder; segments are stacked along +z from the shaft start (z = 0).
struct RotorSegment {
  double length = 0;               // in m
  double outer_diameter = 0;       // in m
  double inner_diameter = 0;       // bore, in m (0: solid)
  double density = kSteelDensity;  // in kg/m³
};

// A rigid disc (impeller, coupling half, ...) mounted on the shaft.
struct RotorDisc {
  double mass = 0;                // in kg
  double transverse_inertia = 0;  // about a diameter through its own centre, in kg·m²
  double polar_inertia = 0;       // about the shaft axis, in kg·m²
  double position = 0;            // axial position of its centre from the shaft start, in m
};

struct Rotor {
  std::vector<RotorSegment> segments;
  std::vector<RotorDisc> discs;
};

struct MassProperties {
  double length = 0;              // total shaft length Σ L_i, in m
  double mass = 0;                // m, in kg
  double centre_of_mass = 0;      // axial position from the shaft start, in m
  double transverse_inertia = 0;  // I_t about a diameter through the centre of mass, in kg·m²
  double polar_inertia = 0;       // I_p about the shaft axis, in kg·m²
};

// The paper's Table 4 read as a stepped steel shaft, 600 mm long:
// Ø70 × 100, Ø80 × 60, Ø88 × 280, Ø80 × 60, Ø70 × 100 mm, 7850 kg/m³, no discs (the stations
// l1 = 100, l2 = 130, l3 = 160 mm from each end: steps at l1 and l3, bearings at l2).
Rotor PaperRotor();
// Centres of the Ø80 bearing seats of PaperRotor(), from the shaft start: 0.130 m and 0.470 m.
std::array<double, 2> PaperBearingPositions();

// Mass, centre of mass, transverse and polar inertia of segments and discs (parallel-axis theorem):
// per segment m = ρ π (D² − d²) L / 4, I_t = m ((D² + d²)/16 + L²/12), I_p = m (D² + d²)/8.
// @throws InvalidParameter naming the offending field ("segments[2].outer_diameter", ...).
MassProperties CalcMassProperties(const Rotor& rotor);

// Housing (outer ring carrier) of one bearing. mass = 0: rigid, fixed to ground.
struct HousingSupport {
  double mass = 0;                                      // m_h, in kg
  Eigen::Vector3d stiffness = Eigen::Vector3d::Zero();  // K_S per direction x, y, z, in N/m
  Eigen::Vector3d damping = Eigen::Vector3d::Zero();    // C_S per direction, in N·s/m
};

struct RotorBearing {
  BearingSetup setup;   // geometry, contact model, defects, roller-0 angle, row stagger
  double position = 0;  // axial position of the bearing centre from the shaft start, in m
  HousingSupport housing;
  // c_b per direction on the bearing point's velocity relative to the housing, in N·s/m.
  Eigen::Vector3d damping = Eigen::Vector3d::Constant(kDefaultBearingDamping);
};

// Both bearings of the paper's rotor: default 22216-EK, rigid housings, at PaperBearingPositions().
std::array<RotorBearing, 2> PaperRotorBearings();

// Rotating unbalance F_u = m_u e_u Ω² (cos(Ω t + phase), sin(Ω t + phase), 0).
struct Unbalance {
  double mass = 0;                 // m_u, in kg
  double eccentricity = 0;         // e_u, in m
  double phase = 0;                // angle of the unbalance from +x at t = 0, in rad
  std::optional<double> position;  // axial position from the shaft start, in m; empty: the CoM
};

// A static external force on the rotor, fixed in space: what loads a real rig beyond the shaft's
// own weight (a loading device pulling on a station, a belt or coupling force, the weight of a
// part not modelled as a disc). It acts at the shaft axis at its axial station, so it adds the
// moments M_x = −(z_l − z_cm) F_y and M_y = (z_l − z_cm) F_x about the centre of mass.
struct RotorLoad {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  // (F_x, F_y, F_z) on the rotor, in N
  double position = 0;                              // axial station from the shaft start, in m
};

// Rotor coordinates (x, y, z, θx, θy) at the centre of mass: m and rad (or m/s and rad/s).
using RotorVector = Eigen::Matrix<double, 5, 1>;

struct TransientSpec {
  Rotor rotor = PaperRotor();
  // bearings[0] is bearing 1, nearer the shaft start; positions must increase.
  std::array<RotorBearing, 2> bearings = PaperRotorBearings();
  // Ω, rotor (inner ring) speed, in rad/s: the paper's 750 rpm, 12.5 revolutions per second.
  double speed = 2 * std::numbers::pi * 12.5;
  // When set, Ω(t) in rad/s replacing `speed`, over the integration's time (t = 0 at the start
  // of the run-in): the rings, the cages, the unbalance m_u e_u (Ω² radial + Ω̇ tangential) and
  // the gyroscopic moment I_p Ω follow it (docs/SIGNALS.md §1).
  std::optional<SpeedProfile> speed_profile;
  double duration = 1.0;             // recorded time after the run-in, in s
  double run_in = 0.1;               // simulated and discarded before recording, in s
  double sample_rate = 20000;        // output rate, in Hz (dense output, not the step size)
  double relative_tolerance = 1e-4;  // Dormand–Prince local error control
  // Absolute error per state component: displacements in m, angles in rad, velocities in m/s.
  double absolute_tolerance = 1e-8;
  double max_step = 0;                // upper bound on the integrator's step, in s; 0: none
  double gravity = kStandardGravity;  // g acting along −y, in m/s²
  Unbalance unbalance;
  std::vector<RotorLoad> loads;  // static external forces, in the static equilibrium and throughout
  // > 0 replaces both bearings by linear isotropic springs F = −k e (x, y, z), in N/m: the linear
  // reference case of the tests (the damping c_b still acts).
  double linear_bearing_stiffness = 0;
  // Added to the static equilibrium to start a free response (q in m/rad, q̇ in m/s and rad/s).
  RotorVector initial_displacement_offset = RotorVector::Zero();
  RotorVector initial_velocity = RotorVector::Zero();
};

struct TransientOptions {
  // Called with the simulated fraction 0..1 (run-in included), at least every 1 %, from the
  // integration loop's thread.
  std::function<void(double)> progress;
  // Polled after every accepted step; returning true stops the run (kCancelled).
  std::function<bool()> cancel_requested;
  double wall_time_limit = 0;  // in s; 0: no limit
};

// Static equilibrium of the rotor under gravity and the static loads (unbalance excluded) at the
// pose of t = 0.
struct RotorEquilibrium {
  bool converged = false;
  std::string message;
  int iterations = 0;
  RotorVector displacement = RotorVector::Zero();  // q at the centre of mass, in m and rad
  std::array<Eigen::Vector3d, 2> housing_displacement{Eigen::Vector3d::Zero(),
                                                      Eigen::Vector3d::Zero()};  // absolute, m
  std::array<Eigen::Vector3d, 2> bearing_displacement{Eigen::Vector3d::Zero(),
                                                      Eigen::Vector3d::Zero()};  // e_k, in m
  std::array<Eigen::Vector3d, 2> bearing_force{Eigen::Vector3d::Zero(),
                                               Eigen::Vector3d::Zero()};  // on the rotor, in N
  double residual = 0;  // largest out-of-balance acceleration |M⁻¹ R|∞, in m/s² or rad/s²
};

// Solves the static equilibrium by Newton with each bearing's analytic Jacobian (healthy races;
// the residual includes defects), starting from the lever-rule load share on each bearing.
// @throws InvalidParameter naming an invalid field of spec.
RotorEquilibrium SolveRotorStaticEquilibrium(const TransientSpec& spec);

enum class TransientTermination {
  kCompleted,         // every sample recorded
  kCancelled,         // TransientOptions::cancel_requested returned true
  kWallTimeExceeded,  // TransientOptions::wall_time_limit reached
  kStepUnderflow,     // the error control could not find a step (stiff, diverging or non-finite)
};

const char* ToString(TransientTermination termination);

struct TransientSummary {
  TransientTermination termination = TransientTermination::kCompleted;
  std::string message;
  long rhs_evaluations = 0;     // right-hand-side evaluations by the integrator
  long output_evaluations = 0;  // extra evaluations at the output samples (forces, accelerations)
  long accepted_steps = 0;
  long rejected_steps = 0;
  double simulated_time = 0;  // time reached, in s (run-in included)
  double wall_time = 0;       // in s
  int samples = 0;            // samples recorded (fewer than requested unless completed)
  RotorEquilibrium initial_equilibrium;

  bool IsSolutionUsable() const { return termination == TransientTermination::kCompleted; }
};

// A vector quantity sampled at the output rate, one array per component.
struct Signal3 {
  Eigen::ArrayXd x, y, z;
};

struct BearingResponse {
  // Bearing point of the rotor relative to its housing (e_k and its derivatives), in m, m/s, m/s².
  // Accelerations are kinematic (zero at rest), not an accelerometer's reading.
  Signal3 displacement, velocity, acceleration;
  // Bearing force on the rotor, contact plus viscous damping c_b, in N (the housing gets −force).
  Signal3 force;
  // Housing absolute motion, in m, m/s, m/s²; empty arrays for a rigid housing.
  Signal3 housing_displacement, housing_velocity, housing_acceleration;
};

struct TransientResult {
  TransientSummary summary;
  MassProperties mass_properties;
  double sample_rate = 0;  // in Hz
  double start_time = 0;   // time of sample 0 (= run-in), in s; sample i is at start + i / rate
  std::array<BearingResponse, 2> bearings;
  // Rotor coordinates at the centre of mass, one array per q component (x, y, z, θx, θy).
  std::array<Eigen::ArrayXd, 5> displacement, velocity;
};

// Checks every field of spec and options SimulateTransient uses, without integrating (the bearing
// force models are built, so defects are checked too): a request is refused before any work.
// @throws InvalidParameter naming the invalid field.
void ValidateTransientSpec(const TransientSpec& spec, const TransientOptions& options = {});

// Integrates the rotor from its static equilibrium for run_in + duration and samples the response
// after the run-in. Numerical outcomes are in result.summary; on early termination the arrays hold
// the samples recorded so far.
// @throws InvalidParameter naming an invalid field of spec or options.
TransientResult SimulateTransient(const TransientSpec& spec, const TransientOptions& options = {});

}  // namespace srblab::engine
