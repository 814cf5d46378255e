// The SIMD force kernel (BearingForceModel::CalcForceBlock) against its oracle, the one-pose
// CalcForce with its scalar loop over rollers: the same operations in the same order per instant,
// so the forces must be equal bit for bit (the bound, 1e-12 relative, is far looser).
#include <gtest/gtest.h>

#include <array>
#include <numbers>
#include <vector>

#include "srblab/engine/bearing_force.h"
#include "srblab/engine/force_profile.h"
#include "srblab/engine/kinematics.h"

namespace srblab::engine {
namespace {

using std::numbers::pi;

constexpr int kBlock = BearingForceModel::kForceBlock;

BearingSetup WithDefects(int defects) {
  BearingSetup setup;
  for (int d = 0; d < defects; ++d) {
    setup.defects.push_back(
        {.location = d % 2 == 0 ? DefectLocation::kOuterRace : DefectLocation::kInnerRace,
         .shape = EllipticalConcavity{.semi_axis_a = 10e-3, .semi_axis_b = 5e-3, .depth = 0.05e-3},
         .position_angle = 1.5 * pi + d});
  }
  return setup;
}

// `count` instants 1/20 000 s apart at 750 rpm from t0, as a force profile samples them.
std::array<BearingPose, kBlock> Poses(const BearingSetup& setup, double t0, int count) {
  const RingSpeeds speeds{.inner = 2 * pi * 12.5, .outer = 0};
  std::array<BearingPose, kBlock> poses{};
  for (int j = 0; j < count; ++j) poses[j] = PoseAtTime(setup.geometry, speeds, t0 + j / 20000.0);
  return poses;
}

void ExpectBlockEqualsOneByOne(const BearingSetup& setup, const Eigen::Vector3d& e, double t0,
                               int count) {
  const BearingForceModel model(setup, {.inner = 2 * pi * 12.5, .outer = 0});
  const auto poses = Poses(setup, t0, count);
  std::array<double, kBlock> fx{}, fy{}, fz{};
  model.CalcForceBlock(e, poses.data(), count, fx.data(), fy.data(), fz.data());
  for (int j = 0; j < count; ++j) {
    const Eigen::Vector3d f = model.CalcForce(e, poses[j]);
    EXPECT_EQ(fx[j], f.x()) << "instant " << j << " t0 " << t0;
    EXPECT_EQ(fy[j], f.y()) << "instant " << j << " t0 " << t0;
    EXPECT_EQ(fz[j], f.z()) << "instant " << j << " t0 " << t0;
  }
}

TEST(ForceBlock, EqualsTheOnePoseKernelBitForBitHealthyAndWithDefects) {
  const std::vector<Eigen::Vector3d> displacements = {
      {0, -32.4e-6, 0}, {12e-6, -20e-6, 3e-6}, {-40e-6, 5e-6, -8e-6}, {0, 0, 0}};
  for (int defects : {0, 1, 4}) {
    for (const Eigen::Vector3d& e : displacements) {
      for (double t0 : {0.0, 0.0123, 0.4567}) {
        ExpectBlockEqualsOneByOne(WithDefects(defects), e, t0, kBlock);
      }
    }
  }
}

TEST(ForceBlock, APartialBlockFillsOnlyItsInstants) {
  const BearingSetup setup = WithDefects(1);
  ExpectBlockEqualsOneByOne(setup, {0, -32.4e-6, 0}, 0.25, 5);
  ExpectBlockEqualsOneByOne(setup, {0, -32.4e-6, 0}, 0.25, 1);
}

TEST(ForceBlock, WithSpeedEffectsFallsBackToTheOnePoseKernel) {
  BearingSetup setup = WithDefects(1);
  setup.speed_effects.centrifugal = true;
  ExpectBlockEqualsOneByOne(setup, {0, -32.4e-6, 0}, 0.1, kBlock);
}

// The whole profile through the blocks equals the profile evaluated instant by instant with
// the oracle (20 001 samples: blocks of 16 and a partial last one).
TEST(ForceBlock, AForceProfileEqualsItsInstantByInstantEvaluation) {
  ForceProfileSpec spec;
  spec.speeds.inner = 2 * pi * 12.5;
  spec.displacement = {0, -32.4e-6, 0};
  spec.duration = 1.00005;
  spec.bearing = WithDefects(1);
  const ForceProfile profile = CalcForceProfile(spec);
  ASSERT_EQ(profile.fy.size(), 20001);
  const BearingForceModel model(spec.bearing, spec.speeds);
  const double cage_speed = CalcCageSpeed(spec.bearing.geometry, spec.speeds);
  for (int i = 0; i < profile.fy.size(); ++i) {
    const double t = i / spec.sample_rate;
    const Eigen::Vector3d f =
        model.CalcForce(spec.displacement, {.cage_angle = cage_speed * t,
                                            .inner_ring_angle = spec.speeds.inner * t,
                                            .outer_ring_angle = 0});
    ASSERT_EQ(profile.fx(i), f.x()) << i;
    ASSERT_EQ(profile.fy(i), f.y()) << i;
    ASSERT_EQ(profile.fz(i), f.z()) << i;
  }
}

}  // namespace
}  // namespace srblab::engine
