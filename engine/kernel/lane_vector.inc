// One native SIMD vector of lanes, for the kernel's step body (kernel/step_body.inc, its law in
// law_lanes.inc, its drivers in block_driver.inc, which test its hit masks with any_lane).
// Included inside the per-ISA kernel_*.cpp files, which define PLATOON_KERNEL_NS and
// PLATOON_KERNEL_VECTOR_BYTES (16 for SSE2, 32 for AVX2, 64 for AVX-512).
//
// The vectors are GCC/Clang vector extensions: +, -, *, comparisons and `mask ? a : b` act lane by
// lane with the scalar IEEE semantics, so a step loop written with them does per lane exactly the
// operations of its scalar formula, whatever the width: every ISA gives the same bits (with
// -ffp-contract=off), and `u > w ? u : w` compiles to one maxpd. Writing the body over explicit
// vectors (rather than `omp simd` over a row) lets one iteration move every vehicle of a block of
// lanes, with the values it shares with its neighbours kept in registers.
#pragma once

#include <immintrin.h>

#include <cstdint>
#include <cstring>

#include "core/inline.h"

namespace platoon {
namespace PLATOON_KERNEL_NS {
namespace {

template <class T>
struct Lanes;

template <>
struct Lanes<double> {
  typedef double V __attribute__((vector_size(PLATOON_KERNEL_VECTOR_BYTES)));
  typedef std::int64_t M __attribute__((vector_size(PLATOON_KERNEL_VECTOR_BYTES)));
  static constexpr int width = PLATOON_KERNEL_VECTOR_BYTES / 8;
};

template <>
struct Lanes<float> {
  typedef float V __attribute__((vector_size(PLATOON_KERNEL_VECTOR_BYTES)));
  typedef std::int32_t M __attribute__((vector_size(PLATOON_KERNEL_VECTOR_BYTES)));
  static constexpr int width = PLATOON_KERNEL_VECTOR_BYTES / 4;
};

//! The vector at p (rows are 64-byte aligned, but memcpy keeps the access free of aliasing rules).
template <class T>
PLATOON_INLINE typename Lanes<T>::V load(const T* p) {
  typename Lanes<T>::V v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

template <class T>
PLATOON_INLINE void store(T* p, typename Lanes<T>::V v) {
  std::memcpy(p, &v, sizeof v);
}

template <class T>
PLATOON_INLINE typename Lanes<T>::V splat(T value) {
  return typename Lanes<T>::V{} + value;
}

//! True when any lane of a comparison's mask is set.
PLATOON_INLINE bool any_lane(Lanes<double>::M m) {
#if PLATOON_KERNEL_VECTOR_BYTES == 64
  return _mm512_test_epi64_mask((__m512i)m, (__m512i)m) != 0;
#elif PLATOON_KERNEL_VECTOR_BYTES == 32
  return _mm256_movemask_pd((__m256d)m) != 0;
#else
  return _mm_movemask_pd((__m128d)m) != 0;
#endif
}

PLATOON_INLINE bool any_lane(Lanes<float>::M m) {
#if PLATOON_KERNEL_VECTOR_BYTES == 64
  return _mm512_test_epi32_mask((__m512i)m, (__m512i)m) != 0;
#elif PLATOON_KERNEL_VECTOR_BYTES == 32
  return _mm256_movemask_ps((__m256)m) != 0;
#else
  return _mm_movemask_ps((__m128)m) != 0;
#endif
}

}  // namespace
}  // namespace PLATOON_KERNEL_NS
}  // namespace platoon
