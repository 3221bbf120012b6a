#pragma once
//! The fast kernel: `lanes` platoons stepped together, structure of arrays, samples along SIMD lanes.
//!
//! State is vehicle-major: the value of vehicle i in lane j is at [i * lanes + j]. Collisions and
//! freezing are masks (0/1 doubles) selected per lane, the controller, integrator and options are
//! template parameters fixed once per batch, and the step loop allocates nothing and calls nothing
//! virtual. The step loop is compiled once per instruction set (batch_kernel_<isa>.cpp) and chosen
//! at run time. Every ISA gives the same bits (-ffp-contract=off). Against kernel/reference.h, the
//! collision flags are identical and impact speeds agree to ~1e-14: the kernel runs the paper's RK4
//! in its closed form (model/vehicle_dynamics.h), the reference the literal k1..k4.

#include <atomic>
#include <cstdint>
#include <vector>

#include "core/aligned_vector.h"
#include "core/pmf.h"
#include "kernel/sample_outcome.h"
#include "model/scenario.h"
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
  const std::atomic<bool>* cancel = nullptr;  //!< seen every kCancelCheckSteps steps

  static KernelConfig make(const Scenario& s, double D0_mps2);
};

//! How often (in steps) the step loop looks at the cancel flag: ~0.1 ms of work for a 10-car row.
inline constexpr std::int64_t kCancelCheckSteps = 1024;

//! The arrays of one batch; rows 0..N are vehicles, row N + 1 a sentinel that never collides.
//! cs, rv and ct of row l describe the pair (l, l - 1): collided, RV at impact, and the step count
//! after which the hit was seen (time = ct h), 0 until then.
struct BatchState {
  int lanes = 0;
  int followers = 0;
  AlignedDoubles x, v, a, D, cs, rv, ct, u;
  bool cancelled = false;  //!< the step loop stopped early on RunControl::cancel

  void resize(int followers, int lanes);
  double* row(AlignedDoubles& m, int vehicle) { return m.data() + static_cast<std::size_t>(vehicle) * lanes; }
  const double* row(const AlignedDoubles& m, int vehicle) const {
    return m.data() + static_cast<std::size_t>(vehicle) * lanes;
  }
};

//! One instruction set's step loop: runs cfg.steps steps on the state.
using StepLoop = void (*)(const KernelConfig& cfg, BatchState& state);

//! The instruction sets this build has a step loop for, best first, filtered by what the CPU runs.
std::vector<const char*> available_kernel_isas();
//! Makes every later batch use the given ISA ("avx512", "avx2", "sse2"); for tests and benchmarks.
//! Throws std::invalid_argument if the CPU or the build lacks it. An empty name restores the default.
void force_kernel_isa(const char* isa);

class BatchKernel {
 public:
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

 private:
  KernelConfig cfg_;
  Pmf pmf_;
  std::uint64_t seed_;
  double v0_mps_, gap0_m_;
  BatchState state_;
  int count_ = 0;
};

}  // namespace platoon
