// Static external loads on the rigid rotor (rotor.h RotorLoad, docs/MODEL.md §8): the lever rule
// on linear springs, the weight written as a load at the centre of mass, and refusals.
#include <gtest/gtest.h>

#include <cmath>

#include "srblab/engine/errors.h"
#include "srblab/engine/rotor.h"

namespace srblab::engine {
namespace {

// The static Newton stops at |M⁻¹R|∞ ≤ 1e-11 m/s² (rotor_static.cc); on 5e7 N/m springs and a
// 25 kg rotor that is a displacement error far below 1e-12 of the sag: 1e-10 relative leaves room.
constexpr double kStaticRelative = 1e-10;

TEST(RotorLoad, LinearSpringsShareALoadByTheLeverRule) {
  TransientSpec spec;
  spec.linear_bearing_stiffness = 5e7;  // N/m
  spec.gravity = 0;
  const double station = 0.40;  // m from the shaft start, between the bearings (0.130, 0.470)
  spec.loads = {{.force = Eigen::Vector3d(300, -2000, 0), .position = station}};
  const RotorEquilibrium eq = SolveRotorStaticEquilibrium(spec);
  ASSERT_TRUE(eq.converged) << eq.message;
  // Lever rule about the bearing centres: B_0 = −F (z_1 − z_l)/(z_1 − z_0), B_1 = −F − B_0.
  const double z0 = spec.bearings[0].position, z1 = spec.bearings[1].position;
  const Eigen::Vector3d force = spec.loads[0].force;
  const Eigen::Vector3d b0 = -force * (z1 - station) / (z1 - z0);
  const Eigen::Vector3d b1 = -force - b0;
  for (int c = 0; c < 2; ++c) {
    EXPECT_NEAR(eq.bearing_force[0](c), b0(c), kStaticRelative * force.norm());
    EXPECT_NEAR(eq.bearing_force[1](c), b1(c), kStaticRelative * force.norm());
    // The springs: e_k = −B_k / k.
    const double e0 = -b0(c) / spec.linear_bearing_stiffness;
    EXPECT_NEAR(eq.bearing_displacement[0](c), e0, kStaticRelative * std::abs(e0) + 1e-18);
  }
}

TEST(RotorLoad, TheWeightAsALoadAtTheCentreOfMassGivesTheGravityEquilibrium) {
  TransientSpec with_gravity;
  const MassProperties p = CalcMassProperties(with_gravity.rotor);
  TransientSpec with_load = with_gravity;
  with_load.gravity = 0;
  with_load.loads = {{.force = Eigen::Vector3d(0, -p.mass * with_gravity.gravity, 0),
                      .position = p.centre_of_mass}};
  const RotorEquilibrium a = SolveRotorStaticEquilibrium(with_gravity);
  const RotorEquilibrium b = SolveRotorStaticEquilibrium(with_load);
  ASSERT_TRUE(a.converged && b.converged) << a.message << " / " << b.message;
  // Two routes to one equilibrium on the nonlinear bearings: equal to the Newton tolerance.
  const double sag = std::abs(a.displacement(1));
  EXPECT_NEAR((a.displacement - b.displacement).lpNorm<Eigen::Infinity>(), 0, 1e-9 * sag);
  for (int k = 0; k < 2; ++k) {
    EXPECT_NEAR((a.bearing_force[k] - b.bearing_force[k]).norm(), 0,
                1e-7 * p.mass * with_gravity.gravity);
  }
}

TEST(RotorLoad, AHeavierLoadDeflectsTheNearerBearingMoreAndStaysInTheTransient) {
  TransientSpec spec;
  spec.speed = 0;  // no roller motion: the static state holds for all time
  spec.duration = 0.05;
  spec.run_in = 0;
  spec.sample_rate = 5000;
  spec.relative_tolerance = 1e-10;
  spec.absolute_tolerance = 1e-15;
  spec.loads = {{.force = Eigen::Vector3d(0, -5000, 0), .position = 0.2}};  // nearer bearing 1
  const RotorEquilibrium eq = SolveRotorStaticEquilibrium(spec);
  ASSERT_TRUE(eq.converged) << eq.message;
  const MassProperties p = CalcMassProperties(spec.rotor);
  const double total = 5000 + p.mass * spec.gravity;
  EXPECT_NEAR(eq.bearing_force[0].y() + eq.bearing_force[1].y(), total, 1e-9 * total);
  EXPECT_GT(eq.bearing_force[0].y(), eq.bearing_force[1].y());
  EXPECT_LT(eq.bearing_displacement[0].y(), eq.bearing_displacement[1].y());
  const TransientResult r = SimulateTransient(spec);
  ASSERT_TRUE(r.summary.IsSolutionUsable()) << r.summary.message;
  EXPECT_LE((r.bearings[0].displacement.y - eq.bearing_displacement[0].y()).abs().maxCoeff(),
            1e-12);  // m: the state stays at its equilibrium
}

TEST(RotorLoad, AStationOffTheShaftOrANonFiniteForceIsRefusedNamingTheLoad) {
  TransientSpec spec;
  spec.loads = {{.force = Eigen::Vector3d(0, -100, 0), .position = 0.7}};  // the shaft is 0.6 m
  try {
    SolveRotorStaticEquilibrium(spec);
    FAIL() << "a load beyond the shaft's end was accepted";
  } catch (const InvalidParameter& e) {
    EXPECT_EQ(e.parameter(), "loads[0].position");
  }
  spec.loads = {{.force = Eigen::Vector3d(0, NAN, 0), .position = 0.3}};
  try {
    SolveRotorStaticEquilibrium(spec);
    FAIL() << "a NaN force was accepted";
  } catch (const InvalidParameter& e) {
    EXPECT_EQ(e.parameter(), "loads[0].force.y");
  }
}

}  // namespace
}  // namespace srblab::engine
