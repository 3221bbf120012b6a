#pragma once
//! Runs the Monte Carlo: samples split in fixed chunks, chunks spread over threads, tallies merged.

#include <atomic>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/scenario.h"
#include "stats/sample_record.h"
#include "stats/tally.h"

namespace platoon {

//! How to run (never what is computed: results do not depend on any of these).
struct RunControl {
  int threads = 0;                    //!< 0 = all cores
  int lanes = 256;                    //!< samples per batch, run through the SIMD lanes
  std::int64_t chunk_samples = 1024;  //!< samples per task handed to a thread
  //! Threads for a cross-entropy pilot that a block must tune before it runs (the same proposal
  //! on any number: kernel/cross_entropy.h). A block on one thread of a pool whose other threads
  //! wait for that proposal (an MPI rank's first blocks) lends them to the pilot this way.
  int pilot_threads = 1;
  const std::atomic<bool>* cancel = nullptr;  //!< set it to stop; simulate then throws Cancelled
  //! Called from worker threads (serialised by simulate) with the samples just finished.
  std::function<void(std::int64_t)> on_samples_done;
  //! Called with each warning of a cross-entropy pilot tuned for the run (kernel/cross_entropy.h),
  //! from the calling thread.
  std::function<void(const std::string&)> on_warning;
};

//! Thrown by simulate when RunControl::cancel was set before it finished.
struct Cancelled : std::runtime_error {
  Cancelled() : std::runtime_error("cancelled") {}
};

//! What a range of samples at one D0 ends with: the tally and, in sample order, one record per
//! sample.
struct BlockOutcome {
  Tally tally;
  std::vector<SampleRecord> samples;  //!< empty unless asked for
};

//! Samples [first, first + count) at one leader deceleration on the calling thread (the caller
//! spreads blocks over threads), `control.lanes` at a time; with keep_samples, one record per
//! sample. Throws Cancelled when control.cancel is set, even in the middle of a long sample.
BlockOutcome simulate_block(const Scenario& s, double D0_mps2, std::uint64_t seed,
                            std::int64_t first, std::int64_t count, const RunControl& control,
                            bool keep_samples);

//! Tally of samples [first, first + count) at one leader deceleration.
Tally simulate(const Scenario& s, double D0_mps2, std::uint64_t seed, std::int64_t first,
               std::int64_t count, const RunControl& control = {});

//! Tallies of all D0 values of an experiment (samples 0..n-1 each), in the experiment's D0 order.
//! D0 values and chunks form one pool of tasks, so all threads stay busy.
std::vector<Tally> simulate(const Experiment& e, const RunControl& control = {});

//! Tallies of samples [first, first + count) of every D0 value: the unit of work of a shard or
//! rank.
std::vector<Tally> simulate_range(const Experiment& e, std::int64_t first, std::int64_t count,
                                  const RunControl& control = {});

//! The instruction set the kernel dispatches to on this CPU: "avx512", "avx2" or "sse2".
const char* kernel_isa();

}  // namespace platoon
