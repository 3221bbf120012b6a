#include "sweep/cache/block_store.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <system_error>

#include "io/atomic_file.h"
#include "sweep/cache/regular_file.h"
#include "sweep/sweep_log.h"

namespace platoon {

namespace fs = std::filesystem;

std::string shortest_text(double x) {
  return fmt::format("{}", x);
}

BlockStore BlockStore::of_results(const fs::path& results_dir) {
  return BlockStore(results_dir / ".cache" / "blocks", results_dir);
}

Folder BlockStore::point_folder(const std::string& unit_id, double D0_mps2) const {
  return Folder::beneath(anchor_, point_dir(unit_id, D0_mps2), true);
}

bool is_cache_temporary(const std::string& target, const std::string& head) {
  const bool block =
      target.size() > 5 && target.compare(target.size() - 5, 5, ".json") == 0 &&
      std::all_of(target.begin(), target.end() - 5, [](char c) { return c >= '0' && c <= '9'; });
  if (!block && target != "proposal.json") return false;
  return head.empty() || (head[0] == '{' && looks_like_own_text(target, head));
}

void make_room_for_file(const Folder& dir, const std::string& name, const std::string& what) {
  struct stat st {};
  if (::fstatat(dir.fd(), name.c_str(), &st, AT_SYMLINK_NOFOLLOW) != 0 || !S_ISDIR(st.st_mode))
    return;  // absent, or a file or a link: the rename replaces it
  const std::string aside = fmt::format("{}.not-a-{}-{}", name, what, ::getpid());
  if (::renameat(dir.fd(), name.c_str(), dir.fd(), aside.c_str()) != 0)
    throw std::runtime_error(
        fmt::format("{} is a folder where a {} file belongs, and it cannot "
                    "be moved aside: {}",
                    dir.shown(name), what, std::strerror(errno)));
  sweep_log().warn("{} was a folder where a {} file belongs: moved aside to {}", dir.shown(name),
                   what, dir.shown(aside));
}

fs::path BlockStore::point_dir(const std::string& unit_id, double D0_mps2) const {
  return root_ / unit_id / ("D0=" + shortest_text(D0_mps2));
}

fs::path BlockStore::file(const std::string& unit_id, double D0_mps2, std::int64_t block) const {
  return point_dir(unit_id, D0_mps2) / fmt::format("{}.json", block);
}

std::vector<std::int64_t> BlockStore::present(const std::string& unit_id, double D0_mps2) const {
  std::vector<std::int64_t> out;
  const std::optional<Folder> dir = existing_beneath(anchor_, point_dir(unit_id, D0_mps2));
  if (!dir) return out;
  remove_stale_temporaries(*dir, is_cache_temporary);
  for (const std::string& name : dir->entries()) {
    if (name.size() < 6 || name.size() > 20 || name.compare(name.size() - 5, 5, ".json") != 0)
      continue;
    const std::string digits = name.substr(0, name.size() - 5);
    if (!std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }) ||
        (digits.size() > 1 && digits[0] == '0'))
      continue;
    out.push_back(std::stoll(digits));
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::optional<Block> BlockStore::find(const std::string& unit_id, const nlohmann::json& unit,
                                      double D0_mps2, std::int64_t block, std::string* why,
                                      const std::optional<std::string>& proposal) const {
  const auto fail = [&](std::string reason) -> std::optional<Block> {
    if (why) *why = std::move(reason);
    return std::nullopt;
  };
  const fs::path f = file(unit_id, D0_mps2, block);
  std::string reason;
  const std::optional<std::string> text = read_regular_file(f, kMaxBlockFileBytes, &reason);
  if (!text) return fail(reason);
  std::optional<Block> b = block_from_text(*text, f.string(), &reason);
  if (!b) return fail(reason);
  if (b->unit_id != unit_id || b->unit != unit)
    return fail(fmt::format("belongs to another unit ({})", b->unit_id));
  if (b->D0_mps2 != D0_mps2 || b->index != block)
    return fail(fmt::format("holds block {} at D0 = {}, not block {} at D0 = {}", b->index,
                            b->D0_mps2, block, D0_mps2));
  if (proposal && b->proposal != *proposal)
    return fail(
        fmt::format("was drawn from {}, not from the proposal the cache holds for it ({})",
                    b->proposal.empty() ? "no recorded proposal" : "the proposal " + b->proposal,
                    proposal->empty() ? "none" : *proposal));
  return b;
}

void BlockStore::store(const Block& b) const {
  const Folder dir = point_folder(b.unit_id, b.D0_mps2);
  const std::string name = fmt::format("{}.json", b.index);
  make_room_for_file(dir, name, "block");
  // Not flushed: a block lost or damaged by a power cut fails its checksum and is computed again.
  write_file_atomically(dir, name, block_to_text(b), Durability::unflushed);
}

void BlockStore::import_file(const fs::path& source, const Block& b) const {
  const Folder dir = point_folder(b.unit_id, b.D0_mps2);
  const std::string name = fmt::format("{}.json", b.index);
  make_room_for_file(dir, name, "block");
  publish_file_atomically(source, dir, name);
}

}  // namespace platoon
