#include "sweep/cache/block_file.h"

#include <fmt/format.h>

#include "core/exact_sum.h"
#include "core/version.h"
#include "io/json_text.h"
#include "io/tally_json.h"
#include "sweep/cache/record_codec.h"
#include "sweep/plan/job_id.h"

namespace platoon {

namespace {

constexpr const char* kFormat = "platoon-block";
constexpr const char* kEncoding = "varint-zigzag-base64";

//! Compact text; invalid UTF-8 (a strange host name in the provenance) replaced, never thrown on.
std::string compact(const nlohmann::json& j) {
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

//! The records must say what the tally says: samples, colliding samples, collisions, their
//! squares and the exact severity sum (the same 2^-40 units the tally added).
std::string records_disagree(const std::vector<SampleRecord>& records, const Tally& t) {
  std::int64_t collided = 0, collisions = 0, squares = 0;
  ExactSum severity;
  for (const SampleRecord& r : records) {
    collided += r.collided();
    collisions += r.collisions;
    squares += static_cast<std::int64_t>(r.collisions) * r.collisions;
    severity.add_fixed(r.severity_units);
  }
  if (static_cast<std::int64_t>(records.size()) != t.samples)
    return fmt::format("{} records for {} samples", records.size(), t.samples);
  if (collided != t.collided)
    return fmt::format("{} colliding records, the tally {}", collided, t.collided);
  if (collisions != t.collisions)
    return fmt::format("records count {} collisions, the tally {}", collisions, t.collisions);
  if (squares != t.collisions_sq)
    return "the records' squared collision counts differ from the tally's";
  if (!(severity == t.severity)) return "the records' severities do not sum to the tally's";
  return "";
}

}  // namespace

std::string document_checksum(const nlohmann::json& doc) {
  if (doc.is_object() && doc.contains("checksum")) {
    nlohmann::json rest = doc;
    rest.erase("checksum");
    return "fnv1a64:" + hex64(fnv1a_64(compact(rest)));
  }
  return "fnv1a64:" + hex64(fnv1a_64(compact(doc)));
}

std::string block_to_text(const Block& b) {
  nlohmann::json doc = {
      {"format", kFormat},
      {"layout_version", kCacheLayoutVersion},
      {"schema_version", kSchemaVersion},
      {"model_version", kModelVersion},
      {"unit_id", b.unit_id},
      {"unit", b.unit},
      {"D0", b.D0_mps2},
      {"block", b.index},
      {"first", b.first()},
      {"count", b.count},
      {"tally", tally_to_json(b.tally)},
      {"records", {{"encoding", kEncoding}, {"data", encode_sample_records(b.records)}}},
      {"provenance", b.provenance}};
  if (!b.proposal.empty()) doc["proposal"] = b.proposal;  // every other block's text unchanged
  doc["checksum"] = document_checksum(doc);
  return compact(doc) + "\n";
}

std::optional<Block> block_from_text(const std::string& text, const std::string& where,
                                     std::string* why) {
  const auto fail = [&](std::string reason) -> std::optional<Block> {
    if (why) *why = std::move(reason);
    return std::nullopt;
  };
  nlohmann::json doc;
  try {
    doc = parse_json_text(text, where);
  } catch (const std::exception& e) {
    return fail(fmt::format("does not parse as JSON (truncated or damaged): {}", e.what()));
  }
  if (!doc.is_object() || doc.value("format", "") != kFormat) return fail("is not a block file");
  const auto int_of = [&](const char* key) -> std::optional<std::int64_t> {
    const auto it = doc.find(key);
    if (it == doc.end() || !it->is_number_integer()) return std::nullopt;
    return it->get<std::int64_t>();
  };
  if (int_of("layout_version") != kCacheLayoutVersion)
    return fail(
        fmt::format("has another cache layout version (this tool writes {})", kCacheLayoutVersion));
  if (int_of("schema_version") != kSchemaVersion)
    return fail(fmt::format("has another schema version (this tool writes {})", kSchemaVersion));
  if (int_of("model_version") != kModelVersion)
    return fail(fmt::format("was made by another model version (this tool is {})", kModelVersion));
  const auto sum = doc.find("checksum");
  if (sum == doc.end() || !sum->is_string()) return fail("has no checksum");
  if (sum->get<std::string>() != document_checksum(doc))
    return fail("fails its checksum (damaged or edited)");

  Block b;
  const auto id = doc.find("unit_id");
  const auto unit = doc.find("unit");
  const auto D0 = doc.find("D0");
  const auto index = int_of("block"), first = int_of("first"), count = int_of("count");
  if (id == doc.end() || !id->is_string() || unit == doc.end() || !unit->is_object() ||
      D0 == doc.end() || !D0->is_number() || !index || !first || !count)
    return fail("lacks unit_id, unit, D0, block, first or count");
  b.unit_id = id->get<std::string>();
  b.unit = *unit;
  b.D0_mps2 = D0->get<double>();
  b.index = *index;
  b.count = *count;
  if (b.index < 0 || b.index > (std::int64_t{1} << 40) / kBlockSamples || *first != b.first())
    return fail(fmt::format("has block = {} and first = {}, which do not match", b.index, *first));
  if (b.count < 1 || b.count > kBlockSamples)
    return fail(fmt::format("has count = {}: expected 1..{}", b.count, kBlockSamples));
  try {
    b.tally = tally_from_json(doc.at("tally"), where);
  } catch (const std::exception& e) {
    return fail(fmt::format("holds a bad tally: {}", e.what()));
  }
  if (b.tally.samples != b.count)
    return fail(fmt::format("has a tally of {} samples for count = {}", b.tally.samples, b.count));
  const auto rec = doc.find("records");
  if (rec == doc.end() || !rec->is_object() || rec->value("encoding", "") != kEncoding ||
      !rec->contains("data") || !rec->at("data").is_string())
    return fail(fmt::format("lacks records encoded as {}", kEncoding));
  try {
    b.records = decode_sample_records(rec->at("data").get<std::string>(),
                                      static_cast<std::size_t>(b.count));
  } catch (const std::exception& e) {
    return fail(fmt::format("holds bad records: {}", e.what()));
  }
  if (const std::string d = records_disagree(b.records, b.tally); !d.empty())
    return fail("holds records that disagree with its tally: " + d);
  if (const auto p = doc.find("provenance"); p != doc.end()) b.provenance = *p;
  if (const auto p = doc.find("proposal"); p != doc.end()) {
    if (!p->is_string() || p->get<std::string>().empty())
      return fail("has a proposal that is not a fingerprint");
    b.proposal = p->get<std::string>();
  }
  return b;
}

}  // namespace platoon
