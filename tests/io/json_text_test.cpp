// The bounds every JSON input goes through (io/json_text.h): depth, size, NUL bytes, UTF-8,
// duplicate keys, and read_text_file's refusal of anything but a regular file.

#include "io/json_text.h"

#include <sys/stat.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "io/json_fields.h"
#include "support/hostile_json.h"
#include "support/temp_dir.h"

using namespace platoon;
namespace fs = std::filesystem;

namespace {

std::string parse_error(const std::string& text, const JsonLimits& limits = {}) {
  try {
    parse_json_text(text, "doc.json", limits);
  } catch (const ValidationError& e) {
    return e.what();
  }
  return "";
}

std::string read_error(const std::string& path, std::size_t max_bytes = kMaxInputBytes) {
  try {
    read_text_file(path, max_bytes);
  } catch (const ValidationError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("json limits: nesting is bounded before any tree is built", "[io][json]") {
  CHECK(parse_error(test::deep_array_json(64)) == "");
  CHECK_THAT(parse_error(test::deep_array_json(65)),
             Catch::Contains("doc.json:1:65") && Catch::Contains("deeper than 64"));
  // Far beyond the stack's reach: refused, not crashed.
  CHECK_THAT(parse_error(test::deep_array_json(100000)), Catch::Contains("deeper than 64"));
  CHECK_THAT(parse_error(test::deep_object_json(100000)), Catch::Contains("deeper than 64"));
  // Brackets inside strings do not count.
  CHECK(parse_error("{\"a\": \"" + std::string(1000, '[') + "\"}") == "");
  CHECK_THAT(parse_error(test::deep_array_json(5), {kMaxInputBytes, 4}),
             Catch::Contains("deeper than 4"));
}

TEST_CASE("json limits: a key twice in one object is an error naming it and its line",
          "[io][json]") {
  CHECK_THAT(parse_error(test::duplicate_key_json("r")),
             Catch::Contains("doc.json:3:3") && Catch::Contains("duplicate key \"r\"") &&
                 Catch::Contains("first at line 2"));
  CHECK_THAT(parse_error(R"({"pmf": {"sigma": 1, "sigma": 2}})"),
             Catch::Contains("duplicate key \"sigma\""));
  // The same key spelled with an escape is the same key.
  CHECK_THAT(parse_error(R"({"a": 1, "\u0061": 2})"), Catch::Contains("duplicate key \"a\""));
  // The same key in two objects, or as a value, is fine.
  CHECK(parse_error(R"([{"a": 1}, {"a": 2}])") == "");
  CHECK(parse_error(R"({"a": {"a": "a"}, "b": ["a", "a"]})") == "");
  CHECK(parse_error(R"({"a": 1, "b": {"c": 1}, "c": 2})") == "");
}

TEST_CASE("json limits: NUL bytes, invalid UTF-8 and oversize text are refused", "[io][json]") {
  CHECK_THAT(parse_error(test::nul_byte_json()),
             Catch::Contains("doc.json:1:9") && Catch::Contains("NUL byte"));
  CHECK_THAT(parse_error(test::invalid_utf8_json()),
             Catch::Contains("doc.json:1") && Catch::Contains("UTF-8"));
  CHECK_THAT(parse_error(std::string(100, ' ') + "{}", {64, 64}),
             Catch::Contains("102 bytes") && Catch::Contains("at most 64 bytes"));
  CHECK(parse_error("{}", {64, 64}) == "");
  // Malformed text still names line and column.
  CHECK_THAT(parse_error("{\n  \"a\": ,\n}"), Catch::Contains("doc.json:2:8"));
}

TEST_CASE("read_text_file: only regular files (or - for stdin), within the size bound",
          "[io][json]") {
  test::TempDir dir;
  const fs::path file = dir.path / "ok.json";
  std::ofstream(file) << "{\"r\": 2}";
  CHECK(read_text_file(file.string()) == "{\"r\": 2}");
  CHECK_THAT(read_error(dir.path.string()), Catch::Contains("is a folder"));
  CHECK_THAT(read_error((dir.path / "missing.json").string()), Catch::Contains("cannot open"));
  const fs::path fifo = dir.path / "fifo";
  REQUIRE(mkfifo(fifo.c_str(), 0600) == 0);
  CHECK_THAT(read_error(fifo.string()), Catch::Contains("not a regular file"));
  CHECK_THAT(read_error(file.string(), 4),
             Catch::Contains("is 8 bytes") && Catch::Contains("at most 4 bytes"));
  // A sparse file past the real bound is refused from its size alone, without reading it.
  const fs::path big = dir.path / "big.json";
  std::ofstream(big).close();
  fs::resize_file(big, kMaxInputBytes + 1);
  CHECK_THAT(read_error(big.string()), Catch::Contains("at most 64 MiB"));
}

TEST_CASE("line_of_json_path finds the line where a value starts", "[io][json][robust]") {
  const std::string text = R"({"name": "s",
  "base": {"d": 2,
    "comms": {"loss": "x"}},
  "axes": [{"field": "r", "values": [1, 2]},
           {"field": "comms.loss",
            "values": [
              "none",
              {"a": [1]},
              "bernoulli"]}]})";
  using S = platoon::JsonPathStep;
  const auto line = [&](std::vector<S> p) { return platoon::line_of_json_path(text, p); };
  CHECK(line({{"base"}, {"comms"}, {"loss"}}) == 3);
  CHECK(line({{"axes"}, {"", 1, true}, {"values"}, {"", 0, true}}) == 7);
  CHECK(line({{"axes"}, {"", 1, true}, {"values"}, {"", 2, true}}) == 9);
  CHECK(line({{"axes"}, {"", 0, true}, {"values"}, {"", 1, true}}) == 4);
  CHECK(line({{"axes"}, {"", 2, true}}) == 0);  // no third axis
  CHECK(line({{"base"}, {"tau"}}) == 0);        // not in the file
  CHECK(line({{"base"}, {"", 0, true}}) == 0);  // an object is not indexed
}

TEST_CASE("text_excerpt cuts long text at a character boundary and says how long it was",
          "[io][json][robust]") {
  CHECK(platoon::text_excerpt("bernoulli") == "bernoulli");
  const std::string exact(platoon::kExcerptChars, 'a');
  CHECK(platoon::text_excerpt(exact) == exact);
  const std::string cut = platoon::text_excerpt(std::string(100000, 'x'));
  CHECK(cut.size() < 100);
  CHECK_THAT(cut, Catch::Contains("... (100000 characters)"));
  std::string utf8;
  for (int i = 0; i < 40; ++i) utf8 += "\xc3\xa9";  // e-acute, 2 bytes each
  const std::string u = platoon::text_excerpt(utf8);
  const std::size_t dots = u.find("...");
  REQUIRE(dots != std::string::npos);
  CHECK(dots % 2 == 0);  // whole characters only
  CHECK(platoon::json_excerpt(nlohmann::json(std::string(500, 'y'))).size() <=
        platoon::kExcerptChars);
}
