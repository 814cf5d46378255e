// The rotor's transient response (docs/MODEL.md §8): Dormand–Prince 5(4) with dense output from
// the static equilibrium, sampled at a fixed rate after a run-in.
#include <algorithm>
#include <boost/numeric/odeint.hpp>
#include <boost/numeric/odeint/external/eigen/eigen.hpp>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include "internal/rotor_model.h"
#include "srblab/engine/errors.h"

namespace srblab::engine {
namespace {

using internal::BearingPoint;
using internal::kMaxRotorDofs;
using internal::kRotorDofs;
using internal::RotorModel;

// First trial step of the integrator, in s (the controller adapts it within a few steps).
constexpr double kInitialStep = 1e-5;
// Step size underflow: a taken step below this many ulps of the current time makes no progress,
// and one below kMinStepFraction of the simulated span cannot finish (it only occurs when the
// error test passes on rounding alone; the stiffest rotor–contact modes need steps ~1e-7 s).
constexpr double kUnderflowUlps = 16;
constexpr double kMinStepFraction = 1e-12;
// Progress is reported each time the simulated fraction passes another 1 %.
constexpr double kProgressInterval = 0.01;

// Proportional–integral step-size control of Hairer, Nørsett and Wanner (Solving ODEs I, §II.4,
// and their code DOPRI5): h_new = h · err_n^(−α) · err_{n−1}^β / safety, α = 1/5 − 0.75 β,
// β = 0.04, the growth factor limited to [0.2, 10] and no growth right after a rejection. On
// stability-limited stretches (the rotor at rest between roller events) odeint's default
// integral-only controller oscillates about the stability boundary and rejects about a third of
// its steps; the PI controller damps that oscillation (docs/ROTOR.md has the measurement).
class PiStepAdjuster {
 public:
  using time_type = double;
  using value_type = double;

  explicit PiStepAdjuster(double max_dt = 0) : max_dt_(max_dt) {}

  double decrease_step(double dt, double error, int /*error_order*/) {
    const double factor = std::pow(error, kAlpha) / kSafety;
    rejected_ = true;
    return Limit(dt / std::min(kMaxShrink, factor));
  }

  double increase_step(double dt, double error, int /*stepper_order*/) {
    error = std::max(error, kErrorFloor);
    double factor = std::pow(error, kAlpha) / std::pow(previous_error_, kBeta) / kSafety;
    factor = std::clamp(factor, 1 / kMaxGrowth, kMaxShrink);
    if (rejected_) factor = std::max(factor, 1.0);
    rejected_ = false;
    previous_error_ = error;
    return Limit(dt / factor);
  }

  bool check_step_size_limit(double dt) const { return max_dt_ == 0 || std::abs(dt) <= max_dt_; }
  double get_max_dt() const { return max_dt_; }

 private:
  static constexpr double kBeta = 0.04;
  static constexpr double kAlpha = 0.2 - 0.75 * kBeta;
  static constexpr double kSafety = 0.9;
  static constexpr double kMaxShrink = 5;   // h_new ≥ h / 5
  static constexpr double kMaxGrowth = 10;  // h_new ≤ 10 h
  static constexpr double kErrorFloor = 1e-4;

  double Limit(double dt) const { return max_dt_ > 0 ? std::min(dt, max_dt_) : dt; }

  double max_dt_ = 0;
  double previous_error_ = kErrorFloor;
  bool rejected_ = false;
};

// Preallocated output channels.
void ResizeSignal(Signal3* s, int n) {
  s->x.resize(n);
  s->y.resize(n);
  s->z.resize(n);
}
void TruncateSignal(Signal3* s, int n) {
  if (s->x.size() == 0) return;
  s->x.conservativeResize(n);
  s->y.conservativeResize(n);
  s->z.conservativeResize(n);
}
void SetSample(Signal3* s, int i, const Eigen::Vector3d& v) {
  s->x(i) = v.x();
  s->y(i) = v.y();
  s->z(i) = v.z();
}

namespace odeint = boost::numeric::odeint;

// One integration with a fixed-size Eigen state of 2 n entries (n = model.dofs()): fixed sizes let
// Eigen unroll the Runge–Kutta stage combinations (docs/ROTOR.md has the measurement). It fills
// the preallocated arrays of a TransientResult sample by sample and its summary.
template <int kStateSize>
class Integration {
 public:
  using State = Eigen::Matrix<double, kStateSize, 1>;
  static constexpr int kN = kStateSize / 2;

  Integration(const RotorModel& model, const TransientSpec& spec, const TransientOptions& options,
              int sample_count, TransientResult* result)
      : model_(model),
        spec_(spec),
        options_(options),
        sample_count_(sample_count),
        result_(*result),
        summary_(result->summary),
        stepper_(MakeStepper(spec)) {}

  void Run(const State& initial);

 private:
  using Dopri5 =
      odeint::runge_kutta_dopri5<State, double, State, double, odeint::vector_space_algebra>;
  using ErrorChecker = odeint::default_error_checker<double, odeint::vector_space_algebra,
                                                     odeint::default_operations>;
  using Controlled = odeint::controlled_runge_kutta<Dopri5, ErrorChecker, PiStepAdjuster>;
  using Stepper = odeint::dense_output_runge_kutta<Controlled>;

  // Dormand–Prince 5(4) with dense output, as odeint::make_dense_output(atol, rtol, max_dt,
  // runge_kutta_dopri5<State>()) builds it, but with the PI step adjuster. Construction copies
  // the stepper's fixed-size Eigen stage buffers before their first use; GCC 12 flags that copy
  // of not-yet-written storage (harmless: every buffer is written before it is read).
  static Stepper MakeStepper(const TransientSpec& spec) {
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
    return Stepper(Controlled(ErrorChecker(spec.absolute_tolerance, spec.relative_tolerance),
                              PiStepAdjuster(spec.max_step), Dopri5()));
#pragma GCC diagnostic pop
  }

  // dx/dt of the first-order system (q, q̇).
  void Rhs(const State& x, State& dxdt, double t) {
    ++rhs_evaluations_;
    dxdt.template head<kN>() = x.template tail<kN>();
    model_.CalcAcceleration(t, x.data(), x.data() + kN, dxdt.data() + kN, true, nullptr);
  }

  // Records every sample up to t_reached, from the dense output of the last step or, when given,
  // from the initial state.
  void RecordSamplesUpTo(double t_reached, const State* initial);
  void RecordSample(double t, const State& x);
  // Cancel or wall-time limit: sets the termination and returns true.
  bool Interrupted(std::ostringstream* message);
  // One accepted step into *step; false (with the termination set) when none can be taken.
  bool TakeStep(double min_step, std::pair<double, double>* step, std::ostringstream* message);
  void Summarize(std::ostringstream* message);

  const RotorModel& model_;
  const TransientSpec& spec_;
  const TransientOptions& options_;
  const int sample_count_;
  TransientResult& result_;
  TransientSummary& summary_;
  Stepper stepper_;
  const std::chrono::steady_clock::time_point wall_start_ = std::chrono::steady_clock::now();
  long rhs_evaluations_ = 0;
  int sample_ = 0;
};

template <int kStateSize>
void Integration<kStateSize>::Run(const State& initial) {
  const double first_step =
      spec_.max_step > 0 ? std::min(kInitialStep, spec_.max_step) : kInitialStep;
  stepper_.initialize(initial, 0.0, first_step);
  const double t_last = spec_.run_in + (sample_count_ - 1) / spec_.sample_rate;
  const double t_progress = std::max(t_last, std::numeric_limits<double>::min());
  const double min_step = kMinStepFraction * t_last;
  double next_progress = kProgressInterval;
  summary_.termination = TransientTermination::kCompleted;
  std::ostringstream message;
  // A run without run-in records its first sample from the initial state.
  if (spec_.run_in == 0) RecordSamplesUpTo(0.0, &initial);
  while (sample_ < sample_count_) {
    std::pair<double, double> step;
    if (Interrupted(&message) || !TakeStep(min_step, &step, &message)) break;
    RecordSamplesUpTo(step.second, nullptr);
    const double fraction = std::min(step.second / t_progress, 1.0);
    if (options_.progress && fraction >= next_progress) {
      options_.progress(fraction);
      next_progress = (std::floor(fraction / kProgressInterval) + 1) * kProgressInterval;
    }
  }
  Summarize(&message);
}

template <int kStateSize>
void Integration<kStateSize>::RecordSamplesUpTo(double t_reached, const State* initial) {
  State x(kStateSize);
  for (; sample_ < sample_count_; ++sample_) {
    const double t = spec_.run_in + sample_ / spec_.sample_rate;
    if (t > t_reached) break;
    if (initial != nullptr) {
      x = *initial;
    } else {
      stepper_.calc_state(t, x);
    }
    RecordSample(t, x);
  }
}

template <int kStateSize>
void Integration<kStateSize>::RecordSample(double t, const State& x) {
  Eigen::Matrix<double, kN, 1> acceleration;
  std::array<Eigen::Vector3d, 2> forces;
  ++summary_.output_evaluations;
  const double* u = x.data();
  const double* v = x.data() + kN;
  model_.CalcAcceleration(t, u, v, acceleration.data(), true, &forces);
  for (int k = 0; k < 2; ++k) {
    BearingResponse& out = result_.bearings[k];
    const double z = model_.bearing_offset(k);
    const int h = model_.housing_index(k);
    SetSample(&out.displacement, sample_, BearingPoint(u, z, h));
    SetSample(&out.velocity, sample_, BearingPoint(v, z, h));
    SetSample(&out.acceleration, sample_, BearingPoint(acceleration.data(), z, h));
    SetSample(&out.force, sample_, forces[k]);
    if (h >= 0) {
      SetSample(&out.housing_displacement, sample_, Eigen::Vector3d(u[h], u[h + 1], u[h + 2]));
      SetSample(&out.housing_velocity, sample_, Eigen::Vector3d(v[h], v[h + 1], v[h + 2]));
      SetSample(&out.housing_acceleration, sample_,
                Eigen::Vector3d(acceleration(h), acceleration(h + 1), acceleration(h + 2)));
    }
  }
  for (int c = 0; c < kRotorDofs; ++c) {
    result_.displacement[c](sample_) = u[c];
    result_.velocity[c](sample_) = v[c];
  }
}

template <int kStateSize>
bool Integration<kStateSize>::Interrupted(std::ostringstream* message) {
  if (options_.cancel_requested && options_.cancel_requested()) {
    summary_.termination = TransientTermination::kCancelled;
    *message << "cancelled";
    return true;
  }
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
  if (options_.wall_time_limit > 0 && elapsed > options_.wall_time_limit) {
    summary_.termination = TransientTermination::kWallTimeExceeded;
    *message << "wall time limit of " << options_.wall_time_limit << " s exceeded";
    return true;
  }
  return false;
}

template <int kStateSize>
bool Integration<kStateSize>::TakeStep(double min_step, std::pair<double, double>* step,
                                       std::ostringstream* message) {
  try {
    *step = stepper_.do_step([this](const State& x, State& dxdt, double t) { Rhs(x, dxdt, t); });
  } catch (const odeint::step_adjustment_error&) {
    summary_.termination = TransientTermination::kStepUnderflow;
    *message << "step size underflow: no step met the error tolerance";
    return false;
  }
  ++summary_.accepted_steps;
  const double taken = step->second - step->first;
  const bool finite = stepper_.current_state().allFinite();
  if (!finite || !(taken > min_step) ||
      !(taken > kUnderflowUlps * std::numeric_limits<double>::epsilon() * step->second)) {
    summary_.termination = TransientTermination::kStepUnderflow;
    *message << (finite ? "step size underflow: step of " : "state became non-finite at step ")
             << taken << " s";
    return false;
  }
  return true;
}

template <int kStateSize>
void Integration<kStateSize>::Summarize(std::ostringstream* message) {
  summary_.rhs_evaluations = rhs_evaluations_;
  // Dormand–Prince with FSAL: one evaluation to start, six per tried step.
  summary_.rejected_steps = std::max(0L, (rhs_evaluations_ - 1) / 6 - summary_.accepted_steps);
  summary_.simulated_time = stepper_.current_time();
  summary_.samples = sample_;
  if (summary_.termination == TransientTermination::kCompleted) {
    *message << "completed: " << sample_ << " samples, " << summary_.accepted_steps << " steps, "
             << rhs_evaluations_ << " right-hand-side evaluations";
    if (options_.progress) options_.progress(1.0);
  } else {
    *message << " at t = " << stepper_.current_time() << " s after " << sample_ << " of "
             << sample_count_ << " samples";
  }
  summary_.message = message->str();
  summary_.wall_time =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
}

void ValidateIntegration(const TransientSpec& spec, const TransientOptions& options) {
  RequireParameter(std::isfinite(spec.duration) && spec.duration > 0, "duration", spec.duration,
                   "must be finite and > 0, in s");
  RequireParameter(std::isfinite(spec.run_in) && spec.run_in >= 0, "run_in", spec.run_in,
                   "must be finite and >= 0, in s");
  RequireParameter(std::isfinite(spec.sample_rate) && spec.sample_rate > 0, "sample_rate",
                   spec.sample_rate, "must be finite and > 0, in Hz");
  const double samples = spec.duration * spec.sample_rate;
  RequireParameter(samples >= 1 && samples <= std::numeric_limits<int>::max(), "duration",
                   spec.duration, "times sample_rate must give between 1 and 2^31 - 1 samples");
  RequireParameter(std::isfinite(spec.relative_tolerance) && spec.relative_tolerance > 0,
                   "relative_tolerance", spec.relative_tolerance, "must be finite and > 0");
  RequireParameter(std::isfinite(spec.absolute_tolerance) && spec.absolute_tolerance > 0,
                   "absolute_tolerance", spec.absolute_tolerance, "must be finite and > 0");
  RequireParameter(std::isfinite(spec.max_step) && spec.max_step >= 0, "max_step", spec.max_step,
                   "must be finite and >= 0 (0: no limit), in s");
  RequireParameter(!std::isnan(options.wall_time_limit) && options.wall_time_limit >= 0,
                   "wall_time_limit", options.wall_time_limit, "must be >= 0 (0: no limit), in s");
}

// The initial state (q, q̇): the static equilibrium plus the spec's offsets.
Eigen::VectorXd InitialState(const RotorModel& model, const TransientSpec& spec,
                             const RotorEquilibrium& eq) {
  const int n = model.dofs();
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(2 * n);
  x0.head<kRotorDofs>() = eq.displacement + spec.initial_displacement_offset;
  for (int k = 0; k < 2; ++k) {
    const int h = model.housing_index(k);
    if (h >= 0) x0.segment<3>(h) = eq.housing_displacement[k];
  }
  x0.segment<kRotorDofs>(n) = spec.initial_velocity;
  return x0;
}

// Sizes every output array of result for n samples (housing channels only where there is one).
void ResizeOutputs(const RotorModel& model, int n, TransientResult* result) {
  for (int k = 0; k < 2; ++k) {
    BearingResponse& out = result->bearings[k];
    for (Signal3* s : {&out.displacement, &out.velocity, &out.acceleration, &out.force}) {
      ResizeSignal(s, n);
    }
    if (model.housing_index(k) >= 0) {
      for (Signal3* s :
           {&out.housing_displacement, &out.housing_velocity, &out.housing_acceleration}) {
        ResizeSignal(s, n);
      }
    }
  }
  for (int c = 0; c < kRotorDofs; ++c) {
    result->displacement[c].resize(n);
    result->velocity[c].resize(n);
  }
}

// Cuts every output array to the samples recorded.
void TruncateOutputs(int recorded, TransientResult* result) {
  for (BearingResponse& out : result->bearings) {
    for (Signal3* s :
         {&out.displacement, &out.velocity, &out.acceleration, &out.force,
          &out.housing_displacement, &out.housing_velocity, &out.housing_acceleration}) {
      TruncateSignal(s, recorded);
    }
  }
  for (int c = 0; c < kRotorDofs; ++c) {
    result->displacement[c].conservativeResize(recorded);
    result->velocity[c].conservativeResize(recorded);
  }
}

template <int kStateSize>
void Integrate(const RotorModel& model, const TransientSpec& spec, const TransientOptions& options,
               const Eigen::VectorXd& x0, int sample_count, TransientResult* result) {
  using State = typename Integration<kStateSize>::State;
  Integration<kStateSize>(model, spec, options, sample_count, result).Run(State(x0));
}

}  // namespace

const char* ToString(TransientTermination termination) {
  switch (termination) {
    case TransientTermination::kCompleted:
      return "completed";
    case TransientTermination::kCancelled:
      return "cancelled";
    case TransientTermination::kWallTimeExceeded:
      return "wall_time_exceeded";
    case TransientTermination::kStepUnderflow:
      return "step_underflow";
  }
  return "unknown";
}

void ValidateTransientSpec(const TransientSpec& spec, const TransientOptions& options) {
  ValidateIntegration(spec, options);
  const RotorModel model(spec);  // validates the rotor, bearings, supports and loads
}

TransientResult SimulateTransient(const TransientSpec& spec, const TransientOptions& options) {
  ValidateIntegration(spec, options);
  const RotorModel model(spec);
  TransientResult result;
  result.mass_properties = model.mass_properties();
  result.sample_rate = spec.sample_rate;
  result.start_time = spec.run_in;
  result.summary.initial_equilibrium = model.SolveStatic();
  const Eigen::VectorXd x0 = InitialState(model, spec, result.summary.initial_equilibrium);
  const int sample_count = static_cast<int>(std::llround(spec.duration * spec.sample_rate));
  ResizeOutputs(model, sample_count, &result);
  static_assert(kMaxRotorDofs == 11);
  switch (model.dofs()) {
    case 5:
      Integrate<10>(model, spec, options, x0, sample_count, &result);
      break;
    case 8:
      Integrate<16>(model, spec, options, x0, sample_count, &result);
      break;
    default:
      Integrate<22>(model, spec, options, x0, sample_count, &result);
      break;
  }
  if (result.summary.samples < sample_count) TruncateOutputs(result.summary.samples, &result);
  return result;
}

}  // namespace srblab::engine
