#pragma once
//! Where blocks live and how they are trusted again: one file per (unit, D0, block),
//!
//!   <results>/.cache/blocks/<unit id>/D0=<D0>/<b>.json
//!
//! with <D0> the shortest text that reads back to the same double ("6.25", "7", "1e-05") and <b>
//! the block index in decimal. The cache is shared by every sweep of a results folder. Blocks are
//! read only from regular files of bounded size (regular_file.h) and trusted only when their
//! checks pass (block_file.h) and they belong to the unit, D0 and index asked for; anything else
//! is reported and treated as missing, so it is computed again and written over.

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "io/folder.h"
#include "sweep/cache/block_file.h"

namespace platoon {

//! The shortest text of a double that reads back to it (fmt's "{}"): the D0 folder's name.
std::string shortest_text(double x);

class BlockStore {
 public:
  //! A store rooted at `root` (normally <results>/.cache/blocks; created when the first block is
  //! stored). No link below `anchor` (root itself when not given) is followed where the store
  //! writes or lists (io/folder.h): one is refused, naming it (issue 36).
  explicit BlockStore(std::filesystem::path root, std::filesystem::path anchor = {})
      : root_(std::move(root)), anchor_(anchor.empty() ? root_ : std::move(anchor)) {}
  //! The store of a results folder: <results_dir>/.cache/blocks, anchored at results_dir.
  static BlockStore of_results(const std::filesystem::path& results_dir);

  const std::filesystem::path& root() const { return root_; }
  const std::filesystem::path& anchor() const { return anchor_; }
  std::filesystem::path point_dir(const std::string& unit_id, double D0_mps2) const;
  std::filesystem::path file(const std::string& unit_id, double D0_mps2, std::int64_t block) const;

  //! The block indices with an entry "<b>.json" in the (unit, D0) folder, ascending (whatever the
  //! entries are: find() judges them). Temporary files of writers that are gone are removed (a
  //! block's or a proposal's only: is_cache_temporary). A link where a folder of the store
  //! belongs throws ValidationError naming it.
  std::vector<std::int64_t> present(const std::string& unit_id, double D0_mps2) const;

  //! Block `block` of the unit at D0, read and checked; nullopt when it is missing (why =
  //! "missing") or cannot be trusted (why says why: not a regular file, too large, damaged,
  //! another unit, D0 or block, or, with `proposal`, drawn from another proposal than that
  //! fingerprint: "" where the experiment tunes none; see expected_proposal).
  std::optional<Block> find(const std::string& unit_id, const nlohmann::json& unit, double D0_mps2,
                            std::int64_t block, std::string* why,
                            const std::optional<std::string>& proposal = std::nullopt) const;

  //! Writes a block atomically (folders created as needed, none through a link). An entry that is
  //! a folder where the block goes is first renamed aside, with a warning, so the write can land
  //! (make_room_for_file).
  void store(const Block& b) const;

  //! Puts the checked block file `source` (of another store: a shard's) in place of this store's
  //! copy, unchanged, atomically: a copy, never a hard link, so that damage to one file cannot
  //! reach the other.
  void import_file(const std::filesystem::path& source, const Block& b) const;

  //! The (unit, D0) folder opened beneath the anchor, made when missing.
  Folder point_folder(const std::string& unit_id, double D0_mps2) const;

 private:
  std::filesystem::path root_, anchor_;
};

//! Makes way for a file `name` in `dir`: an entry there that is a folder (not a link) is renamed
//! aside to "<name>.not-a-<what>-<pid>" with a warning, as a damaged entry is (issue 36: a folder
//! where proposal.json belongs made every rerun fail). Throws std::runtime_error when it cannot.
void make_room_for_file(const Folder& dir, const std::string& name, const std::string& what);

//! The check of a temporary in a (unit, D0) folder (remove_stale_temporaries): it was to become a
//! block ("<b>.json") or proposal.json, and is empty or starts as JSON does.
bool is_cache_temporary(const std::string& target, const std::string& head);

}  // namespace platoon
