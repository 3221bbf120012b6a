// The kernel's entry points for one instruction set, included by its kernel_*_<isa>.cpp files,
// which define PLATOON_KERNEL_NS (a namespace private to that file), PLATOON_KERNEL_VECTOR_BYTES,
// PLATOON_KERNEL_ISA (the ISA's name) and PLATOON_KERNEL_PART, the entries the file compiles:
//  - ideal: the ideal feed in double and in float (kernel_ideal_<isa>, kernel_ideal_single_<isa>);
//  - measured: the measured feeds in double, and the radar draws' floor (kernel_measured_<isa>,
//    kernel_draws_<isa>);
//  - measured_single: the measured feeds in float (kernel_measured_single_<isa>).
// Three files per ISA, so that a parallel build compiles them side by side.
#include "kernel/block_driver.inc"

#define PLATOON_CAT2(a, b) a##b
#define PLATOON_CAT(a, b) PLATOON_CAT2(a, b)
#define PLATOON_PART_ideal 1
#define PLATOON_PART_measured 2
#define PLATOON_PART_measured_single 3
#define PLATOON_PART PLATOON_CAT(PLATOON_PART_, PLATOON_KERNEL_PART)

namespace platoon {

#if PLATOON_PART == 1
void PLATOON_CAT(kernel_ideal_, PLATOON_KERNEL_ISA)(const KernelConfig& k, BatchState& s) {
  PLATOON_KERNEL_NS::run_batch<double, Feed::ideal>(k, s, s.block);
}
void PLATOON_CAT(kernel_ideal_single_, PLATOON_KERNEL_ISA)(const KernelConfig& k, BatchState& s) {
  PLATOON_KERNEL_NS::run_batch<float, Feed::ideal>(k, s, s.block_single);
}
#elif PLATOON_PART == 2
void PLATOON_CAT(kernel_measured_, PLATOON_KERNEL_ISA)(const KernelConfig& k, BatchState& s) {
  PLATOON_KERNEL_NS::run_batch<double, Feed::direct, Feed::delayed, Feed::lossy>(k, s, s.block);
}

//! The radar draws alone, for `platoon bench --informed`'s floor rows: at every step, every
//! follower's noise in every lane of the batch (the counter words of the lockstep driver), as its
//! normals or only the Philox words they read (as two uniforms); no state moves. Returns their
//! sum, so that nothing is optimised away.
double PLATOON_CAT(kernel_draws_, PLATOON_KERNEL_ISA)(const KernelConfig& k, BatchState& s,
                                                      DrawFloor which) {
  using namespace PLATOON_KERNEL_NS;
  constexpr int W = Lanes<double>::width;
  BlockMemory<double>& m = s.block;
  const int N = k.followers;
  const double gap_m = k.channel.radar.spec.gap_noise_m;
  const double rel_mps = k.channel.radar.spec.rel_speed_noise_mps;
  double sum = 0;
  for (int lane0 = 0; lane0 < s.padded; lane0 += W) {
    std::copy_n(s.sample_lo.begin() + lane0, W, m.sample_lo.begin());
    std::copy_n(s.sample_hi.begin() + lane0, W, m.sample_hi.begin());
    for (std::int64_t step = 0; step < k.steps; ++step) {
      const auto index = static_cast<std::uint64_t>(step);
      const std::uint32_t w1 = rng_counter_word1(0, index);
      const std::uint32_t w3 = rng_counter_word3(Stream::radar_noise, index);
      if (which == DrawFloor::radar_noise) {
        noise_normals<W>(N, k.key0, k.key1, w1, w3, m.sample_lo.data(), m.sample_hi.data(),
                         m.words.data(), m.noise.data());
        for (int i = N; i >= 1; --i) {
          const float* z = m.noise.data() + static_cast<std::size_t>(i) * 2 * W;
#pragma omp simd reduction(+ : sum)
          for (int j = 0; j < W; ++j)
            sum += gap_m * static_cast<double>(z[j]) + rel_mps * static_cast<double>(z[W + j]);
        }
      } else {
        thread_local std::vector<DrawCounter> counters;
        counters.clear();
        for (int odd = 1; odd <= N; odd += 2) counters.push_back({w1, radar_noise_draw(odd), w3});
        philox_block_rows<W>(m.sample_lo.data(), m.sample_hi.data(), counters.data(),
                             static_cast<int>(counters.size()), k.key0, k.key1, m.words.data());
        for (int i = N; i >= 1; --i) {
          const std::uint32_t* w = m.words.data() + static_cast<std::size_t>((i - 1) / 2) * 4 * W +
                                   (radar_noise_high_words(i) ? 2 * W : 0);
#pragma omp simd reduction(+ : sum)
          for (int j = 0; j < W; ++j)
            sum += gap_m * (exact_double_of_u32(w[j]) * 0x1.0p-32) +
                   rel_mps * (exact_double_of_u32(w[W + j]) * 0x1.0p-32);
        }
      }
    }
  }
  return sum;
}
#elif PLATOON_PART == 3
void PLATOON_CAT(kernel_measured_single_, PLATOON_KERNEL_ISA)(const KernelConfig& k,
                                                              BatchState& s) {
  PLATOON_KERNEL_NS::run_batch<float, Feed::direct, Feed::delayed, Feed::lossy>(k, s,
                                                                               s.block_single);
}
#else
#error "PLATOON_KERNEL_PART must be ideal, measured or measured_single"
#endif

}  // namespace platoon
