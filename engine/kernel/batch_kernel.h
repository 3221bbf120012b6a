#pragma once
//! The fast kernel: `lanes` platoons stepped together, structure of arrays, samples along SIMD
//! lanes.
//!
//! State is vehicle-major: the value of vehicle i in lane j is at [i * stride + j] (stride: the
//! lanes padded to whole vectors). Collisions and freezing are masks selected per lane, the
//! controller, integrator and options are template parameters fixed once per batch, and the step
//! loop allocates nothing and calls nothing virtual. The step loop is compiled once per instruction
//! set (batch_kernel_<isa>.cpp, batch_steps.inc) and chosen at run time. Every ISA gives the same
//! bits (-ffp-contract=off). Against kernel/reference.h, the collision flags are identical and
//! impact speeds agree to ~1e-14: the kernel runs the paper's RK4 in its closed form
//! (model/vehicle_dynamics.h), the reference the literal k1..k4.
//! With Scenario::precision single, a float step loop runs instead (batch_steps_single.inc): the
//! same on every ISA, but not bit-identical to double; it is validated statistically against it.
//! In double, a sample stops early where kernel/horizon_bound.h proves its remaining steps change
//! nothing (r = 1), and its lane takes the next sample: the outcomes are those of the full horizon.
//! When some follower does not know its predecessors' true state or has a lag of its own, the
//! informed path runs instead (informed_steps.inc, kernel/informed_config.h): per-lane lags,
//! connectivity, messages, losses and radar noise, over the full horizon; in double, or with
//! precision single in float (gap form), validated statistically against double.

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <vector>

#include "core/aligned_vector.h"
#include "core/pmf.h"
#include "kernel/horizon_bound.h"
#include "kernel/informed_config.h"
#include "kernel/sample_outcome.h"
#include "model/scenario.h"
#include "model/vehicle_draw.h"
#include "model/vehicle_dynamics.h"
#include "stats/sample_record.h"
#include "stats/tally.h"

namespace platoon {

//! Everything the step loop reads, derived once per batch from the scenario.
struct KernelConfig {
  int followers = 0;
  int r = 0;
  Coordination coordination = Coordination::cacc;
  ModelOptions options;
  std::int64_t steps = 0;
  StepConstants step;
  double ka = 0, kv = 0, kp = 0;
  std::vector<double> spacing_m;  //!< [q] = d q, q = 0..r
  std::vector<double> headway_s;  //!< [q] = q hw
  double D0_mps2 = 0;
  double tau_s = 0;  //!< the scenario's lag (followers may have their own on the informed path)
  const std::atomic<bool>* cancel = nullptr;  //!< seen every kCancelCheckSteps steps
  //! When set, a sample stops as soon as the bound proves its remaining steps change nothing.
  const HorizonBound* horizon = nullptr;
  //! How often (in steps) lanes are offered to it: every 2 s of the paper's h, 6% of the work of
  //! an r = 1 batch (every 1 s: 10%, and certificates only ~0.5 s sooner).
  std::int64_t horizon_check_steps = 200;
  InformedConfig info;                        //!< the informed path's constants (info.on: it runs)

  static KernelConfig make(const Scenario& s, double D0_mps2);
};

//! How often (in steps) the step loop looks at the cancel flag: ~0.1 ms of work for a 10-car row.
inline constexpr std::int64_t kCancelCheckSteps = 1024;

//! Rows are padded to a multiple of this many lanes (a 64-byte vector of floats), so that a step
//! loop may run whole vectors; the padding lanes repeat the last sample.
inline constexpr int kLanePadding = 16;

//! The informed path runs a batch as tiles of this many lanes (double; precision single: float
//! lanes), one tile after another through every step (BatchKernel::run). A tile's rows are
//! exactly this long: a constant of the build, so that its lane loops reach a vehicle's
//! predecessors in a row as fixed offsets from one register (kernel/informed_steps.inc,
//! move_rows) rather than one register per row, which spilled; and short, so that a step's
//! rows stay close to the core (with 256-lane rows each step streamed them from L2). Measured
//! best (docs/BENCHMARKS.md, 2026-12-24): 64 lanes in double and, since the float rows went
//! into a block per vehicle (kernel/informed_config.h, SingleRow), in single as well.
inline constexpr int kInformedTileLanes = 64;
inline constexpr int kInformedSingleTileLanes = 64;
//! The tile where every row is the generic one (followers_stop_at_rest), which keeps its stride
//! in a register anyway: it ran faster in 256-lane tiles (1.07x in double at r = 1, 1.08-1.18x in
//! single) and no slower elsewhere.
inline constexpr int kInformedGenericTileLanes = 256;
//! The informed path's tile in double or in single precision, with followers_stop_at_rest or not.
inline constexpr int informed_tile_lanes(bool single, bool stop_at_rest = false) {
  return stop_at_rest ? kInformedGenericTileLanes
         : single     ? kInformedSingleTileLanes
                      : kInformedTileLanes;
}

//! Floats per vehicle and lane in BatchState::single_block: gap, speed, acceleration, D, CS.
inline constexpr int kSingleFields = 5;

//! The arrays of one batch; rows 0..N are vehicles, row N + 1 a sentinel that never collides.
//! cs, rv and ct of row l describe the pair (l, l - 1): collided, RV at impact, and the step count
//! after which the hit was seen (time = ct h), 0 until then.
struct BatchState {
  int lanes = 0;
  int padded = 0;  //!< lanes rounded up to a multiple of kLanePadding: the lanes a step loop runs
  int stride = 0;  //!< row length: padded, or the informed path's tile (resize)
  int count = 0;   //!< samples of the current run, in lanes 0..count-1
  std::int64_t sample_steps = 0;  //!< steps the current run simulated, summed over its samples
  int followers = 0;
  AlignedDoubles x, v, a, D, cs, rv, ct, u;
  //! The double loop's working lanes (kernel/batch_steps.inc): x, v, a, D, cs, rv, ct of
  //! kLanePadding slots, which take the samples one after another (x, v, a, D above hold each
  //! sample's start; cs, rv, ct its outcome).
  AlignedDoubles slots;
  //! precision single only: the float state of the block of lanes being stepped, kSingleFields
  //! values per vehicle and lane (its layout is kernel/batch_steps_single.inc's; it starts from x,
  //! v, a and D, and writes cs, rv and ct).
  AlignedFloats single_block;
  bool cancelled = false;  //!< the step loop stopped early on RunControl::cancel
  InformedRows info;       //!< the informed path's rows (empty on the fast path)

  //! min_stride: rows at least this long (the informed path's tile, informed_tile_lanes).
  void resize(int followers, int lanes, int min_stride = 0);
  //! Sizes single_block (after resize).
  void resize_single();
  double* row(AlignedDoubles& m, int vehicle) { return m.data() + static_cast<std::size_t>(vehicle) * stride; }
  const double* row(const AlignedDoubles& m, int vehicle) const {
    return m.data() + static_cast<std::size_t>(vehicle) * stride;
  }
};

//! One instruction set's step loop: runs cfg.steps steps on the state.
using StepLoop = void (*)(const KernelConfig& cfg, BatchState& state);

//! What BatchKernel::draw_floor draws: the radar noise's Philox words only (as two uniforms), or
//! the whole radar noise (Philox and Box-Muller).
enum class DrawFloor { philox, radar_noise };
//! One instruction set's draw_floor (kernel/informed_steps.inc).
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
  //! Runs the double-precision step loop, or the single-precision one when s.precision is single
  //! (the fast path's float loop, or on the informed path its float twin).
  BatchKernel(const Scenario& s, double D0_mps2, std::uint64_t seed, int lanes);

  //! Simulates samples first .. first + count - 1 (1 <= count <= lanes). Lanes past count repeat
  //! the last sample and are ignored by add_to and outcome. Returns false when stopped by the
  //! cancel flag (the batch is then incomplete and must not be tallied).
  bool run(std::uint64_t first, int count);
  //! Adds the last run's samples to a tally (and, when given, one record per sample, in order).
  void add_to(Tally& t, std::vector<SampleRecord>* records = nullptr) const;
  //! Makes later runs watch a cancel flag.
  void set_cancel(const std::atomic<bool>* cancel) { cfg_.cancel = cancel; }
  //! Per-link outcome of lane j of the last run (for the tests against the reference).
  SampleOutcome outcome(int lane) const;
  int lanes() const { return state_.lanes; }
  //! Lane j's likelihood ratio in the last run (1 under crude sampling).
  double weight(int lane) const { return weight_[static_cast<std::size_t>(lane)]; }
  //! Steps the last run simulated, summed over its samples (K count without the early exit).
  std::int64_t sample_steps() const { return state_.sample_steps; }
  //! Whether this kernel runs the informed path (kernel/informed_config.h) or the fast path.
  bool informed() const { return cfg_.info.on; }
  //! For `platoon bench --informed` only: the informed step loop's radar-noise draws for samples
  //! first .. first + count - 1, every follower and step, with nothing else (no state moves, no
  //! outcome): the floor under any informed run with noise. Returns the draws' sum.
  double draw_floor(std::uint64_t first, int count, DrawFloor which);

 private:
  //! Simulates samples first .. first + count - 1 in the lanes of st (state_, or on the informed
  //! path tile_), their weights into weight_ from lane lane0.
  bool run_lanes(BatchState& st, std::uint64_t first, int count, int lane0);
  void init_informed(BatchState& st, std::uint64_t first, int count);
  //! The informed path's tiles of lanes 0 .. count - 1: f(first lane, lanes) for each in turn,
  //! while f returns true. Returns whether every tile ran.
  template <class F>
  bool for_each_tile(int count, F&& f) {
    for (int lane0 = 0; lane0 < count; lane0 += tile_.lanes)
      if (!f(lane0, std::min(tile_.lanes, count - lane0))) return false;
    return true;
  }

  KernelConfig cfg_;
  HorizonBound horizon_;
  FollowerDraw draw_;
  //! Importance sampling or an event other than any collision: add_to keeps Tally::weighted.
  bool weighted_ = false;
  int event_from_ = 1;          //!< the event: a collision of follower event_from_ or behind it
  std::vector<double> weight_;  //!< [j]: lane j's likelihood ratio (1 under crude sampling)
  std::vector<double> proposal_;  //!< q_lj, N rows (importance only), for the tally
  std::int64_t pilot_samples_ = 0;
  std::uint64_t seed_;
  double v0_mps_, gap0_m_;
  //! The outcome rows (cs, rv, ct) of the whole batch; on the fast path also the lanes it steps.
  BatchState state_;
  //! The informed path: the lanes of one tile (informed_tile_lanes), whose outcomes run copies
  //! into state_.
  BatchState tile_;
  bool single_ = false;
  int count_ = 0;
};

}  // namespace platoon
