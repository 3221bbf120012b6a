#include "sweep/cache/proposal_store.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <system_error>

#include "core/pmf.h"
#include "core/version.h"
#include "io/atomic_file.h"
#include "io/json_text.h"
#include "sweep/cache/block_file.h"
#include "sweep/cache/block_store.h"
#include "sweep/cache/cache_layout.h"
#include "sweep/cache/regular_file.h"
#include "sweep/plan/job_id.h"
#include "sweep/run/stopwatch.h"
#include "sweep/sweep_log.h"

namespace platoon {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* kProposalFormat = "platoon-proposal";

bool uses_cross_entropy(const Scenario& s) {
  return s.sampling.tunes_proposal();
}

}  // namespace

std::string proposal_fingerprint(const std::vector<double>& table) {
  return "fnv1a64:" + hex64(fnv1a_64(json(table).dump()));
}

std::string expected_proposal(const ProposalStore& store, const std::string& unit_id,
                              const Scenario& s, double D0_mps2) {
  if (!uses_cross_entropy(s)) return "";
  std::string why;
  const std::optional<CrossEntropyResult> r = store.find(
      unit_id, D0_mps2, s.followers, static_cast<int>(Pmf(s.decel).values().size()), &why);
  if (!r) return fmt::format("no usable proposal.json ({})", why);
  return proposal_fingerprint(r->table);
}

std::string proposal_to_text(const std::string& unit_id, double D0_mps2, int followers,
                             int pmf_count, const CrossEntropyResult& r) {
  json doc = {{"format", kProposalFormat},
              {"layout_version", kCacheLayoutVersion},
              {"model_version", kModelVersion},
              {"unit_id", unit_id},
              {"D0", D0_mps2},
              {"followers", followers},
              {"pmf_count", pmf_count},
              {"table", r.table},
              {"levels", r.levels},
              {"pilot_samples", r.pilot_samples},
              {"reached", r.reached}};
  if (!r.shares.empty()) doc["shares"] = r.shares;  // a mixture (sampling.modes = links) only
  doc["checksum"] = document_checksum(doc);
  return doc.dump() + "\n";
}

std::optional<CrossEntropyResult> proposal_from_text(const std::string& text,
                                                     const std::string& unit_id, double D0_mps2,
                                                     int followers, int pmf_count,
                                                     std::string* why) {
  const auto fail = [&](std::string reason) -> std::optional<CrossEntropyResult> {
    if (why) *why = std::move(reason);
    return std::nullopt;
  };
  // The bounded parser of every document (io/json_text.h), as for block files: a deeply nested
  // file is refused before any tree is built (it crashed the sweep with SIGSEGV, issue 36).
  json doc;
  try {
    doc = parse_json_text(text, "proposal.json");
  } catch (const std::exception& e) {
    return fail(fmt::format("does not parse as JSON (truncated or damaged): {}", e.what()));
  }
  if (!doc.is_object()) return fail("not a JSON object (damaged)");
  if (doc.value("format", json()) != kProposalFormat) return fail("not a proposal file (format)");
  if (doc.value("checksum", json()) != document_checksum(doc))
    return fail("its checksum does not match its content (damaged or edited)");
  if (doc.value("layout_version", json()) != kCacheLayoutVersion ||
      doc.value("model_version", json()) != kModelVersion)
    return fail("written by another cache layout or model version");
  if (doc.value("unit_id", json()) != unit_id)
    return fail(fmt::format("belongs to another job ({})", doc.value("unit_id", json()).dump()));
  if (doc.value("D0", json()) != json(D0_mps2))
    return fail(fmt::format("is for D0 = {}, not {}", doc.value("D0", json()).dump(), D0_mps2));
  if (doc.value("followers", json()) != followers || doc.value("pmf_count", json()) != pmf_count)
    return fail(fmt::format("is for {} followers and {} pmf values, not {} and {}",
                            doc.value("followers", json()).dump(),
                            doc.value("pmf_count", json()).dump(), followers, pmf_count));
  const json& table = doc.value("table", json());
  const json& levels = doc.value("levels", json());
  const json& pilot = doc.value("pilot_samples", json());
  const json& reached = doc.value("reached", json());
  const json& shares = doc.value("shares", json::array());
  if (!shares.is_array() || shares.size() == 1)
    return fail("its shares are not a list of at least two numbers");
  for (const json& x : shares)
    if (!x.is_number() || !(x.get<double>() > 0) || !std::isfinite(x.get<double>()))
      return fail("its shares hold a value that is not a positive number");
  const std::size_t parts = std::max<std::size_t>(1, shares.size());
  if (!table.is_array() || table.size() != parts * static_cast<std::size_t>(followers) *
                                               static_cast<std::size_t>(pmf_count))
    return fail(parts == 1 ? fmt::format("its table is not {} x {} numbers", followers, pmf_count)
                           : fmt::format("its table is not {} x {} x {} numbers", parts, followers,
                                         pmf_count));
  if (!levels.is_array() || !pilot.is_number_integer() || pilot.get<std::int64_t>() < 0 ||
      !reached.is_boolean())
    return fail("its levels, pilot_samples or reached are missing or malformed");
  CrossEntropyResult r;
  for (const json& x : table) {
    if (!x.is_number() || !std::isfinite(x.get<double>()) || x.get<double>() < 0)
      return fail("its table holds a value that is not a non-negative number");
    r.table.push_back(x.get<double>());
  }
  for (const json& x : shares) r.shares.push_back(x.get<double>());
  for (std::size_t l = 0; l < parts * static_cast<std::size_t>(followers); ++l) {
    double row = 0;
    for (int j = 0; j < pmf_count; ++j)
      row += r.table[l * static_cast<std::size_t>(pmf_count) + static_cast<std::size_t>(j)];
    if (!(row > 0))
      return fail(fmt::format("its row for follower {} sums to 0",
                              l % static_cast<std::size_t>(followers) + 1));
  }
  for (const json& x : levels) {
    if (!x.is_number()) return fail("its levels hold a value that is not a number");
    r.levels.push_back(x.get<double>());
  }
  r.pilot_samples = pilot.get<std::int64_t>();
  r.reached = reached.get<bool>();
  return r;
}

ProposalStore ProposalStore::of_results(const fs::path& results_dir) {
  return ProposalStore(BlockStore::of_results(results_dir).root(), results_dir);
}

fs::path ProposalStore::file(const std::string& unit_id, double D0_mps2) const {
  return BlockStore(root_).point_dir(unit_id, D0_mps2) / "proposal.json";
}

void ProposalStore::store(const std::string& unit_id, double D0_mps2, int followers, int pmf_count,
                          const CrossEntropyResult& r) const {
  // Beside the blocks, in their folder opened beneath the anchor (no link followed); a folder
  // where the file belongs is moved aside as one where a block belongs is.
  const Folder dir = BlockStore(root_, anchor_).point_folder(unit_id, D0_mps2);
  make_room_for_file(dir, "proposal.json", "proposal");
  write_file_atomically(dir, "proposal.json",
                        proposal_to_text(unit_id, D0_mps2, followers, pmf_count, r),
                        Durability::unflushed);
}

std::optional<CrossEntropyResult> ProposalStore::find(const std::string& unit_id, double D0_mps2,
                                                      int followers, int pmf_count,
                                                      std::string* why) const {
  const fs::path f = file(unit_id, D0_mps2);
  std::string reason;
  const std::optional<std::string> text = read_regular_file(f, kMaxProposalFileBytes, &reason);
  if (!text) {
    if (why) *why = reason;
    return std::nullopt;
  }
  return proposal_from_text(*text, unit_id, D0_mps2, followers, pmf_count, why);
}

Scenario ProposalStore::tuned(const std::string& unit_id, const Scenario& s, double D0_mps2,
                              std::uint64_t seed, int threads, const std::atomic<bool>* cancel) {
  if (!uses_cross_entropy(s)) return s;
  std::shared_ptr<Entry> entry;
  {
    std::lock_guard<std::mutex> lock(state_->mutex);
    auto& slot = state_->entries[{unit_id, D0_mps2}];
    if (!slot) slot = std::make_shared<Entry>();
    entry = slot;
  }
  // One thread reads or tunes; the others asking for the same (unit, D0) wait for it.
  std::call_once(entry->once, [&] {
    const int followers = s.followers;
    const int count = static_cast<int>(Pmf(s.decel).values().size());
    std::string why;
    std::optional<CrossEntropyResult> r;
    {
      std::lock_guard<std::mutex> lock(state_->mutex);
      r = entry->given;  // rank 0's, adopted
    }
    if (!r) r = find(unit_id, D0_mps2, followers, count, &why);
    if (!r) {
      if (why != "missing")
        sweep_log().warn("{} cannot be used ({}): the proposal is tuned again and written over it",
                         file(unit_id, D0_mps2).string(), why);
      const auto t0 = std::chrono::steady_clock::now();
      r = tune_cross_entropy(s, D0_mps2, seed, threads, cancel);
      // A pilot can take minutes (15 rounds of 4000 reference platoons), so each one says so.
      sweep_log().info("job {} D0 = {}: proposal tuned, {} pilot round(s), {} platoons in {:.1f} s{}",
                       unit_id, D0_mps2, r->levels.size(), r->pilot_samples, seconds_since(t0),
                       r->reached ? "" : " (no round reached the event)");
      for (const std::string& w : r->warnings)
        sweep_log().warn("job {} D0 = {}: {}", unit_id, D0_mps2, w);
      {
        std::lock_guard<std::mutex> lock(state_->mutex);
        ++state_->tunings;
      }
      store(unit_id, D0_mps2, followers, count, *r);
    }
    entry->scenario = with_tuned_table(s, *r);
    entry->result = *r;
  });
  return entry->scenario;
}

void ProposalStore::adopt(const std::string& unit_id, double D0_mps2, CrossEntropyResult r) {
  std::lock_guard<std::mutex> lock(state_->mutex);
  auto& slot = state_->entries[{unit_id, D0_mps2}];
  if (!slot) slot = std::make_shared<Entry>();
  slot->given = std::move(r);
}

std::optional<CrossEntropyResult> ProposalStore::result(const std::string& unit_id,
                                                        double D0_mps2) const {
  std::shared_ptr<Entry> entry;
  {
    std::lock_guard<std::mutex> lock(state_->mutex);
    const auto it = state_->entries.find({unit_id, D0_mps2});
    if (it == state_->entries.end()) return std::nullopt;
    entry = it->second;
  }
  return entry->result;
}

std::int64_t ProposalStore::tunings() const {
  std::lock_guard<std::mutex> lock(state_->mutex);
  return state_->tunings;
}

bool import_proposal(const ProposalStore& into, const std::vector<ProposalStore>& shards,
                     const std::string& unit_id, const Scenario& s, double D0_mps2) {
  if (!uses_cross_entropy(s)) return false;
  const int followers = s.followers;
  const int count = static_cast<int>(Pmf(s.decel).values().size());
  std::string why;
  std::optional<CrossEntropyResult> kept = into.find(unit_id, D0_mps2, followers, count, &why);
  fs::path kept_file = into.file(unit_id, D0_mps2);
  bool copied = false;
  for (const ProposalStore& shard : shards) {
    const fs::path f = shard.file(unit_id, D0_mps2);
    std::error_code ec;
    if (!fs::exists(f, ec) || (fs::exists(kept_file, ec) && fs::equivalent(f, kept_file, ec)))
      continue;
    std::optional<CrossEntropyResult> other = shard.find(unit_id, D0_mps2, followers, count, &why);
    if (!other) {
      sweep_log().warn("{} {}: ignored", f.string(), why);
      continue;
    }
    if (kept) {
      if (kept->table != other->table)
        throw std::runtime_error(fmt::format(
            "{} and {} hold different proposals for job {} at D0 = {}: the same tuning done "
            "twice must agree",
            kept_file.string(), f.string(), unit_id, D0_mps2));
      continue;
    }
    into.store(unit_id, D0_mps2, followers, count, *other);
    kept = std::move(other);
    kept_file = f;
    copied = true;
  }
  return copied;
}

}  // namespace platoon
