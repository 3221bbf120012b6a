// Philox4x32-10 for a row of lanes on explicit vectors, for the informed step loop's per-step
// draws (informed_steps.inc: radar noise and message loss). Included inside
// informed_kernel_<isa>.cpp, which defines PLATOON_KERNEL_NS and PLATOON_KERNEL_VECTOR_BYTES
// (16, 32 or 64).
//
// Why not core/philox.h inside the `omp simd` lane loops, as before: its 32 x 32 -> 64-bit
// products travel in 64-bit lanes, and without AVX-512DQ's vpmullq GCC turns a 64-bit product by
// a constant into shifts and adds (about 14 instructions where one vpmuludq does), so AVX2 drew
// at a fifth of AVX-512's rate per lane. Here the product is one _mm*_mul_epu32 (vpmuludq) per
// vector on every ISA, the words' high halves are never cleared (nothing reads them), and 32 lanes
// go through the rounds together, so that the rounds of independent vectors overlap. Same words as
// core/philox.h bit for bit (integer arithmetic; tests/kernel/informed_kernel_test.cpp compares
// every ISA's draws with the reference's).
#pragma once

#include <immintrin.h>

#include <cstdint>
#include <cstring>

#include "core/inline.h"
#include "core/philox.h"

namespace platoon {
namespace PLATOON_KERNEL_NS {
namespace {

//! The words of one Philox draw per lane, one row per word (BatchState's lane order).
struct WordRows {
  std::uint32_t* w0;
  std::uint32_t* w1;
  std::uint32_t* w2;
  std::uint32_t* w3;
};

typedef std::uint64_t PhiloxLanes __attribute__((vector_size(PLATOON_KERNEL_VECTOR_BYTES)));
typedef std::uint32_t PhiloxHalf __attribute__((vector_size(PLATOON_KERNEL_VECTOR_BYTES / 2)));
inline constexpr int kPhiloxLanes = PLATOON_KERNEL_VECTOR_BYTES / 8;

//! The 64-bit products of the low 32 bits of a and b, lane by lane (the high halves are ignored:
//! vpmuludq, one micro-op on every ISA, where AVX-512's vpmullq takes three and a longer latency).
PLATOON_INLINE PhiloxLanes mul_low32(PhiloxLanes a, PhiloxLanes b) {
#if PLATOON_KERNEL_VECTOR_BYTES == 64
  // maskz with every lane set: vpmuludq, without GCC 12's false "may be used uninitialized"
  // warning from _mm512_mul_epu32's undefined pass-through operand.
  return (PhiloxLanes)_mm512_maskz_mul_epu32(static_cast<__mmask8>(0xff), (__m512i)a, (__m512i)b);
#elif PLATOON_KERNEL_VECTOR_BYTES == 32
  return (PhiloxLanes)_mm256_mul_epu32((__m256i)a, (__m256i)b);
#else
  return (PhiloxLanes)_mm_mul_epu32((__m128i)a, (__m128i)b);
#endif
}

//! kPhiloxLanes 32-bit words from p, each in the low half of a 64-bit lane.
PLATOON_INLINE PhiloxLanes load_words(const std::uint32_t* p) {
  PhiloxHalf h;
  std::memcpy(&h, p, sizeof h);
  return __builtin_convertvector(h, PhiloxLanes);
}

//! The low halves of v's lanes to kPhiloxLanes 32-bit words at p.
PLATOON_INLINE void store_words(std::uint32_t* p, PhiloxLanes v) {
  const PhiloxHalf h = __builtin_convertvector(v, PhiloxHalf);
  std::memcpy(p, &h, sizeof h);
}

//! philox_rows for the Lanes lanes from j: Lanes / kPhiloxLanes vectors go through the rounds
//! together, so that the rounds of independent vectors overlap.
template <int Lanes>
PLATOON_INLINE void philox_block(const std::uint32_t* lo, const std::uint32_t* hi, std::uint32_t c1,
                                 std::uint32_t c2, std::uint32_t c3, std::uint32_t k0,
                                 std::uint32_t k1, int j, const WordRows& out) {
  constexpr int G = Lanes / kPhiloxLanes;
  const PhiloxLanes m0 = PhiloxLanes{} + kPhiloxM0, m1 = PhiloxLanes{} + kPhiloxM1;
  PhiloxLanes w0[G], w1[G], w2[G], w3[G];
  for (int g = 0; g < G; ++g) {
    w0[g] = load_words(lo + j + g * kPhiloxLanes);
    w1[g] = load_words(hi + j + g * kPhiloxLanes) | c1;
    w2[g] = PhiloxLanes{} + c2;
    w3[g] = PhiloxLanes{} + c3;
  }
  std::uint64_t key0 = k0, key1 = k1;
#pragma GCC unroll 10
  for (int round = 0; round < 10; ++round) {
#pragma GCC unroll 16
    for (int g = 0; g < G; ++g) {  // core/philox.h's round
      // Only each lane's low half is a word: the high halves of w1 and w3 (the products' high
      // words) and so of w0 and w2 are left as they come, since mul_low32 and store_words read
      // the low halves only, and the XOR keeps the halves apart.
      const PhiloxLanes p0 = mul_low32(w0[g], m0), p1 = mul_low32(w2[g], m1);
      const PhiloxLanes n0 = (p1 >> 32) ^ w1[g] ^ key0;
      const PhiloxLanes n2 = (p0 >> 32) ^ w3[g] ^ key1;
      w1[g] = p1;
      w3[g] = p0;
      w0[g] = n0;
      w2[g] = n2;
    }
    key0 = (key0 + kPhiloxW0) & 0xffffffffULL;
    key1 = (key1 + kPhiloxW1) & 0xffffffffULL;
  }
  for (int g = 0; g < G; ++g) {
    const int at = j + g * kPhiloxLanes;
    store_words(out.w0 + at, w0[g]);
    store_words(out.w1 + at, w1[g]);
    store_words(out.w2 + at, w2[g]);
    store_words(out.w3 + at, w3[g]);
  }
}

//! out[j] = philox4x32_10({lo[j], hi[j] | c1, c2, c3}, k0, k1) for j < lanes (a multiple of 16,
//! which BatchState's stride is): 32 lanes at a time (measured faster than 16 with AVX2 and
//! AVX-512), then 16.
void philox_rows(const std::uint32_t* lo, const std::uint32_t* hi, std::uint32_t c1,
                 std::uint32_t c2, std::uint32_t c3, std::uint32_t k0, std::uint32_t k1, int lanes,
                 const WordRows& out) {
  int j = 0;
  for (; j + 32 <= lanes; j += 32) philox_block<32>(lo, hi, c1, c2, c3, k0, k1, j, out);
  if (j < lanes) philox_block<16>(lo, hi, c1, c2, c3, k0, k1, j, out);
}

}  // namespace
}  // namespace PLATOON_KERNEL_NS
}  // namespace platoon
