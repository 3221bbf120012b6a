#pragma once
//! The folders of one sweep's results, checked before any work starts:
//!
//!   <results>/.cache/blocks/...    the block cache, shared by every sweep (block_store.h)
//!   <results>/<sweep>/owner.json   which sweep file the folder belongs to
//!   <results>/<sweep>/jobs/<id>.json, table.csv, summary.json, ...   (aggregator.h)
//!
//! A sweep folder belongs to the sweep file that first wrote it (by absolute path): another file
//! with the same "name" would overwrite its table, so it is refused unless --force takes it over.
//!
//! The results folder is the user's (it may be a link); below it the tool follows no link
//! (issue 36): every folder it writes in is opened beneath the results folder (io/folder.h), a
//! link planted at <sweep>, <sweep>/jobs, .cache or any folder under it is refused (exit status 2,
//! naming it) before any work, and a link at a file's name is replaced, never written through.

#include <filesystem>
#include <string>

#include "io/atomic_file.h"
#include "io/folder.h"

namespace platoon {

//! How a sweep file is named as a folder's owner: its absolute path with links, "." and ".."
//! resolved, or "(standard input)" for "-".
std::string sweep_owner_name(const std::string& sweep_file);

struct ResultLayout {
  std::filesystem::path results_dir;  //!< e.g. "results"
  std::string sweep;                  //!< the sweep's name

  std::filesystem::path sweep_dir() const { return results_dir / sweep; }
  std::filesystem::path jobs_dir() const { return sweep_dir() / "jobs"; }
  std::filesystem::path cache_dir() const { return results_dir / ".cache"; }
  std::filesystem::path blocks_dir() const { return cache_dir() / "blocks"; }
  std::filesystem::path owner_file() const { return sweep_dir() / "owner.json"; }
  std::filesystem::path job_file(const std::string& id) const {
    return jobs_dir() / (id + ".json");
  }

  //! Checks, creating nothing, that the cache (and, with `sweep_outputs`, the sweep's folders)
  //! can be written: each folder, or its nearest existing ancestor, must be a writable folder.
  //! Throws ValidationError naming the folder.
  void check_writable(bool sweep_outputs) const;

  //! Throws ValidationError when the sweep folder belongs to another sweep file than `owner`
  //! (sweep_owner_name), unless `take_over`. Reads only.
  void check_owner(const std::string& owner, bool take_over) const;

  //! check_writable and (with sweep outputs) check_owner, then creates the folders, records the
  //! owner and removes the temporaries of writers that are gone from them. Nothing is written
  //! when a check fails.
  void prepare(bool sweep_outputs, const std::string& owner = "", bool take_over = false) const;

  //! The folder `dir` (results_dir or below it) opened beneath results_dir, made when `create`
  //! (Folder::beneath: a link below results_dir is refused).
  Folder folder(const std::filesystem::path& dir, bool create = true) const;
  //! Writes `file` (below results_dir) atomically in its folder opened as folder() opens it.
  void write(const std::filesystem::path& file, const std::string& content,
             Durability durability = Durability::flushed) const;
};

}  // namespace platoon
