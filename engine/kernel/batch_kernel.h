#pragma once
//! The batch kernel: `lanes` platoons stepped together, samples along SIMD lanes.
//!
//! One step body (kernel/step_body.inc) runs every mode: the paper's platoon with every stage at
//! identity, what a follower knows (model/channel/stages.h) and how vehicles brake
//! (model/dynamics/stages.h), in double or, with Scenario::precision single, in float. Its choices
//! are template parameters fixed once per batch (kernel/step_plan.inc); it is compiled once per
//! instruction set (kernel_<isa>.cpp) and chosen at run time, and every ISA gives the same bits
//! (-ffp-contract=off). In double, against kernel/reference.h, the collision flags are identical
//! and impact speeds agree to ~1e-14 (the ideal feed regroups the law and runs the paper's RK4 in
//! its closed form, model/vehicle_dynamics.h; the measured feeds sum the reference's terms in its
//! order); single is validated statistically against double. In double on the ideal feed a sample
//! stops early where kernel/horizon_bound.h proves its remaining steps change nothing, and its lane
//! takes the next sample: the outcomes are those of the full horizon.
//!
//! A batch's rows (BatchState) are vehicle-major, [vehicle * padded + lane]: each follower's
//! parameters drawn once per batch (model/vehicle_draw.h) and each sample's outcome; the body moves
//! one block of lanes at a time in its own memory (kernel/block_layout.h).

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <vector>

#include "core/aligned_vector.h"
#include "core/pmf.h"
#include "kernel/block_layout.h"
#include "kernel/horizon_bound.h"
#include "kernel/kernel_config.h"
#include "kernel/sample_outcome.h"
#include "model/scenario.h"
#include "model/vehicle_draw.h"
#include "model/vehicle_dynamics.h"
#include "stats/sample_record.h"
#include "stats/tally.h"

namespace platoon {

//! Rows are padded to a multiple of this many lanes (the widest block: a vector of floats at
//! AVX-512), so that a block may run whole vectors; the padding lanes repeat the last sample.
inline constexpr int kLanePadding = kMaxBlockLanes;

//! A batch's rows; rows 0..N are vehicles, row N + 1 the sentinel behind the last follower.
//! cs, rv and ct of row l describe the pair (l, l - 1): collided, RV at impact, and the step count
//! after which the hit was seen (time = ct h), 0 until then.
struct BatchState {
  int lanes = 0;
  int padded = 0;  //!< lanes rounded up to a multiple of kLanePadding: the row length
  int count = 0;   //!< samples of the current run, in lanes 0..count-1
  std::int64_t sample_steps = 0;  //!< steps the current run simulated, summed over its samples
  int followers = 0;
  //! Each follower's parameters (the leader's and the sentinel's: D0, 1 and the scenario's lag):
  //! D_i; the lag's constants (paper: rk4_gain; exact: decay, v_gain, x_gain), per-lane lags only;
  //! connected and truck (1 or 0).
  AlignedDoubles D, gain0, gain1, gain2, connected, truck;
  AlignedDoubles cs, rv, ct;  //!< the outcomes
  AlignedDoubles score;  //!< rows 1..N: link l's cross-entropy score (KernelConfig::score_from)
  AlignedWords sample_lo, sample_hi;  //!< [lane]: the sample's counter bits 0..31 and 32..39
  bool cancelled = false;  //!< the step loop stopped early on RunControl::cancel
  BlockMemory<double> block;         //!< the body's block in double
  BlockMemory<float> block_single;   //!< and in float (precision single)

  void resize(const KernelConfig& k, int lanes, bool single);
  double* row(AlignedDoubles& m, int vehicle) {
    return m.data() + static_cast<std::size_t>(vehicle) * padded;
  }
  const double* row(const AlignedDoubles& m, int vehicle) const {
    return m.data() + static_cast<std::size_t>(vehicle) * padded;
  }
};

//! One instruction set's entry for some feeds and a value type: runs a batch.
using StepLoop = void (*)(const KernelConfig& cfg, BatchState& state);

//! What BatchKernel::draw_floor draws: the radar noise's Philox words only (as two uniforms), or
//! the whole radar noise (Philox and Box-Muller).
enum class DrawFloor { philox, radar_noise };
//! One instruction set's draw_floor (kernel/block_driver.inc).
using DrawLoop = double (*)(const KernelConfig& cfg, BatchState& state, DrawFloor which);

//! The instruction sets this build has a step loop for, best first, filtered by what the CPU runs.
std::vector<const char*> available_kernel_isas();
//! Makes every later batch use the given ISA ("avx512", "avx2", "sse2"); for tests and benchmarks.
//! Throws std::invalid_argument if the CPU or the build lacks it. An empty name restores the default.
void force_kernel_isa(const char* isa);
//! Makes every later batch run the full horizon (no early exit), for tests and benchmarks; false
//! restores the default (the early exit wherever kernel/horizon_bound.h's proof applies).
void force_full_horizon(bool full);

class BatchKernel {
 public:
  //! Under importance sampling the proposal must be given by hand (tilt or table): a
  //! cross_entropy one is tuned first (kernel/cross_entropy.h; simulate_block does it).
  BatchKernel(const Scenario& s, double D0_mps2, std::uint64_t seed, int lanes);

  //! Simulates samples first .. first + count - 1 (1 <= count <= lanes). Lanes past count repeat
  //! the last sample and are ignored by add_to and outcome. Returns false when stopped by the
  //! cancel flag (the batch is then incomplete and must not be tallied).
  bool run(std::uint64_t first, int count);
  //! The same with every D_l given: follower l of lane j brakes at most at the value of index
  //! decel_index[j N + l - 1] of its class's pmf (the cross-entropy pilot's platoons,
  //! kernel/cross_entropy.h); the other parameters are drawn as run draws them.
  bool run(std::uint64_t first, int count, const int* decel_index);
  //! Adds the last run's samples to a tally (and, when given, one record per sample, in order).
  void add_to(Tally& t, std::vector<SampleRecord>* records = nullptr) const;
  //! Makes later runs watch a cancel flag.
  void set_cancel(const std::atomic<bool>* cancel) { cfg_.cancel = cancel; }
  //! Makes later runs keep the cross-entropy scores of each lane (score()): per link l >= from
  //! (1..N), the largest x_l - x_{l-1} over the steps, over the full horizon (precision double).
  void keep_score(int from);
  //! Link l's score in lane j in the last run (keep_score; -inf for a link before `from`).
  double score(int lane, int l) const { return state_.row(state_.score, l)[lane]; }
  //! Lane j's event score in the last run: the largest of its links' scores.
  double score(int lane) const;
  //! Per-link outcome of lane j of the last run (for the tests against the reference).
  SampleOutcome outcome(int lane) const;
  int lanes() const { return state_.lanes; }
  //! Lane j's likelihood ratio in the last run (1 under crude sampling).
  double weight(int lane) const { return weight_[static_cast<std::size_t>(lane)]; }
  //! Steps the last run simulated, summed over its samples (K count without the early exit).
  std::int64_t sample_steps() const { return state_.sample_steps; }
  //! Whether the law reads measured terms (kernel/kernel_config.h: a feed other than the ideal
  //! one), as the reference's channel computes them.
  bool informed() const { return cfg_.informed(); }
  //! For `platoon bench --informed` only: the radar-noise draws of samples first .. first +
  //! count - 1, every follower and step, with nothing else (no state moves, no outcome): the floor
  //! under any run with noise. Returns the draws' sum.
  double draw_floor(std::uint64_t first, int count, DrawFloor which);

 private:
  //! Each follower's parameters for samples first .. first + count - 1 into the batch's rows,
  //! their weights into weight_.
  //! With decel_index, D_l from it (run's second form).
  void draw_lanes(std::uint64_t first, int count, const int* decel_index = nullptr);

  KernelConfig cfg_;
  HorizonBound horizon_;
  FollowerDraw draw_;
  //! Importance sampling or an event other than any collision: add_to keeps Tally::weighted.
  bool weighted_ = false;
  int event_from_ = 1;          //!< the event: a collision of follower event_from_ or behind it
  std::vector<double> weight_;  //!< [j]: lane j's likelihood ratio (1 under crude sampling)
  std::vector<double> proposal_;  //!< q_lj, N rows (importance only), for the tally
  std::int64_t pilot_samples_ = 0;
  BatchState state_;
  bool single_ = false;
  int count_ = 0;
};

}  // namespace platoon
