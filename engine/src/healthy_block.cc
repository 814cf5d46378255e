#include "internal/healthy_block.h"

#include <Eigen/Core>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define SRBLAB_HAVE_AVX2_KERNEL 1
#endif

namespace srblab::engine::internal {

void SumHealthyBlockPortable(const HealthyBlockLaw& law, const double* cos_cage,
                             const double* sin_cage, HealthyBlockSums* sums) {
  using Lanes = Eigen::Array<double, kHealthyBlockLanes, 1>;
  const Eigen::Map<const Lanes> c(cos_cage), s(sin_cage);
  const double offset = law.offset, offset_squared = offset * offset;
  const double k = law.stiffness;
  Lanes sum_x = Lanes::Zero(), sum_y = Lanes::Zero(), sum_z = Lanes::Zero();
  for (int i = 0; i < law.rollers; ++i) {
    const Lanes cos_beta = law.base_cos[i] * c - law.base_sin[i] * s;
    const Lanes sin_beta = law.base_sin[i] * c + law.base_cos[i] * s;
    const Lanes radial = law.radial0 + law.ex * cos_beta + law.ey * sin_beta;  // eq. 4
    const double axial = law.axial0[i] + law.ez;
    const Lanes distance_squared = radial * radial + axial * axial;
    const auto loaded = distance_squared > offset_squared;
    if (!loaded.any()) continue;                       // in its clearance at every instant: no load
    const Lanes distance = distance_squared.sqrt();    // A (eq. 3)
    const Lanes delta = (distance - offset).max(0.0);  // eqs. 5, 6
    const Lanes load = k * delta * delta.sqrt();       // eq. 1
    // An unloaded lane adds an exact zero, as the scalar loop's skip adds nothing.
    const Lanes load_per_distance = loaded.select(load / distance, 0.0);
    sum_x -= load_per_distance * radial * cos_beta;
    sum_y -= load_per_distance * radial * sin_beta;
    sum_z -= load_per_distance * axial;
  }
  Eigen::Map<Lanes>(sums->x) = sum_x;
  Eigen::Map<Lanes>(sums->y) = sum_y;
  Eigen::Map<Lanes>(sums->z) = sum_z;
}

#ifdef SRBLAB_HAVE_AVX2_KERNEL
namespace {

constexpr int kDoublesPerVector = 4;
constexpr int kVectors = kHealthyBlockLanes / kDoublesPerVector;
static_assert(kHealthyBlockLanes % kDoublesPerVector == 0);

// SumHealthyBlockPortable's operations, four lanes per instruction. Only this function is
// compiled for AVX2 (no FMA: a fused multiply-add rounds once and would part from the oracle),
// and it calls nothing but intrinsics, so no AVX2 code can reach a CPU without it.
__attribute__((target("avx2"))) void SumHealthyBlockAvx2(const HealthyBlockLaw& law,
                                                         const double* cos_cage,
                                                         const double* sin_cage,
                                                         HealthyBlockSums* sums) {
  __m256d c[kVectors], s[kVectors], sum_x[kVectors], sum_y[kVectors], sum_z[kVectors];
  for (int v = 0; v < kVectors; ++v) {
    c[v] = _mm256_loadu_pd(cos_cage + kDoublesPerVector * v);
    s[v] = _mm256_loadu_pd(sin_cage + kDoublesPerVector * v);
    sum_x[v] = sum_y[v] = sum_z[v] = _mm256_setzero_pd();
  }
  const __m256d radial0 = _mm256_set1_pd(law.radial0);
  const __m256d ex = _mm256_set1_pd(law.ex), ey = _mm256_set1_pd(law.ey);
  const __m256d offset = _mm256_set1_pd(law.offset);
  const __m256d offset_squared = _mm256_set1_pd(law.offset * law.offset);
  const __m256d k = _mm256_set1_pd(law.stiffness);
  const __m256d zero = _mm256_setzero_pd();
  for (int i = 0; i < law.rollers; ++i) {
    const __m256d base_cos = _mm256_set1_pd(law.base_cos[i]);
    const __m256d base_sin = _mm256_set1_pd(law.base_sin[i]);
    const double axial_scalar = law.axial0[i] + law.ez;
    const __m256d axial = _mm256_set1_pd(axial_scalar);
    const __m256d axial_squared = _mm256_set1_pd(axial_scalar * axial_scalar);
    __m256d cos_beta[kVectors], sin_beta[kVectors], radial[kVectors], distance_squared[kVectors],
        loaded[kVectors];
    __m256d any = zero;
    for (int v = 0; v < kVectors; ++v) {
      cos_beta[v] = _mm256_sub_pd(_mm256_mul_pd(base_cos, c[v]), _mm256_mul_pd(base_sin, s[v]));
      sin_beta[v] = _mm256_add_pd(_mm256_mul_pd(base_sin, c[v]), _mm256_mul_pd(base_cos, s[v]));
      radial[v] = _mm256_add_pd(_mm256_add_pd(radial0, _mm256_mul_pd(ex, cos_beta[v])),
                                _mm256_mul_pd(ey, sin_beta[v]));
      distance_squared[v] = _mm256_add_pd(_mm256_mul_pd(radial[v], radial[v]), axial_squared);
      loaded[v] = _mm256_cmp_pd(distance_squared[v], offset_squared, _CMP_GT_OQ);
      any = _mm256_or_pd(any, loaded[v]);
    }
    if (_mm256_movemask_pd(any) == 0) continue;  // in its clearance at every instant: no load
    for (int v = 0; v < kVectors; ++v) {
      const __m256d distance = _mm256_sqrt_pd(distance_squared[v]);
      const __m256d delta = _mm256_max_pd(_mm256_sub_pd(distance, offset), zero);
      const __m256d load = _mm256_mul_pd(_mm256_mul_pd(k, delta), _mm256_sqrt_pd(delta));
      const __m256d load_per_distance = _mm256_and_pd(loaded[v], _mm256_div_pd(load, distance));
      sum_x[v] = _mm256_sub_pd(
          sum_x[v], _mm256_mul_pd(_mm256_mul_pd(load_per_distance, radial[v]), cos_beta[v]));
      sum_y[v] = _mm256_sub_pd(
          sum_y[v], _mm256_mul_pd(_mm256_mul_pd(load_per_distance, radial[v]), sin_beta[v]));
      sum_z[v] = _mm256_sub_pd(sum_z[v], _mm256_mul_pd(load_per_distance, axial));
    }
  }
  for (int v = 0; v < kVectors; ++v) {
    _mm256_storeu_pd(sums->x + kDoublesPerVector * v, sum_x[v]);
    _mm256_storeu_pd(sums->y + kDoublesPerVector * v, sum_y[v]);
    _mm256_storeu_pd(sums->z + kDoublesPerVector * v, sum_z[v]);
  }
}

}  // namespace
#endif

HealthyBlockKernel HealthyBlockAvx2() {
#ifdef SRBLAB_HAVE_AVX2_KERNEL
  if (__builtin_cpu_supports("avx2")) return &SumHealthyBlockAvx2;
#endif
  return nullptr;
}

HealthyBlockKernel HealthyBlockKernelForThisCpu() {
  static const HealthyBlockKernel kernel = [] {
    const HealthyBlockKernel avx2 = HealthyBlockAvx2();
    return avx2 != nullptr ? avx2 : &SumHealthyBlockPortable;
  }();
  return kernel;
}

}  // namespace srblab::engine::internal
