// core/philox.h against Random123 itself, bit for bit.
#include "core/philox.h"

#include <Random123/philox.h>

#include <array>
#include <catch2/catch.hpp>
#include <cstdint>

#include "core/rng.h"

using namespace platoon;

namespace {

std::array<std::uint32_t, 4> random123(std::array<std::uint32_t, 4> c, std::uint32_t k0,
                                       std::uint32_t k1) {
  r123::Philox4x32 gen;
  const r123::Philox4x32::ctr_type ctr = {{c[0], c[1], c[2], c[3]}};
  const r123::Philox4x32::key_type key = {{k0, k1}};
  const auto out = gen(ctr, key);
  return {out[0], out[1], out[2], out[3]};
}

//! A small generator of test inputs (splitmix64), independent of what is tested.
std::uint64_t splitmix(std::uint64_t& s) {
  std::uint64_t z = (s += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

}  // namespace

TEST_CASE("philox4x32_10 equals r123::Philox4x32 on many counters and keys", "[philox]") {
  std::uint64_t state = 12345;
  const std::uint32_t edges[] = {0u, 1u, 0x7fffffffu, 0x80000000u, 0xfffffffeu, 0xffffffffu};
  int checked = 0;
  for (int n = 0; n < 200000; ++n) {
    std::array<std::uint32_t, 4> c;
    for (auto& w : c) w = static_cast<std::uint32_t>(splitmix(state));
    std::uint32_t k0 = static_cast<std::uint32_t>(splitmix(state)),
                  k1 = static_cast<std::uint32_t>(splitmix(state));
    if (n < 6 * 6) {  // edge words in every position, keys included
      for (auto& w : c) w = edges[n % 6];
      k0 = edges[n / 6];
      k1 = edges[(n + 3) % 6];
    }
    const PhiloxWords got = philox4x32_10({c[0], c[1], c[2], c[3]}, k0, k1);
    const auto want = random123(c, k0, k1);
    INFO("counter " << c[0] << " " << c[1] << " " << c[2] << " " << c[3] << " key " << k0 << " "
                    << k1);
    REQUIRE(got.w0 == want[0]);
    REQUIRE(got.w1 == want[1]);
    REQUIRE(got.w2 == want[2]);
    REQUIRE(got.w3 == want[3]);
    ++checked;
  }
  CHECK(checked == 200000);
}

TEST_CASE("the kernel's counter words give random_words' draw", "[philox][rng]") {
  // The kernel builds counters from rng_counter_word1/3 and a lane's sample words.
  const std::uint64_t seeds[] = {1, 0xdeadbeefcafe},
                      samples[] = {0, 77, (std::uint64_t{1} << 39) + 5},
                      indices[] = {0, 1, (std::uint64_t{1} << 24) + 3, kMaxRngIndex};
  for (std::uint64_t seed : seeds)
    for (std::uint64_t sample : samples)
      for (std::uint64_t index : indices) {
        const auto want = random_words(seed, sample, 7, Stream::loss, index);
        const PhiloxWords got = philox4x32_10(
            {static_cast<std::uint32_t>(sample),
             (static_cast<std::uint32_t>(sample >> 32) & 0xffu) | rng_counter_word1(0, index), 7u,
             rng_counter_word3(Stream::loss, index)},
            static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32));
        CHECK(got.w0 == want[0]);
        CHECK(got.w1 == want[1]);
        CHECK(got.w2 == want[2]);
        CHECK(got.w3 == want[3]);
      }
}
