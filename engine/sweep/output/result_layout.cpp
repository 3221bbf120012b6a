#include "sweep/output/result_layout.h"

#include <fmt/format.h>

#include <nlohmann/json.hpp>
#include <system_error>

#include "io/atomic_file.h"
#include "io/json_text.h"
#include "model/validation_error.h"
#include "sweep/cache/regular_file.h"

namespace platoon {

namespace fs = std::filesystem;

namespace {

constexpr std::size_t kMaxOwnerFileBytes = 1 << 16;

}  // namespace

std::string sweep_owner_name(const std::string& sweep_file) {
  if (sweep_file == "-") return "(standard input)";
  std::error_code ec;
  const fs::path p = fs::weakly_canonical(fs::absolute(sweep_file, ec), ec);
  return ec ? fs::absolute(sweep_file).lexically_normal().string() : p.string();
}

namespace {

//! The part of `dir` below `anchor` that exists must be folders, none of them a link (issue 36):
//! ValidationError naming the first that is not. Nothing is created.
void check_no_links_below(const fs::path& anchor, const fs::path& dir) {
  try {
    existing_beneath(anchor, dir);  // throws on a link or a file in the way; a missing part is fine
  } catch (const ValidationError&) {
    throw;
  } catch (const std::runtime_error& e) {  // the results folder itself (a name too long, say)
    throw ValidationError(fmt::format("cannot use the results folder: {}", e.what()));
  }
}

}  // namespace

void ResultLayout::check_writable(bool sweep_outputs) const {
  check_no_links_below(results_dir, blocks_dir());
  ensure_directory_can_be_made(blocks_dir());
  if (sweep_outputs) {
    check_no_links_below(results_dir, jobs_dir());
    ensure_directory_can_be_made(jobs_dir());
  }
}

Folder ResultLayout::folder(const fs::path& dir, bool create) const {
  return Folder::beneath(results_dir, dir, create);
}

void ResultLayout::write(const fs::path& file, const std::string& content,
                         Durability durability) const {
  write_file_atomically(folder(file.parent_path()), file.filename().string(), content, durability);
}

void ResultLayout::check_owner(const std::string& owner, bool take_over) const {
  std::string why;
  const auto text = read_regular_file(owner_file(), kMaxOwnerFileBytes, &why);
  if (!text) {
    if (why == "missing") return;
    if (take_over) return;
    throw ValidationError(
        fmt::format("{} {}: cannot tell which sweep file the folder belongs "
                    "to; remove it or pass --force",
                    owner_file().string(), why));
  }
  std::string recorded;
  try {
    const nlohmann::json j = parse_json_text(*text, owner_file().string());
    recorded = j.at("sweep_file").get<std::string>();
  } catch (const std::exception& e) {
    if (take_over) return;
    throw ValidationError(fmt::format("{} cannot be read ({}); remove it or pass --force",
                                      owner_file().string(), e.what()));
  }
  if (recorded == owner || take_over) return;
  throw ValidationError(fmt::format(
      "{} belongs to the sweep file {}, and {} has the same name \"{}\": its table would "
      "overwrite the other's. Give one of them another \"name\" (or pass --force to take the "
      "folder over)",
      sweep_dir().string(), recorded, owner, sweep));
}

void ResultLayout::prepare(bool sweep_outputs, const std::string& owner, bool take_over) const {
  check_writable(sweep_outputs);
  if (sweep_outputs && !owner.empty()) check_owner(owner, take_over);
  std::vector<fs::path> dirs = {blocks_dir()};
  if (sweep_outputs) dirs.push_back(jobs_dir());
  for (const fs::path& dir : dirs) {
    try {
      folder(dir, true);
    } catch (const std::runtime_error& e) {
      throw ValidationError(fmt::format("cannot create the results folder: {}", e.what()));
    }
    ensure_writable_directory(dir.string());
  }
  // What killed writers left where this run writes (the cache's own folders are cleaned as the
  // work list lists them): text files of this tool only.
  std::vector<fs::path> cleaned = {blocks_dir()};
  if (sweep_outputs) cleaned.insert(cleaned.end(), {sweep_dir(), jobs_dir()});
  for (const fs::path& dir : cleaned)
    remove_stale_temporaries(folder(dir, false), looks_like_own_text);
  if (sweep_outputs && !owner.empty()) {
    const nlohmann::json j = {{"sweep_file", owner}, {"name", sweep}};
    write(owner_file(), j.dump(1) + "\n");
  }
}

}  // namespace platoon
