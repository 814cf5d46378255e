#include "srblab/engine/rotor.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "srblab/engine/defect.h"
#include "srblab/engine/equilibrium.h"

namespace srblab::engine {
namespace {

constexpr double kPi = std::numbers::pi;

// --- Test-local signal analysis (independent of the engine's spectrum code) -------------------

// Hann-windowed single-frequency DFT of x (mean removed) at f (Hz): the amplitude of a sinusoid
// of frequency f, A = 2 |Σ w_i x_i e^(−i2πf t_i)| / Σ w_i.
double HannAmplitude(const Eigen::ArrayXd& x, double sample_rate, double f) {
  const int n = static_cast<int>(x.size());
  const double mean = x.mean();
  std::complex<double> sum = 0;
  double weight = 0;
  const std::complex<double> rotation = std::polar(1.0, -2 * kPi * f / sample_rate);
  std::complex<double> phasor = 1;
  for (int i = 0; i < n; ++i) {
    const double w = 0.5 - 0.5 * std::cos(2 * kPi * i / (n - 1));
    sum += w * (x(i) - mean) * phasor;
    weight += w;
    phasor *= rotation;
  }
  return 2 * std::abs(sum) / weight;
}

// |Hann-windowed DTFT| of a complex signal at angular frequency w (rad/s, either sign).
double ComplexDtft(const std::vector<std::complex<double>>& s, double sample_rate, double w) {
  const int n = static_cast<int>(s.size());
  std::complex<double> sum = 0;
  for (int i = 0; i < n; ++i) {
    const double window = 0.5 - 0.5 * std::cos(2 * kPi * i / (n - 1));
    sum += window * s[i] * std::polar(1.0, -w * i / sample_rate);
  }
  return std::abs(sum);
}

// Frequency (rad/s) of the largest DTFT peak in [lo, hi]: a coarse scan, then golden-section
// refinement of the peak (the window's main lobe is unimodal).
double PeakFrequency(const std::vector<std::complex<double>>& s, double sample_rate, double lo,
                     double hi) {
  constexpr int kScan = 400;
  double best = lo, best_value = -1;
  for (int i = 0; i <= kScan; ++i) {
    const double w = lo + (hi - lo) * i / kScan;
    const double v = ComplexDtft(s, sample_rate, w);
    if (v > best_value) {
      best_value = v;
      best = w;
    }
  }
  auto value = [&](double w) { return ComplexDtft(s, sample_rate, w); };
  const double g = (std::sqrt(5.0) - 1) / 2;
  double a = best - (hi - lo) / kScan, b = best + (hi - lo) / kScan;
  double c = b - g * (b - a), d = a + g * (b - a);
  double fc = value(c), fd = value(d);
  for (int i = 0; i < 50; ++i) {
    if (fc > fd) {
      b = d, d = c, fd = fc, c = b - g * (b - a), fc = value(c);
    } else {
      a = c, c = d, fc = fd, d = a + g * (b - a), fd = value(d);
    }
  }
  return 0.5 * (a + b);
}

std::vector<std::complex<double>> Complex(const Eigen::ArrayXd& re, const Eigen::ArrayXd& im) {
  std::vector<std::complex<double>> s(re.size());
  for (int i = 0; i < re.size(); ++i) s[i] = {re(i), im(i)};
  return s;
}

// --- Mass properties ------------------------------------------------------------------------

// Hand computation for the paper's stepped shaft (Table 4), per segment with
// m = ρπD²L/4, own I_t = m(D²/16 + L²/12), I_p = mD²/8, centres at 50, 130, 300, 470, 550 mm:
//   Ø70 × 100: m = 7850·π·0.035²·0.100 = 3.021034 kg, I_t = 3.442720e-3, I_p = 1.850383e-3
//   Ø80 × 60:  m = 7850·π·0.040²·0.060 = 2.367504 kg, I_t = 1.657253e-3, I_p = 1.894003e-3
//   Ø88 × 280: m = 7850·π·0.044²·0.280 = 13.368507 kg, I_t = 9.381127e-2, I_p = 1.294071e-2
// m = 2·3.021034 + 2·2.367504 + 13.368507 = 24.145583 kg; symmetric, so the CoM is at 300 mm;
// I_t = Σ (own + m d²) = 2(3.442720e-3 + 3.021034·0.25²) + 2(1.657253e-3 + 2.367504·0.17²)
//       + 9.381127e-2 = 0.6184822 kg·m²;  I_p = 2·1.850383e-3 + 2·1.894003e-3 + 1.294071e-2
//       = 0.02042948 kg·m².
// The hand values carry 7 significant digits.
constexpr double kHandRounding = 1e-6;

TEST(RotorMassProperties, PaperRotorMatchesHandComputation) {
  const MassProperties p = CalcMassProperties(PaperRotor());
  EXPECT_NEAR(p.length, 0.600, 1e-15);
  EXPECT_NEAR(p.mass / 24.145583 - 1, 0, kHandRounding);
  EXPECT_NEAR(p.centre_of_mass, 0.300, 1e-15);
  EXPECT_NEAR(p.transverse_inertia / 0.6184822 - 1, 0, kHandRounding);
  EXPECT_NEAR(p.polar_inertia / 0.02042948 - 1, 0, kHandRounding);
  const std::array<double, 2> seats = PaperBearingPositions();
  EXPECT_NEAR(seats[0], 0.130, 1e-15);
  EXPECT_NEAR(seats[1], 0.470, 1e-15);
  const TransientSpec spec;
  EXPECT_EQ(spec.bearings[0].position, seats[0]);
  EXPECT_EQ(spec.bearings[1].position, seats[1]);
  EXPECT_NEAR(spec.speed, 750 * 2 * kPi / 60, 1e-12);
  EXPECT_TRUE(spec.bearings[0].setup.defects.empty());
}

TEST(RotorMassProperties, HollowSegmentAndOffsetDiscFollowTheParallelAxisTheorem) {
  // A tube 0.4 m × Ø0.1/Ø0.06 and a 2 kg disc at its end: closed forms for each piece.
  Rotor rotor{
      .segments = {{.length = 0.4, .outer_diameter = 0.1, .inner_diameter = 0.06, .density = 8000}},
      .discs = {{.mass = 2, .transverse_inertia = 0.01, .polar_inertia = 0.02, .position = 0.4}}};
  const double tube = 8000 * kPi * (0.01 - 0.0036) / 4 * 0.4;  // 16.08495 kg
  const double mass = tube + 2;
  const double com = (tube * 0.2 + 2 * 0.4) / mass;
  const double it = tube * ((0.01 + 0.0036) / 16 + 0.16 / 12) + tube * (0.2 - com) * (0.2 - com) +
                    0.01 + 2 * (0.4 - com) * (0.4 - com);
  const MassProperties p = CalcMassProperties(rotor);
  constexpr double kRounding = 1e-12;  // same formulas, different summation order
  EXPECT_NEAR(p.mass / mass - 1, 0, kRounding);
  EXPECT_NEAR(p.centre_of_mass / com - 1, 0, kRounding);
  EXPECT_NEAR(p.transverse_inertia / it - 1, 0, kRounding);
  EXPECT_NEAR(p.polar_inertia / (tube * (0.01 + 0.0036) / 8 + 0.02) - 1, 0, kRounding);
}

TEST(RotorMassProperties, InvalidSegmentIsRefusedNamingTheField) {
  Rotor rotor = PaperRotor();
  rotor.segments[2].inner_diameter = 0.09;
  EXPECT_THAT([&] { CalcMassProperties(rotor); },
              testing::ThrowsMessage<std::invalid_argument>(
                  testing::HasSubstr("segments[2].inner_diameter")));
  EXPECT_THROW(CalcMassProperties(Rotor{}), std::invalid_argument);
}

TEST(RotorTransient, InvalidSpecIsRefusedNamingTheField) {
  auto expect_field = [](const TransientSpec& spec, const std::string& field) {
    EXPECT_THAT([&] { SimulateTransient(spec); },
                testing::ThrowsMessage<std::invalid_argument>(testing::HasSubstr(field)));
  };
  TransientSpec spec;
  spec.bearings[1].position = 0.1;
  expect_field(spec, "bearings[1].position");
  spec = {};
  spec.bearings[0].position = 0.7;
  expect_field(spec, "bearings[0].position");
  spec = {};
  spec.duration = 0;
  expect_field(spec, "duration");
  spec = {};
  spec.relative_tolerance = std::nan("");
  expect_field(spec, "relative_tolerance");
  spec = {};
  spec.bearings[1].housing.mass = 3;  // no support stiffness
  expect_field(spec, "bearings[1].housing.stiffness.x");
  spec = {};
  spec.bearings[0].setup.geometry.rollers_per_row = 0;
  expect_field(spec, "bearings[0].setup");
  spec = {};
  spec.bearings[1].setup.defects = {Defect{.shape = EllipticalConcavity{.depth = -1}}};
  expect_field(spec, "bearings[1].setup");
}

// --- Linear reference: springs instead of bearings ------------------------------------------

// Free response with linear isotropic springs k at both bearings, light damping c: the first-order
// system of (M, C + ΩG, K), built here from the mass properties alone.
struct LinearRotor {
  double k = 1e6;       // N/m: soft enough that gyroscopics split the tilt modes visibly
  double c = 10;        // N·s/m
  double speed = 1000;  // rad/s
};

Eigen::MatrixXd FirstOrderMatrix(const MassProperties& p, const LinearRotor& l, double z1,
                                 double z2) {
  Eigen::Matrix<double, 5, 5> m = Eigen::Matrix<double, 5, 5>::Zero();
  m.diagonal() << p.mass, p.mass, p.mass, p.transverse_inertia, p.transverse_inertia;
  Eigen::Matrix<double, 5, 5> k = Eigen::Matrix<double, 5, 5>::Zero(), c = k, g = k;
  for (double z : {z1, z2}) {
    Eigen::Matrix<double, 3, 5> s;
    s << 1, 0, 0, 0, z, 0, 1, 0, -z, 0, 0, 0, 1, 0, 0;
    k += l.k * s.transpose() * s;
    c += l.c * s.transpose() * s;
  }
  g(3, 4) = p.polar_inertia;   // I_t θ̈x + I_p Ω θ̇y = M_x
  g(4, 3) = -p.polar_inertia;  // I_t θ̈y − I_p Ω θ̇x = M_y
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(10, 10);
  a.topRightCorner(5, 5).setIdentity();
  a.bottomLeftCorner(5, 5) = -m.inverse() * k;
  a.bottomRightCorner(5, 5) = -m.inverse() * (c + l.speed * g);
  return a;
}

struct TiltFrequencies {
  double forward = 0, backward = 0, translation = 0;  // rad/s
};

// Damped frequencies of the eigen-solution: tilt modes classified by their θ-eigenvector
// (forward whirl θy ≈ −i θx for e^(+iωt)), the lateral translation mode by its x component.
TiltFrequencies EigenFrequencies(const Eigen::MatrixXd& a) {
  Eigen::EigenSolver<Eigen::MatrixXd> solver(a);
  TiltFrequencies f;
  for (int i = 0; i < 10; ++i) {
    const std::complex<double> lambda = solver.eigenvalues()(i);
    if (lambda.imag() <= 0) continue;
    const Eigen::VectorXcd v = solver.eigenvectors().col(i);
    if (std::abs(v(3)) + std::abs(v(4)) >
        1e-3 * (std::abs(v(0)) + std::abs(v(1)) + std::abs(v(2)))) {
      ((v(4) / v(3)).imag() < 0 ? f.forward : f.backward) = lambda.imag();
    } else if (std::abs(v(0)) > 0.5 * v.head<3>().norm()) {
      f.translation = lambda.imag();
    }
  }
  return f;
}

TiltFrequencies MeasuredFrequencies(const LinearRotor& l) {
  TransientSpec spec;
  spec.linear_bearing_stiffness = l.k;
  for (RotorBearing& b : spec.bearings) b.damping.setConstant(l.c);
  spec.speed = l.speed;
  spec.duration = 1.0;
  spec.run_in = 0;
  spec.sample_rate = 2000;
  spec.relative_tolerance = 1e-9;
  spec.absolute_tolerance = 1e-14;
  spec.initial_displacement_offset << 1e-5, 0, 0, 1e-5, 0;
  const TransientResult r = SimulateTransient(spec);
  EXPECT_TRUE(r.summary.IsSolutionUsable()) << r.summary.message;
  const double fs = r.sample_rate;
  // Tilt as a complex signal θx + iθy: forward whirl turns it counter-clockwise (ω > 0).
  const auto tilt = Complex(r.displacement[3], r.displacement[4]);
  const auto lateral = Complex(r.displacement[0] - r.displacement[0].mean(),
                               Eigen::ArrayXd::Zero(r.displacement[0].size()));
  TiltFrequencies f;
  f.forward = PeakFrequency(tilt, fs, 100, 600);
  f.backward = -PeakFrequency(tilt, fs, -600, -100);
  f.translation = PeakFrequency(lateral, fs, 100, 600);
  return f;
}

// Hann main-lobe peak of a 1 s record with 1e-9 integration tolerance: the leakage of the other
// whirl (5 Hz away, Hann sidelobes below −40 dB) biases the peak by ~1e-4; 1e-3 leaves margin.
constexpr double kFrequencyTolerance = 1e-3;

TEST(RotorLinear, FreeResponseFrequenciesMatchEigenvaluesAndWhirlSplitsWithSpeed) {
  const MassProperties p = CalcMassProperties(PaperRotor());
  const std::array<double, 2> seats = PaperBearingPositions();
  const double z1 = seats[0] - p.centre_of_mass, z2 = seats[1] - p.centre_of_mass;
  LinearRotor spinning;
  LinearRotor still = spinning;
  still.speed = 0;
  const TiltFrequencies expected = EigenFrequencies(FirstOrderMatrix(p, spinning, z1, z2));
  const TiltFrequencies expected_still = EigenFrequencies(FirstOrderMatrix(p, still, z1, z2));
  const TiltFrequencies measured = MeasuredFrequencies(spinning);
  const TiltFrequencies measured_still = MeasuredFrequencies(still);

  EXPECT_NEAR(measured.forward / expected.forward - 1, 0, kFrequencyTolerance);
  EXPECT_NEAR(measured.backward / expected.backward - 1, 0, kFrequencyTolerance);
  EXPECT_NEAR(measured.translation / expected.translation - 1, 0, kFrequencyTolerance);
  // At rest the two whirls coincide (a double eigenvalue, its eigenvectors not classifiable).
  const double still_tilt = std::max(expected_still.forward, expected_still.backward);
  EXPECT_NEAR(measured_still.forward / still_tilt - 1, 0, kFrequencyTolerance);
  EXPECT_NEAR(measured_still.backward / still_tilt - 1, 0, kFrequencyTolerance);
  // Gyroscopic stiffening: forward whirl rises with speed, backward falls (~5 % at 1000 rad/s).
  EXPECT_GT(measured.forward, measured_still.forward * 1.03);
  EXPECT_LT(measured.backward, measured_still.backward * 0.97);
  // Translation is uncoupled from tilt for symmetric bearings: sqrt(2k/m).
  EXPECT_NEAR(expected.translation / std::sqrt(2 * spinning.k / p.mass) - 1, 0, 1e-4);
}

// Integration tolerance 1e-10 relative: residual motion of the exact equilibrium stays at rounding.
constexpr double kStaticDrift = 1e-12;  // m

TEST(RotorStatic, LinearSpringSagEqualsClosedFormAndStaysPut) {
  TransientSpec spec;
  spec.linear_bearing_stiffness = 5e7;
  spec.duration = 0.2;
  spec.run_in = 0;
  spec.sample_rate = 5000;
  const MassProperties p = CalcMassProperties(spec.rotor);
  const double sag = -p.mass * spec.gravity / (2 * spec.linear_bearing_stiffness);
  const RotorEquilibrium eq = SolveRotorStaticEquilibrium(spec);
  ASSERT_TRUE(eq.converged) << eq.message;
  EXPECT_NEAR(eq.displacement(1), sag, 1e-12 * std::abs(sag));
  EXPECT_NEAR(eq.displacement(3), 0, 1e-15);
  const TransientResult r = SimulateTransient(spec);
  ASSERT_TRUE(r.summary.IsSolutionUsable()) << r.summary.message;
  EXPECT_LE((r.displacement[1] - sag).abs().maxCoeff(), kStaticDrift);
  EXPECT_LE(r.bearings[0].acceleration.y.abs().maxCoeff(), 1e-3);  // m/s², vs g = 9.81
}

TEST(RotorStatic, BearingsAtRestCarryTheWeightAndTheStateStaysAtEquilibrium) {
  TransientSpec spec;
  spec.speed = 0;  // no roller motion: the equilibrium is exact for all time
  spec.duration = 0.2;
  spec.run_in = 0;
  spec.sample_rate = 5000;
  spec.relative_tolerance = 1e-10;
  spec.absolute_tolerance = 1e-15;
  const MassProperties p = CalcMassProperties(spec.rotor);
  const RotorEquilibrium eq = SolveRotorStaticEquilibrium(spec);
  ASSERT_TRUE(eq.converged) << eq.message;
  // Force and moment balance; the symmetric rotor shares its weight equally.
  const double weight = p.mass * spec.gravity;
  EXPECT_NEAR(eq.bearing_force[0].y() + eq.bearing_force[1].y(), weight, 1e-9 * weight);
  EXPECT_NEAR(eq.bearing_force[0].y(), weight / 2, 1e-9 * weight);
  // The equilibrium is that of each bearing alone under half the weight.
  const EquilibriumResult single =
      SolveStaticEquilibrium(BearingForceModel(spec.bearings[0].setup), {0, -weight / 2, 0});
  ASSERT_TRUE(single.IsSolutionUsable());
  EXPECT_NEAR((eq.bearing_displacement[0] - single.displacement).norm(), 0, 1e-12);
  EXPECT_LT(eq.bearing_displacement[0].y(),
            -spec.bearings[0].setup.geometry.diametral_clearance / 2);

  const TransientResult r = SimulateTransient(spec);
  ASSERT_TRUE(r.summary.IsSolutionUsable()) << r.summary.message;
  for (int k = 0; k < 2; ++k) {
    EXPECT_LE((r.bearings[k].displacement.y - eq.bearing_displacement[k].y()).abs().maxCoeff(),
              kStaticDrift);
    EXPECT_LE((r.bearings[k].force.y - eq.bearing_force[k].y()).abs().maxCoeff(), 1e-3 * weight);
  }
}

// --- Energy ---------------------------------------------------------------------------------

// rtol 1e-10 over ~50 periods: Dormand–Prince's energy error stays below 1e-8 of the
// oscillation energy (observed ~1e-9); the tolerance is 10× that.
constexpr double kEnergyTolerance = 1e-7;

TEST(RotorEnergy, ConservedWithoutDampingAtSpeed) {
  TransientSpec spec;
  spec.linear_bearing_stiffness = 1e6;
  for (RotorBearing& b : spec.bearings) b.damping.setZero();
  spec.speed = 1000;  // gyroscopic forces do no work
  spec.duration = 1.0;
  spec.run_in = 0;
  spec.sample_rate = 2000;
  spec.relative_tolerance = 1e-10;
  spec.absolute_tolerance = 1e-15;
  spec.initial_displacement_offset << 2e-5, -1e-5, 5e-6, 3e-5, -2e-5;
  spec.initial_velocity << 1e-3, 0, -2e-3, 0, 5e-3;
  const TransientResult r = SimulateTransient(spec);
  ASSERT_TRUE(r.summary.IsSolutionUsable()) << r.summary.message;
  const MassProperties& p = r.mass_properties;
  const double k = spec.linear_bearing_stiffness;
  auto energy = [&](int i) {
    double t = 0;
    for (int c = 0; c < 3; ++c) t += 0.5 * p.mass * r.velocity[c](i) * r.velocity[c](i);
    for (int c = 3; c < 5; ++c)
      t += 0.5 * p.transverse_inertia * r.velocity[c](i) * r.velocity[c](i);
    double v = p.mass * spec.gravity * r.displacement[1](i);
    for (const BearingResponse& b : r.bearings) {
      v += 0.5 * k *
           (b.displacement.x(i) * b.displacement.x(i) + b.displacement.y(i) * b.displacement.y(i) +
            b.displacement.z(i) * b.displacement.z(i));
    }
    return t + v;
  };
  const RotorEquilibrium& eq = r.summary.initial_equilibrium;
  double static_energy = p.mass * spec.gravity * eq.displacement(1);
  for (const Eigen::Vector3d& e : eq.bearing_displacement)
    static_energy += 0.5 * k * e.squaredNorm();
  const double e0 = energy(0) - static_energy;
  ASSERT_GT(e0, 0);
  double drift = 0;
  for (int i = 0; i < r.summary.samples; ++i) {
    drift = std::max(drift, std::abs(energy(i) - static_energy - e0));
  }
  EXPECT_LE(drift, kEnergyTolerance * e0);
}

// --- Forced response ------------------------------------------------------------------------

TEST(RotorUnbalance, LinearSteadyStateMatchesTheForcedResponse) {
  TransientSpec spec;
  spec.linear_bearing_stiffness = 1e6;
  for (RotorBearing& b : spec.bearings) b.damping.setConstant(200);
  spec.speed = 200;
  spec.unbalance = {.mass = 0.01, .eccentricity = 0.01, .phase = 0.3, .position = std::nullopt};
  spec.run_in = 0.6;  // decay time m / (2c) = 0.06 s: e^(−10) of the start transient remains
  spec.duration = 20 * 2 * kPi / spec.speed;  // whole periods
  spec.sample_rate = 4000;
  spec.relative_tolerance = 1e-9;
  spec.absolute_tolerance = 1e-14;
  const TransientResult r = SimulateTransient(spec);
  ASSERT_TRUE(r.summary.IsSolutionUsable()) << r.summary.message;
  const double m = r.mass_properties.mass, w = spec.speed;
  const double force = 0.01 * 0.01 * w * w;
  const double amplitude = force / std::abs(std::complex<double>(2e6 - m * w * w, 400 * w));
  const double f = w / (2 * kPi);
  constexpr double kForcedTolerance = 2e-3;  // Hann amplitude of whole periods: exact to ~1e-5
  EXPECT_NEAR(HannAmplitude(r.displacement[0], r.sample_rate, f) / amplitude - 1, 0,
              kForcedTolerance);
  EXPECT_NEAR(HannAmplitude(r.displacement[1], r.sample_rate, f) / amplitude - 1, 0,
              kForcedTolerance);
  // At the centre of mass the unbalance tilts nothing.
  EXPECT_LE(r.displacement[3].abs().maxCoeff(), 1e-12);
}

// --- Housing with its own mass --------------------------------------------------------------

TEST(RotorHousing, FlexibleHousingSagsUnderItsLoadAndIsReported) {
  TransientSpec spec;
  spec.bearings[1].housing = {.mass = 5,
                              .stiffness = Eigen::Vector3d(2e8, 1e8, 3e8),
                              .damping = Eigen::Vector3d::Constant(2e3)};
  spec.duration = 0.1;
  spec.run_in = 0.05;
  spec.sample_rate = 5000;
  const RotorEquilibrium eq = SolveRotorStaticEquilibrium(spec);
  ASSERT_TRUE(eq.converged) << eq.message;
  // Housing equilibrium: K_S h = −F − m_h g ŷ.
  const double expected = -(eq.bearing_force[1].y() + 5 * spec.gravity) / 1e8;
  EXPECT_NEAR(eq.housing_displacement[1].y(), expected, 1e-9 * std::abs(expected));
  EXPECT_EQ(eq.housing_displacement[0], Eigen::Vector3d::Zero());
  const TransientResult r = SimulateTransient(spec);
  ASSERT_TRUE(r.summary.IsSolutionUsable()) << r.summary.message;
  EXPECT_EQ(r.bearings[0].housing_displacement.y.size(), 0);
  ASSERT_EQ(r.bearings[1].housing_displacement.y.size(), r.summary.samples);
  EXPECT_NEAR(r.bearings[1].housing_displacement.y.mean(), expected, 0.01 * std::abs(expected));
}

// --- Defects --------------------------------------------------------------------------------

// The transient benchmark's case (bench/rotor_bench.cc): ellipse a = 30 mm, b = 15 mm, depth
// 0.10 mm, at the bottom; large enough to stand out of the rotor's response.
Defect PaperDefect(DefectLocation location) {
  return Defect{
      .location = location,
      .shape = EllipticalConcavity{.semi_axis_a = 30e-3, .semi_axis_b = 15e-3, .depth = 0.10e-3}};
}

TransientSpec DefectSpec(DefectLocation location) {
  TransientSpec spec;
  spec.bearings[0].setup.defects = {PaperDefect(location)};
  spec.sample_rate = 5000;  // the spectra of interest lie below 400 Hz
  return spec;
}

double Bpfo(const TransientSpec& s) {
  return CalcCharacteristicFrequencies(s.bearings[0].setup.geometry, {s.speed, 0}).bpfo_hz;
}

TEST(RotorConvergence, HalvingTheToleranceChangesTheBpfoAmplitudeByLessThanOnePercent) {
  TransientSpec spec = DefectSpec(DefectLocation::kOuterRace);
  const TransientResult coarse = SimulateTransient(spec);
  spec.relative_tolerance /= 2;
  spec.absolute_tolerance /= 2;
  const TransientResult fine = SimulateTransient(spec);
  ASSERT_TRUE(coarse.summary.IsSolutionUsable() && fine.summary.IsSolutionUsable());
  const double f = Bpfo(spec);
  const double a_coarse = HannAmplitude(coarse.bearings[0].displacement.y, 5000, f);
  const double a_fine = HannAmplitude(fine.bearings[0].displacement.y, 5000, f);
  EXPECT_LT(std::abs(a_coarse / a_fine - 1), 0.01);
  EXPECT_GT(fine.summary.rhs_evaluations, coarse.summary.rhs_evaluations);
}

// Amplitude spectrum on a 0.25 Hz grid (Hann, 1 s record: 1 Hz bins, oversampled 4×).
struct Spectrum {
  std::vector<double> f, a;
  double At(double hz) const {
    return a[std::min_element(
                 f.begin(), f.end(),
                 [&](double x, double y) { return std::abs(x - hz) < std::abs(y - hz); }) -
             f.begin()];
  }
  // Largest amplitude within ±half_width of hz.
  double PeakNear(double hz, double half_width) const {
    double best = 0;
    for (std::size_t i = 0; i < f.size(); ++i) {
      if (std::abs(f[i] - hz) <= half_width) best = std::max(best, a[i]);
    }
    return best;
  }
  double Median() const {
    std::vector<double> s = a;
    std::nth_element(s.begin(), s.begin() + s.size() / 2, s.end());
    return s[s.size() / 2];
  }
};

Spectrum CalcSpectrum(const Eigen::ArrayXd& x, double fs, double lo, double hi) {
  Spectrum s;
  for (double f = lo; f <= hi; f += 0.25) {
    s.f.push_back(f);
    s.a.push_back(HannAmplitude(x, fs, f));
  }
  return s;
}

TEST(RotorDefect, OuterRaceDefectPeaksAtBpfoInTheVerticalDisplacement) {
  const TransientSpec spec = DefectSpec(DefectLocation::kOuterRace);
  const TransientResult r = SimulateTransient(spec);
  TransientSpec healthy_spec = spec;
  healthy_spec.bearings[0].setup.defects.clear();
  const TransientResult healthy = SimulateTransient(healthy_spec);
  ASSERT_TRUE(r.summary.IsSolutionUsable() && healthy.summary.IsSolutionUsable());
  const double bpfo = Bpfo(spec);
  const Spectrum s = CalcSpectrum(r.bearings[0].displacement.y, r.sample_rate, 5, 400);
  const auto peak = std::max_element(s.a.begin(), s.a.end());
  EXPECT_NEAR(s.f[peak - s.a.begin()], bpfo, 0.5);  // within half a bin of BPFO
  // The healthy bearing already shows BPFO (the rollers passing the load zone, ~4.7e-8 m); the
  // defect raises it about fourfold and its harmonic about twofold.
  const Eigen::ArrayXd& y_healthy = healthy.bearings[0].displacement.y;
  EXPECT_GT(*peak, 3 * HannAmplitude(y_healthy, 5000, bpfo));
  EXPECT_GT(s.PeakNear(2 * bpfo, 0.5), 1.5 * HannAmplitude(y_healthy, 5000, 2 * bpfo));
  EXPECT_GT(s.PeakNear(2 * bpfo, 0.5), 100 * s.Median());
}

TEST(RotorDefect, InnerRaceDefectPeaksAtShaftFrequencyAndBpfiSidebands) {
  const TransientSpec spec = DefectSpec(DefectLocation::kInnerRace);
  const TransientResult r = SimulateTransient(spec);
  ASSERT_TRUE(r.summary.IsSolutionUsable()) << r.summary.message;
  const CharacteristicFrequencies f =
      CalcCharacteristicFrequencies(spec.bearings[0].setup.geometry, {spec.speed, 0});
  TransientSpec healthy_spec = spec;
  healthy_spec.bearings[0].setup.defects.clear();
  const TransientResult healthy = SimulateTransient(healthy_spec);
  // The defect is loaded about once a revolution (the light gravity load makes a narrow load
  // zone): a comb of lines at k f_R and BPFI ± k f_R, 12.5 Hz apart, that the healthy rotor lacks.
  const Spectrum s = CalcSpectrum(r.bearings[0].displacement.y, r.sample_rate, 5, 400);
  const Spectrum h = CalcSpectrum(healthy.bearings[0].displacement.y, r.sample_rate, 5, 400);
  for (double hz : {f.shaft_hz, f.bpfi_hz - f.shaft_hz, f.bpfi_hz + f.shaft_hz}) {
    const double line = s.PeakNear(hz, 0.5);
    // A local maximum within half a bin, above the valleys half a line spacing away (observed
    // 6× at f_R, 14× at the sidebands) ...
    EXPECT_GE(line, s.PeakNear(hz, 4) * 0.999) << hz << " Hz";
    EXPECT_GT(line, 3 * std::max(s.At(hz - f.shaft_hz / 2), s.At(hz + f.shaft_hz / 2)))
        << hz << " Hz";
    // ... and made by the defect.
    EXPECT_GT(line, 100 * h.PeakNear(hz, 0.5)) << hz << " Hz";
  }
}

// --- Run control ----------------------------------------------------------------------------

TEST(RotorRunControl, ProgressIsReportedEveryFewPercentAndEndsAtOne) {
  TransientSpec spec;
  spec.duration = 0.2;
  spec.sample_rate = 2000;
  std::vector<double> reports;
  TransientOptions options;
  options.progress = [&](double p) { reports.push_back(p); };
  const TransientResult r = SimulateTransient(spec, options);
  ASSERT_EQ(r.summary.termination, TransientTermination::kCompleted) << r.summary.message;
  ASSERT_FALSE(reports.empty());
  EXPECT_EQ(reports.back(), 1.0);
  double previous = 0;
  for (double p : reports) {
    EXPECT_GE(p, previous);
    EXPECT_LE(p - previous, 0.05);
    previous = p;
  }
  EXPECT_EQ(r.summary.samples, 400);
  EXPECT_EQ(r.bearings[1].acceleration.z.size(), 400);
  EXPECT_GT(r.summary.rhs_evaluations, 6 * r.summary.accepted_steps);
}

TEST(RotorRunControl, CancellationStopsInsideTheLoopAndKeepsTheSamplesSoFar) {
  TransientSpec spec;
  spec.sample_rate = 2000;
  bool cancel = false;
  TransientOptions options;
  options.progress = [&](double p) { cancel = cancel || p >= 0.5; };
  options.cancel_requested = [&] { return cancel; };
  const TransientResult r = SimulateTransient(spec, options);
  EXPECT_EQ(r.summary.termination, TransientTermination::kCancelled);
  EXPECT_FALSE(r.summary.IsSolutionUsable());
  EXPECT_STREQ(ToString(r.summary.termination), "cancelled");
  EXPECT_GT(r.summary.samples, 0);
  EXPECT_LT(r.summary.samples, 2000);
  EXPECT_EQ(r.bearings[0].displacement.y.size(), r.summary.samples);
  EXPECT_EQ(r.displacement[4].size(), r.summary.samples);
  EXPECT_NEAR(r.summary.simulated_time, 0.55, 0.01);
}

TEST(RotorRunControl, WallTimeLimitAndStepUnderflowAreResultsNotExceptions) {
  TransientSpec spec;
  TransientOptions options;
  options.wall_time_limit = 1e-9;
  const TransientResult late = SimulateTransient(spec, options);
  EXPECT_EQ(late.summary.termination, TransientTermination::kWallTimeExceeded);
  EXPECT_STREQ(ToString(late.summary.termination), "wall_time_exceeded");

  spec.relative_tolerance = 1e-30;  // below rounding: no step can pass the error test
  spec.absolute_tolerance = 1e-300;
  const TransientResult stuck = SimulateTransient(spec);
  EXPECT_EQ(stuck.summary.termination, TransientTermination::kStepUnderflow);
  EXPECT_NE(stuck.summary.message.find("step size underflow"), std::string::npos);
}

}  // namespace
}  // namespace srblab::engine
