// Philox4x32-10 for a block of lanes on explicit vectors, for the step body's per-step draws
// (kernel/message_lanes.inc: radar noise and message loss). Included inside the kernel_<isa>.cpp
// files, which define PLATOON_KERNEL_NS and PLATOON_KERNEL_VECTOR_BYTES (16, 32 or 64).
//
// Why not core/philox.h lane by lane: its 32 x 32 -> 64-bit
// products travel in 64-bit lanes, and without AVX-512DQ's vpmullq GCC turns a 64-bit product by
// a constant into shifts and adds (about 14 instructions where one vpmuludq does), so AVX2 drew
// at a fifth of AVX-512's rate per lane. Here the product is one _mm*_mul_epu32 (vpmuludq) per
// vector on every ISA, the words' high halves are never cleared (nothing reads them), and several
// rows of draws go through the rounds together, so that the rounds of independent vectors
// overlap. Same words as core/philox.h bit for bit (integer arithmetic;
// tests/kernel/informed_kernel_test.cpp checks the noisy and lossy modes against the reference
// sample by sample, across sample 2^32 too, and every ISA's bits against the others').
#pragma once

#include <immintrin.h>

#include <cstdint>
#include <cstring>

#include "core/inline.h"
#include "core/philox.h"

namespace platoon {
namespace PLATOON_KERNEL_NS {
namespace {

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

//! The counter words of one draw per lane beside the lane's sample: word 1's index bits (c1),
//! word 2 (c2: the vehicle) and word 3 (c3: the stream and the index's low bits).
struct DrawCounter {
  std::uint32_t c1, c2, c3;
};

//! The words of draws for a block of Lanes lanes, one row of draws per counter: for row n < rows,
//! out[(n * 4 + w) * Lanes + j] = word w of philox4x32_10({lo[j], hi[j] | c1, c2, c3}, k0, k1).
//! Up to Group rows go through the rounds together (their vectors overlap).
template <int Lanes, int Group = 4>
PLATOON_INLINE void philox_block_rows(const std::uint32_t* lo, const std::uint32_t* hi,
                                      const DrawCounter* counters, int rows, std::uint32_t k0,
                                      std::uint32_t k1, std::uint32_t* out) {
  static_assert(Lanes % kPhiloxLanes == 0);
  constexpr int V = Lanes / kPhiloxLanes;  // vectors per row
  constexpr int G = Group * V;
  const PhiloxLanes m0 = PhiloxLanes{} + kPhiloxM0, m1 = PhiloxLanes{} + kPhiloxM1;
  for (int first = 0; first < rows; first += Group) {
    const int n = rows - first < Group ? rows - first : Group;
    PhiloxLanes w0[G], w1[G], w2[G], w3[G];
    for (int g = 0; g < G; ++g) {
      // Rows past the last repeat it: their words are computed and never stored.
      const DrawCounter& c = counters[first + (g / V < n ? g / V : n - 1)];
      const int lane = (g % V) * kPhiloxLanes;
      w0[g] = load_words(lo + lane);
      w1[g] = load_words(hi + lane) | c.c1;
      w2[g] = PhiloxLanes{} + c.c2;
      w3[g] = PhiloxLanes{} + c.c3;
    }
    std::uint64_t key0 = k0, key1 = k1;
#pragma GCC unroll 10
    for (int round = 0; round < 10; ++round) {
#pragma GCC unroll 16
      for (int g = 0; g < G; ++g) {  // core/philox.h's round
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
    for (int g = 0; g < n * V; ++g) {
      std::uint32_t* row = out + static_cast<std::size_t>(first + g / V) * 4 * Lanes;
      const int lane = (g % V) * kPhiloxLanes;
      store_words(row + lane, w0[g]);
      store_words(row + Lanes + lane, w1[g]);
      store_words(row + 2 * Lanes + lane, w2[g]);
      store_words(row + 3 * Lanes + lane, w3[g]);
    }
  }
}

}  // namespace
}  // namespace PLATOON_KERNEL_NS
}  // namespace platoon
