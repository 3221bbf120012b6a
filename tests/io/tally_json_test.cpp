#include "io/tally_json.h"

#include <catch2/catch.hpp>

#include "model/validation_error.h"

using namespace platoon;

namespace {

Tally sample_tally() {
  Tally t(3);
  t.add_sample(0, 0.0);
  t.add_sample(2, 3.141592653589793);
  t.add_sample(1, 1e-7);
  t.add_sample(3, 22.712345678901234);
  // 6 collision events: link counts {2, 3, 1}, with their times and impact speeds.
  const int links[] = {1, 1, 2, 2, 2, 3};
  for (int k = 0; k < 6; ++k) t.add_collision(links[k], 0.37 + 4.1 * k, -0.3 + 7.7 * k);
  return t;
}

}  // namespace

TEST_CASE("tally: JSON round trip is lossless", "[io]") {
  const Tally t = sample_tally();
  const auto j = tally_to_json(t);
  CHECK(j.at("severity").is_string());
  const Tally back = tally_from_json(j, "x");
  CHECK(back == t);
  CHECK(back.severity.value() == t.severity.value());
  CHECK(back.collision_time_s.count() == 6);
  CHECK(back.impact_speed_mps.min() == -0.3);
  // Through text too, and merging after the round trip equals merging before it.
  const Tally back2 = tally_from_json(nlohmann::json::parse(j.dump()), "x");
  Tally m1 = t, m2 = back2;
  m1.merge(t);
  m2.merge(back);
  CHECK(m1 == m2);
}

TEST_CASE("tally: a damaged tally is rejected", "[io]") {
  auto j = tally_to_json(sample_tally());
  const auto rejects = [](nlohmann::json bad, const char* word) {
    try {
      tally_from_json(bad, "cache.json");
      FAIL("accepted a damaged tally");
    } catch (const ValidationError& e) {
      CHECK_THAT(e.what(), Catch::Contains("cache.json") && Catch::Contains(word));
    }
  };
  auto a = j;
  a.erase("samples");
  rejects(a, "samples");
  auto b = j;
  b["severity"] = 1.5;
  rejects(b, "severity");
  auto c = j;
  c["collided"] = 99;
  rejects(c, "inconsistent");
  auto d = j;
  d["severity_sq"] = "12x";
  rejects(d, "severity_sq");
  auto e = j;
  e["extra"] = 1;
  rejects(e, "unknown key");
  auto f = j;
  f["link_collisions"] = {1, 1, 1};
  rejects(f, "link_collisions");
  rejects(nlohmann::json::array(), "object");
}
