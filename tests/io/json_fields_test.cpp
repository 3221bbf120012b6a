// The JSON value readers (io/json_fields.h): an integer is refused below and above its range
// whatever form JSON gives it (nlohmann reads a non-negative integer as unsigned, a negative one
// as signed, 2.0 or 1e3 as a double), so a field's range holds in a config exactly as in a flag
// (issue 36: 0 passed as sampling.pilot_rounds, whose range is 1..50).

#include "io/json_fields.h"

#include <catch2/catch.hpp>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "model/validate.h"

using namespace platoon;
using nlohmann::json;

namespace {

//! The JSON forms of integer x: the parser's own (unsigned for x >= 0, signed below) and, where a
//! double holds it exactly, x.0 as a double.
std::vector<json> forms(std::int64_t x) {
  std::vector<json> out = {json::parse(std::to_string(x))};
  if (x > -(std::int64_t{1} << 53) && x < (std::int64_t{1} << 53))
    out.push_back(json::parse(std::to_string(x) + ".0"));
  return out;
}

}  // namespace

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
    if (r.hi > r.lo) inside.push_back(r.lo + (r.hi - r.lo) / 2);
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
