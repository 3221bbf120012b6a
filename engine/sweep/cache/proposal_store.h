#pragma once
//! The tuned importance-sampling proposal kept with its job in the block cache (issue 19), so that
//! later blocks, resumed and extended runs, MPI workers and shard merges use the proposal the
//! first tuning found instead of running the cross-entropy pilot again:
//!
//!   <results>/.cache/blocks/<unit id>/D0=<D0>/proposal.json
//!
//! beside the unit's blocks at that D0 (block_store.h). One line of compact JSON (keys sorted):
//!   {"format": "platoon-proposal", "layout_version", "model_version", "unit_id", "D0",
//!    "followers", "pmf_count", "table" (g: `followers` rows of `pmf_count`, row-major),
//!    "levels" (each pilot round's level), "pilot_samples", "reached", and for a mixture
//!    (sampling.modes = links) "shares" (its K >= 2 components' shares; "table" then holds K
//!    components of `followers` rows each),
//!    "checksum": "fnv1a64:<16 hex digits>" (block_file.h's document_checksum)}
//! written atomically once, by whichever thread or process tunes first (every one would tune the
//! same proposal: kernel/cross_entropy.h). A file that is not a regular file, is damaged (its
//! checksum fails), has another format or version, or does not match the job (unit id, D0,
//! followers, pmf count, a table of followers x pmf count non-negative numbers with positive rows)
//! is reported with a warning and not used: the proposal is tuned again and written over it, so a
//! result never depends on a bad file.

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "kernel/cross_entropy.h"
#include "model/scenario.h"

namespace platoon {

//! The fingerprint of a proposal table g: "fnv1a64:<16 hex digits>" of its compact JSON. What a
//! block of a tuned job records (block_file.h's "proposal"): the weights of its samples depend
//! on g alone, so blocks are merged only with blocks of the same g (issue 36).
std::string proposal_fingerprint(const std::vector<double>& table);

//! What a block of `s` at D0 must record as its proposal to be trusted (BlockStore::find's
//! `proposal`): "" where the scenario tunes no proposal; else the fingerprint of the proposal
//! `store` holds for (unit, D0), or, when it holds none usable, "no usable proposal.json (why)",
//! which no block records: blocks drawn from a proposal that is gone are computed again.
std::string expected_proposal(const class ProposalStore& store, const std::string& unit_id,
                              const Scenario& s, double D0_mps2);

//! Most bytes a proposal file may have: 100000 followers x 100 values of text is far less.
inline constexpr std::size_t kMaxProposalFileBytes = std::size_t{64} << 20;

//! The proposal file's text (one line, ending in a newline), checksum included.
std::string proposal_to_text(const std::string& unit_id, double D0_mps2, int followers,
                             int pmf_count, const CrossEntropyResult& r);

//! Reads a proposal file's text back; nullopt, with the reason in `why`, unless it passes every
//! check above for this unit, D0, followers and pmf count.
std::optional<CrossEntropyResult> proposal_from_text(const std::string& text,
                                                     const std::string& unit_id, double D0_mps2,
                                                     int followers, int pmf_count,
                                                     std::string* why);

//! The proposals of one results folder's cache, each read or tuned at most once per store (one
//! store per process and run). Thread-safe: threads asking for one (unit, D0) at once wait for
//! the one that reads or tunes it.
class ProposalStore {
 public:
  //! A store rooted at `root` (the block store's root: <results>/.cache/blocks); no link below
  //! `anchor` (root when not given) is followed where it writes (io/folder.h).
  explicit ProposalStore(std::filesystem::path root, std::filesystem::path anchor = {})
      : root_(std::move(root)), anchor_(anchor.empty() ? root_ : std::move(anchor)) {}
  //! The store of a results folder: <results_dir>/.cache/blocks, anchored at results_dir.
  static ProposalStore of_results(const std::filesystem::path& results_dir);

  //! <root>/<unit id>/D0=<D0>/proposal.json.
  std::filesystem::path file(const std::string& unit_id, double D0_mps2) const;

  //! The scenario with its cross_entropy proposal replaced by the stored one (tuned_scenario's
  //! result), reading the file or, where there is none or it cannot be used (a warning says
  //! why), tuning it (its pilot on `threads` threads: tune_cross_entropy) and writing the file;
  //! any other scenario unchanged.
  Scenario tuned(const std::string& unit_id, const Scenario& s, double D0_mps2, std::uint64_t seed,
                 int threads = 1, const std::atomic<bool>* cancel = nullptr);

  //! Writes a tuned proposal atomically (folders created as needed).
  void store(const std::string& unit_id, double D0_mps2, int followers, int pmf_count,
             const CrossEntropyResult& r) const;

  //! The stored proposal of (unit, D0) when its file passes every check; nullopt (the reason in
  //! `why`, "missing" for no file) otherwise.
  std::optional<CrossEntropyResult> find(const std::string& unit_id, double D0_mps2, int followers,
                                         int pmf_count, std::string* why) const;

  //! Pilots this store ran (tunings, not files read): 0 when every proposal came from the cache.
  std::int64_t tunings() const;

  //! A proposal tuned elsewhere (MPI rank 0, which sends it to every rank: one tuning per
  //! (job, D0) whatever the number of ranks), used by tuned() as if read from the cache, not
  //! written. Ignored once (unit, D0) was read or tuned here.
  void adopt(const std::string& unit_id, double D0_mps2, CrossEntropyResult r);

  //! The proposal tuned() read, tuned or adopted for (unit, D0); nullopt before.
  std::optional<CrossEntropyResult> result(const std::string& unit_id, double D0_mps2) const;

 private:
  struct Entry {
    std::once_flag once;
    Scenario scenario;
    std::optional<CrossEntropyResult> given;   //!< adopt()ed, under State::mutex
    std::optional<CrossEntropyResult> result;  //!< set once, inside `once`
  };
  struct State {  //!< behind a pointer, so that a store can be moved
    std::mutex mutex;
    std::map<std::pair<std::string, double>, std::shared_ptr<Entry>> entries;
    std::int64_t tunings = 0;
  };
  std::filesystem::path root_, anchor_;
  std::unique_ptr<State> state_ = std::make_unique<State>();
};

//! A shard merge's step for one (unit, D0) of a cross_entropy job (any other scenario: nothing):
//! copies the stored proposal of the first shard store whose file passes its checks into `into`
//! where `into` holds none that does (a shard's bad file is reported and ignored). Two usable
//! proposals that differ are an error naming both files: the same tuning done twice must agree.
//! Returns whether one was copied.
bool import_proposal(const ProposalStore& into, const std::vector<ProposalStore>& shards,
                     const std::string& unit_id, const Scenario& s, double D0_mps2);

}  // namespace platoon
