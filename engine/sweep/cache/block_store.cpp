#include "sweep/cache/block_store.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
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
  return BlockStore(results_dir / ".cache" / "blocks");
}

fs::path BlockStore::point_dir(const std::string& unit_id, double D0_mps2) const {
  return root_ / unit_id / ("D0=" + shortest_text(D0_mps2));
}

fs::path BlockStore::file(const std::string& unit_id, double D0_mps2, std::int64_t block) const {
  return point_dir(unit_id, D0_mps2) / fmt::format("{}.json", block);
}

std::vector<std::int64_t> BlockStore::present(const std::string& unit_id, double D0_mps2) const {
  std::vector<std::int64_t> out;
  const fs::path dir = point_dir(unit_id, D0_mps2);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return out;
  remove_stale_temporaries(dir);
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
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
                                      double D0_mps2, std::int64_t block, std::string* why) const {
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
  return b;
}

void BlockStore::make_room(const fs::path& target) const {
  std::error_code ec;
  fs::create_directories(target.parent_path(), ec);
  if (ec)
    throw std::runtime_error(fmt::format("{}: cannot create the cache folder: {}",
                                         target.parent_path().string(), ec.message()));
  const fs::file_status st = fs::symlink_status(target, ec);
  if (!ec && fs::is_directory(st)) {
    const fs::path aside = target.string() + fmt::format(".not-a-block-{}", ::getpid());
    fs::rename(target, aside, ec);
    if (ec)
      throw std::runtime_error(
          fmt::format("{} is a folder where a block file belongs, and it "
                      "cannot be moved aside: {}",
                      target.string(), ec.message()));
    sweep_log().warn("{} was a folder where a block file belongs: moved aside to {}",
                     target.string(), aside.string());
  }
}

void BlockStore::store(const Block& b) const {
  const fs::path target = file(b.unit_id, b.D0_mps2, b.index);
  make_room(target);
  // Not flushed: a block lost or damaged by a power cut fails its checksum and is computed again.
  write_file_atomically(target.string(), block_to_text(b), Durability::unflushed);
}

void BlockStore::import_file(const fs::path& source, const Block& b) const {
  const fs::path target = file(b.unit_id, b.D0_mps2, b.index);
  make_room(target);
  publish_file_atomically(source, target);
}

}  // namespace platoon
