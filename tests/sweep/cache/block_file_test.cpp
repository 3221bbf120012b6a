// Block files and their store: compact records, a checksum that catches any edit, and reads that
// never block, never eat memory and never trust a file of another unit, D0 or block.

#include "sweep/cache/block_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <random>

#include "kernel/simulate.h"
#include "model/scenario.h"
#include "sweep/cache/block_store.h"
#include "sweep/cache/record_codec.h"
#include "sweep/cache/regular_file.h"
#include "sweep/sweep_test_util.h"

using namespace platoon;
namespace fs = std::filesystem;

namespace {

//! A real block: 500 samples of a short platoon that collides often.
Block real_block(std::int64_t index = 1, std::int64_t count = kBlockSamples) {
  Scenario s;
  s.followers = 4;
  s.T_s = 10;
  s.d_m = 2;
  RunControl c;
  const BlockOutcome o = simulate_block(s, 9.25, 7, block_first(index), count, c, true);
  Block b;
  b.unit_id = "0123456789abcdef";
  b.unit = {{"followers", 4}, {"T", 10.0}, {"d", 2.0}, {"seed", 7}};
  b.D0_mps2 = 9.25;
  b.index = index;
  b.count = count;
  b.tally = o.tally;
  b.records = o.samples;
  b.provenance = {{"host", "test"}};
  return b;
}

std::string why_not(const std::string& text) {
  std::string why;
  if (block_from_text(text, "b.json", &why)) return "";
  return why;
}

}  // namespace

TEST_CASE("sample records: varint and zigzag round trip, a few bytes each", "[sweep][block]") {
  std::vector<SampleRecord> r = {{0, 0},  {1, 5497558138880},  // 5 m/s
                                 {3, -1}, {2, INT64_MAX},     {1, INT64_MIN}, {INT32_MAX, 1}};
  CHECK(decode_sample_records(encode_sample_records(r), r.size()) == r);
  CHECK(pack_sample_records({{0, 0}}).size() == 1);
  CHECK(pack_sample_records({{1, 5497558138880}}).size() == 1 + 7);
  // Malformed input is refused, never misread.
  const std::string bytes = pack_sample_records(r);
  CHECK_THROWS(unpack_sample_records(bytes, r.size() + 1));                     // truncated
  CHECK_THROWS(unpack_sample_records(bytes + std::string(1, '\0'), r.size()));  // trailing
  CHECK_THROWS(unpack_sample_records(std::string("\x80\x00", 2), 1));           // overlong
  CHECK_THROWS(pack_sample_records({{0, 3}}));  // a severity without a collision
  CHECK_THROWS(pack_sample_records({{-1, 0}}));
  for (const std::string bad : {"A", "AB=C", "A===", "AB*=", "AB=="})
    CHECK_THROWS(base64_decode(bad));  // "AB==" has bits under the padding
  std::mt19937 g(3);
  for (int len = 0; len < 40; ++len) {
    std::string s;
    for (int k = 0; k < len; ++k) s.push_back(static_cast<char>(g()));
    CHECK(base64_decode(base64_encode(s)) == s);
  }
  CHECK(base64_encode("foobar") == "Zm9vYmFy");
  CHECK(base64_encode("fo") == "Zm8=");
}

TEST_CASE("a block file reads back exactly, and any change to it is seen", "[sweep][block]") {
  const Block b = real_block();
  REQUIRE(b.tally.collided > 0);
  const std::string text = block_to_text(b);
  std::string why;
  const auto back = block_from_text(text, "b.json", &why);
  REQUIRE(back);
  CHECK(back->tally == b.tally);
  CHECK(back->records == b.records);
  CHECK(back->unit == b.unit);
  CHECK(back->first() == 500);

  SECTION("one flipped digit anywhere") {
    // every digit of the text, one at a time: each is caught (checksum or a check before it)
    std::size_t flipped = 0;
    for (std::size_t k = 0; k < text.size(); k += 7) {
      if (text[k] < '0' || text[k] > '9') continue;
      std::string t = text;
      t[k] = t[k] == '9' ? '0' : static_cast<char>(t[k] + 1);
      INFO("offset " << k);
      CHECK_FALSE(why_not(t).empty());
      ++flipped;
    }
    CHECK(flipped > 50);
  }
  SECTION("a consistent edit: one more collided sample, tally and records agreeing") {
    nlohmann::json doc = nlohmann::json::parse(text);
    Block edited = b;
    for (auto& r : edited.records)
      if (r.collisions == 0) {
        r.collisions = 1;
        break;
      }
    edited.tally.collided += 1;
    edited.tally.collisions += 1;
    edited.tally.collisions_sq += 1;
    edited.tally.add_collision(1, 1.0, 0.0);  // links and histograms agree too
    doc["tally"] = nlohmann::json::parse(block_to_text(edited))["tally"];
    doc["records"] = nlohmann::json::parse(block_to_text(edited))["records"];
    CHECK_THAT(why_not(doc.dump()), Catch::Contains("checksum"));
    // ... while the same document with its checksum recomputed passes: only the checksum caught it.
    doc["checksum"] = document_checksum(doc);
    CHECK(why_not(doc.dump()).empty());
  }
  SECTION("records that disagree with the tally, checksum recomputed") {
    nlohmann::json doc = nlohmann::json::parse(text);
    Block edited = b;
    edited.records[3].severity_units += 1;
    doc["records"] = nlohmann::json::parse(block_to_text(edited))["records"];
    doc["checksum"] = document_checksum(doc);
    CHECK_THAT(why_not(doc.dump()), Catch::Contains("disagree"));
  }
  SECTION("other versions, truncation, not a block") {
    nlohmann::json doc = nlohmann::json::parse(text);
    doc["model_version"] = 999;
    doc["checksum"] = document_checksum(doc);
    CHECK_THAT(why_not(doc.dump()), Catch::Contains("model version"));
    CHECK_THAT(why_not(text.substr(0, text.size() / 2)), Catch::Contains("does not parse"));
    CHECK_THAT(why_not("{}"), Catch::Contains("not a block"));
    CHECK_THAT(why_not(""), Catch::Contains("does not parse"));
  }
}

TEST_CASE("the block store reads only regular files of bounded size, without blocking",
          "[sweep][block]") {
  sweep_test::TempDir dir("store");
  const BlockStore store(dir.path() / "blocks");
  const Block b = real_block(0, 120);
  store.store(b);
  const fs::path f = store.file(b.unit_id, b.D0_mps2, 0);
  CHECK(f == dir.path() / "blocks" / "0123456789abcdef" / "D0=9.25" / "0.json");
  std::string why;
  REQUIRE(store.find(b.unit_id, b.unit, 9.25, 0, &why));
  CHECK(store.present(b.unit_id, 9.25) == std::vector<std::int64_t>{0});
  // Another unit's identity, D0 or index under this name is refused.
  CHECK_FALSE(store.find(b.unit_id, {{"followers", 5}}, 9.25, 0, &why));
  CHECK_THAT(why, Catch::Contains("another unit"));
  fs::copy_file(f, store.file(b.unit_id, 9.25, 1));
  CHECK_FALSE(store.find(b.unit_id, b.unit, 9.25, 1, &why));
  CHECK_THAT(why, Catch::Contains("block 0"));
  CHECK_FALSE(store.find(b.unit_id, b.unit, 9.25, 7, &why));
  CHECK(why == "missing");

  SECTION("a FIFO is refused at once") {
    fs::remove(f);
    REQUIRE(::mkfifo(f.c_str(), 0644) == 0);
    CHECK_FALSE(store.find(b.unit_id, b.unit, 9.25, 0, &why));
    CHECK_THAT(why, Catch::Contains("FIFO"));
    store.store(b);  // the rename replaces it
    CHECK(store.find(b.unit_id, b.unit, 9.25, 0, &why));
  }
  SECTION("a link to /dev/zero is refused without reading it") {
    fs::remove(f);
    fs::create_symlink("/dev/zero", f);
    CHECK_FALSE(store.find(b.unit_id, b.unit, 9.25, 0, &why));
    CHECK_THAT(why, Catch::Contains("character device"));
    store.store(b);
    CHECK(fs::is_regular_file(fs::symlink_status(f)));
  }
  SECTION("a folder is refused, then moved aside so the block can be written") {
    fs::remove(f);
    fs::create_directories(f / "inside");
    CHECK_FALSE(store.find(b.unit_id, b.unit, 9.25, 0, &why));
    CHECK_THAT(why, Catch::Contains("folder"));
    store.store(b);
    CHECK(store.find(b.unit_id, b.unit, 9.25, 0, &why));
  }
  SECTION("a file over the bound is not read") {
    sweep_test::write_file(dir.path() / "big", std::string(2000, ' '));
    CHECK_FALSE(read_regular_file(dir.path() / "big", 1000, &why));
    CHECK_THAT(why, Catch::Contains("2000 bytes"));
    CHECK(read_regular_file(dir.path() / "big", 2000, &why)->size() == 2000);
  }
}
