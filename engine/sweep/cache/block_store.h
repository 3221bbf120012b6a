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

#include "sweep/cache/block_file.h"

namespace platoon {

//! The shortest text of a double that reads back to it (fmt's "{}"): the D0 folder's name.
std::string shortest_text(double x);

class BlockStore {
 public:
  //! A store rooted at `root` (normally <results>/.cache/blocks; created when the first block is
  //! stored).
  explicit BlockStore(std::filesystem::path root) : root_(std::move(root)) {}
  //! The store of a results folder: <results_dir>/.cache/blocks.
  static BlockStore of_results(const std::filesystem::path& results_dir);

  const std::filesystem::path& root() const { return root_; }
  std::filesystem::path point_dir(const std::string& unit_id, double D0_mps2) const;
  std::filesystem::path file(const std::string& unit_id, double D0_mps2, std::int64_t block) const;

  //! The block indices with an entry "<b>.json" in the (unit, D0) folder, ascending (whatever the
  //! entries are: find() judges them). Temporary files of writers that are gone are removed.
  std::vector<std::int64_t> present(const std::string& unit_id, double D0_mps2) const;

  //! Block `block` of the unit at D0, read and checked; nullopt when it is missing (why =
  //! "missing") or cannot be trusted (why says why: not a regular file, too large, damaged,
  //! another unit, D0 or block).
  std::optional<Block> find(const std::string& unit_id, const nlohmann::json& unit, double D0_mps2,
                            std::int64_t block, std::string* why) const;

  //! Writes a block atomically (folders created as needed). An entry that is no file (a folder,
  //! say) where the block goes is first renamed aside, with a warning, so the write can land.
  void store(const Block& b) const;

  //! Puts the checked block file `source` (of another store: a shard's) in place of this store's
  //! copy, unchanged, atomically: a copy, never a hard link, so that damage to one file cannot
  //! reach the other.
  void import_file(const std::filesystem::path& source, const Block& b) const;

 private:
  void make_room(const std::filesystem::path& target) const;
  std::filesystem::path root_;
};

}  // namespace platoon
