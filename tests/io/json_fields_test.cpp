// The JSON value readers (io/json_fields.h): an integer is refused below and above its range
// whatever form JSON gives it (nlohmann reads a non-negative integer as unsigned, a negative one
// as signed, 2.0 or 1e3 as a double), so a field's range holds in a config exactly as in a flag
// (issue 36: 0 passed as sampling.pilot_rounds, whose range is 1..50).
//
// The suggestion of every "did you mean": the shortest name the key begins, else the nearest by
// edit distance to a name or to one of its last components (issue 35: --sigma suggested --pmf,
// "sigma" in a sweep file "ka").

#include "io/json_fields.h"

#include <catch2/catch.hpp>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "io/field_registry.h"
#include "model/validate.h"

using namespace platoon;
using nlohmann::json;

namespace {

std::vector<std::string> flags() {
  std::vector<std::string> out;
  for (const FieldSpec& f : experiment_fields())
    if (!f.flag.empty()) out.push_back("--" + f.flag);
  return out;
}

std::vector<std::string> keys() {
  std::vector<std::string> out;
  for (const FieldSpec& f : experiment_fields())
    if (f.is_input()) out.push_back(f.key);
  return out;
}


//! The JSON forms of integer x: the parser's own (unsigned for x >= 0, signed below) and, where a
//! double holds it exactly, x.0 as a double.
std::vector<json> forms(std::int64_t x) {
  std::vector<json> out = {json::parse(std::to_string(x))};
  if (x > -(std::int64_t{1} << 53) && x < (std::int64_t{1} << 53))
    out.push_back(json::parse(std::to_string(x) + ".0"));
  return out;
}

}  // namespace

TEST_CASE("suggestions go by a name's last component too", "[io][suggestions]") {
  CHECK(nearest_key("--sigma", flags()) == "--pmf-sigma");
  CHECK(nearest_key("sigma", keys()) == "pmf.sigma");
  CHECK(nearest_key("sgima", keys()) == "pmf.sigma");
  CHECK(nearest_key("mean_loss", keys()) == "comms.mean_loss");
  CHECK(nearest_key("burst", keys()) == "comms.burst");
  CHECK(nearest_key("--gap_noise", flags()) == "--gap-noise");
  // Every field's last component leads to the field (where no other ends in it).
  for (const FieldSpec& f : experiment_fields()) {
    if (!f.is_input() || f.key.find('.') == std::string::npos) continue;
    const std::string tail = f.key.substr(f.key.rfind('.') + 1);
    std::size_t ending = 0;
    for (const std::string& k : keys())
      ending += k == tail || (k.size() > tail.size() &&
                              k.compare(k.size() - tail.size(), tail.size(), tail) == 0 &&
                              k[k.size() - tail.size() - 1] == '.');
    if (ending == 1) CHECK(nearest_key(tail, keys()) == f.key);
  }
}

TEST_CASE("suggestions: the whole name still wins for prefixes and typos and ties",
          "[io][suggestions]") {
  CHECK(nearest_key("--tua", flags()) == "--tau");
  CHECK(nearest_key("gilbert", {"none", "bernoulli", "gilbert_elliott"}) == "gilbert_elliott");
  CHECK(nearest_key("runn", {"run", "sweep", "merge"}) == "run");
  CHECK(nearest_key("tau", keys()) == "tau");
  CHECK(nearest_key("", {"a", "b"}) == "a");
}

TEST_CASE("json_integer refuses every form of a value outside its range, at both ends",
          "[io][json]") {
  const std::int64_t kMin = std::numeric_limits<std::int64_t>::min();
  const std::int64_t kMax = std::numeric_limits<std::int64_t>::max();
  struct Range {
    std::int64_t lo, hi;
  };
  // Lower bounds above 0 (the unsigned form was checked against hi only), at 0, below 0.
  const std::vector<Range> ranges = {{1, 50},   {10, 10000000}, {1, 100000}, {0, 100000},
                                     {-5, 7},   {3, 3},         {1, kMax},   {kMin, -1},
                                     {-40, -2}, {kMin, kMax}};
  int checked = 0;
  for (const Range& r : ranges) {
    std::vector<std::int64_t> inside = {r.lo, r.hi};
    if (r.hi > r.lo) inside.push_back(r.lo / 2 + r.hi / 2);  // the midpoint, without overflow
    for (const std::int64_t x : inside)
      for (const json& v : forms(x)) {
        INFO("range " << r.lo << ".." << r.hi << ", value " << v.dump());
        CHECK(json_integer(v, "t.json", "field", r.lo, r.hi) == x);
        ++checked;
      }
    std::vector<std::int64_t> outside;
    if (r.lo > kMin) outside.push_back(r.lo - 1);
    if (r.lo > kMin + 1000) outside.push_back(r.lo - 1000);
    if (r.hi < kMax) outside.push_back(r.hi + 1);
    if (r.lo > 0) outside.push_back(0);
    for (const std::int64_t x : outside)
      for (const json& v : forms(x)) {
        INFO("range " << r.lo << ".." << r.hi << ", value " << v.dump());
        try {
          json_integer(v, "t.json", "sampling.pilot_rounds", r.lo, r.hi);
          FAIL("accepted");
        } catch (const FieldError& e) {
          CHECK(e.field() == "sampling.pilot_rounds");
          CHECK_THAT(e.what(), Catch::Contains("is out of range"));
        }
        ++checked;
      }
  }
  CHECK(checked > 60);
}

TEST_CASE("json_unsigned refuses every form of a value outside its range, at both ends",
          "[io][json]") {
  const std::uint64_t kMax = std::numeric_limits<std::uint64_t>::max();
  CHECK(json_unsigned(json::parse("18446744073709551615"), "t", "seed", 0, kMax) == kMax);
  CHECK(json_unsigned(json::parse("5"), "t", "f", 5, 9) == 5);
  CHECK(json_unsigned(json::parse("9.0"), "t", "f", 5, 9) == 9);
  for (const char* bad : {"4", "4.0", "10", "10.0", "-1", "0", "18446744073709551616", "2.5"})
    CHECK_THROWS_AS(json_unsigned(json::parse(bad), "t", "f", 5, 9), FieldError);
  CHECK_THROWS_AS(json_unsigned(json::parse("18446744073709551616"), "t", "seed", 0, kMax),
                  FieldError);
}
