// The healthy half of BearingForceModel::CalcForceBlock (bearing_force.h): every roller's eq. 1–8
// force summed over rollers, for kHealthyBlockLanes instants side by side, one SIMD lane per
// instant. Per lane the operations are SumHealthyForces' (bearing_force.cc) in its order and
// without fused multiply-adds, so each lane is the scalar loop's sum bit for bit; that scalar loop
// stays the oracle (tests/engine/force_block_test.cc).
//
// Two kernels compute the same thing: a portable one on Eigen arrays (SSE2, every x86-64 and
// other CPUs), and one in AVX2 intrinsics (four doubles per instruction) chosen at run time on
// CPUs that have AVX2. A build never needs -march: one binary runs on any machine.
#pragma once

namespace srblab::engine::internal {

inline constexpr int kHealthyBlockLanes = 16;

// One bearing's roller layout and law, at one displacement.
struct HealthyBlockLaw {
  const double* base_cos;  // cos β_ji at cage angle 0, per roller
  const double* base_sin;  // sin β_ji at cage angle 0
  const double* axial0;    // s_j A0 sin φ0, per roller (m)
  int rollers;
  double radial0;     // A0 cos φ0 (m)
  double ex, ey, ez;  // displacement (m)
  double offset;      // r_out + r_in − d_r (m): A_ji beyond it is a compression
  double stiffness;   // k_tot (N/m^1.5)
};

// Force sums of kHealthyBlockLanes instants; lane j's cage is turned by (cos_cage[j],
// sin_cage[j]).
struct HealthyBlockSums {
  double x[kHealthyBlockLanes], y[kHealthyBlockLanes], z[kHealthyBlockLanes];
};

using HealthyBlockKernel = void (*)(const HealthyBlockLaw& law, const double* cos_cage,
                                    const double* sin_cage, HealthyBlockSums* sums);

void SumHealthyBlockPortable(const HealthyBlockLaw& law, const double* cos_cage,
                             const double* sin_cage, HealthyBlockSums* sums);
// Null where this build or this CPU has no AVX2.
HealthyBlockKernel HealthyBlockAvx2();
// The fastest kernel this CPU runs, chosen once.
HealthyBlockKernel HealthyBlockKernelForThisCpu();

}  // namespace srblab::engine::internal
