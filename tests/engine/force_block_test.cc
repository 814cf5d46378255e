// The SIMD force kernel (BearingForceModel::CalcForceBlock) against its oracle, the one-pose
// CalcForce with its scalar loop over rollers: the same operations in the same order per instant,
// so the forces must be equal bit for bit (the bound, 1e-12 relative, is far looser).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include "internal/healthy_block.h"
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

// Both healthy-block kernels, each lane against this test's own scalar loop over rollers (eqs.
// 1–8 written out once more, in the kernels' operation order): the portable kernel runs here even
// where the CPU's AVX2 kernel is the one CalcForceBlock uses, so neither goes untested.
struct HandLaw {
  std::vector<double> base_cos, base_sin, axial0;
  internal::HealthyBlockLaw law;
};

// Two rows of 21 rollers with the 22216-EK's order of sizes (A0 ≈ 0.1 m, offset a few µm
// short of it), displaced so that some rollers are loaded at every instant, some at none and
// some at a few.
HandLaw MakeHandLaw(double ex, double ey, double ez) {
  HandLaw h;
  constexpr int kPerRow = 21;
  for (int row = 0; row < 2; ++row) {
    for (int i = 0; i < kPerRow; ++i) {
      const double beta = 2 * pi * i / kPerRow + 0.1 * row;
      h.base_cos.push_back(std::cos(beta));
      h.base_sin.push_back(std::sin(beta));
      h.axial0.push_back((row == 0 ? 1 : -1) * 0.01);
    }
  }
  const double radial0 = 0.1;
  const double offset = std::hypot(radial0, 0.01) - 2e-6;  // a 2 µm preload at zero displacement
  h.law = {.base_cos = h.base_cos.data(),
           .base_sin = h.base_sin.data(),
           .axial0 = h.axial0.data(),
           .rollers = 2 * kPerRow,
           .radial0 = radial0,
           .ex = ex,
           .ey = ey,
           .ez = ez,
           .offset = offset,
           .stiffness = 3.4e10};
  return h;
}

void ExpectKernelEqualsScalarLoop(internal::HealthyBlockKernel kernel, const HandLaw& h) {
  constexpr int kLanes = internal::kHealthyBlockLanes;
  std::array<double, kLanes> c{}, s{};
  for (int j = 0; j < kLanes; ++j) {
    c[j] = std::cos(0.0137 * j);
    s[j] = std::sin(0.0137 * j);
  }
  internal::HealthyBlockSums sums;
  kernel(h.law, c.data(), s.data(), &sums);
  const internal::HealthyBlockLaw& l = h.law;
  for (int j = 0; j < kLanes; ++j) {
    double fx = 0, fy = 0, fz = 0;
    for (int i = 0; i < l.rollers; ++i) {
      const double cos_beta = l.base_cos[i] * c[j] - l.base_sin[i] * s[j];
      const double sin_beta = l.base_sin[i] * c[j] + l.base_cos[i] * s[j];
      const double radial = l.radial0 + l.ex * cos_beta + l.ey * sin_beta;
      const double axial = l.axial0[i] + l.ez;
      const double distance = std::sqrt(radial * radial + axial * axial);
      const double delta = distance - l.offset;
      if (!(delta > 0)) continue;
      const double per_distance = l.stiffness * delta * std::sqrt(delta) / distance;
      fx -= per_distance * radial * cos_beta;
      fy -= per_distance * radial * sin_beta;
      fz -= per_distance * axial;
    }
    EXPECT_EQ(sums.x[j], fx) << "lane " << j;
    EXPECT_EQ(sums.y[j], fy) << "lane " << j;
    EXPECT_EQ(sums.z[j], fz) << "lane " << j;
  }
}

TEST(HealthyBlockKernels, EachLaneEqualsTheScalarLoopBitForBit) {
  std::vector<internal::HealthyBlockKernel> kernels = {&internal::SumHealthyBlockPortable};
  if (internal::HealthyBlockKernel avx2 = internal::HealthyBlockAvx2()) kernels.push_back(avx2);
  for (internal::HealthyBlockKernel kernel : kernels) {
    for (const Eigen::Vector3d& e :
         {Eigen::Vector3d(0, -30e-6, 0), Eigen::Vector3d(9e-6, 4e-6, 2e-6),
          Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 50e-6, -1e-6)}) {
      ExpectKernelEqualsScalarLoop(kernel, MakeHandLaw(e.x(), e.y(), e.z()));
    }
  }
}

TEST(HealthyBlockKernels, AreChosenForThisCpu) {
  const internal::HealthyBlockKernel avx2 = internal::HealthyBlockAvx2();
  EXPECT_EQ(internal::HealthyBlockKernelForThisCpu(),
            avx2 != nullptr ? avx2 : &internal::SumHealthyBlockPortable);
  if (avx2 == nullptr) GTEST_SKIP() << "no AVX2 on this CPU or build: the portable kernel runs";
}

}  // namespace
}  // namespace srblab::engine
