#include "io/result_json.h"

#include <catch2/catch.hpp>

#include "core/version.h"
#include "io/experiment_json.h"
#include "io/metrics_json.h"
#include "io/provenance.h"
#include "model/validation_error.h"

using namespace platoon;

TEST_CASE("provenance: fields and ISO 8601 dates", "[io]") {
  RunInfo info = start_run(42, 2);
  finish_run(info);
  const auto j = provenance_to_json(info);
  for (const char* k : {"schema_version", "model_version", "tool_version", "git_commit", "compiler",
                        "kernel_isa", "date", "seed", "threads", "host", "wall_s"})
    CHECK(j.contains(k));
  CHECK(j.at("seed") == 42);
  CHECK(j.at("threads") == 2);
  const std::string date = j.at("date");
  CHECK(date.size() == 20);
  CHECK(date[10] == 'T');
  CHECK(date.back() == 'Z');
  CHECK(iso8601_utc(std::chrono::system_clock::from_time_t(0)) == "1970-01-01T00:00:00Z");
}

TEST_CASE("result document: echoes the experiment, carries metrics and tallies, reads back",
          "[io]") {
  Experiment e;
  e.scenario.followers = 2;
  e.scenario.options.integrator = Integrator::exact;
  e.D0_mps2 = {5.25, 6.25};
  e.samples = 3;
  std::vector<Tally> tallies(2, Tally(2));
  tallies[0].add_sample(1, 2.5);
  tallies[0].add_sample(0, 0);
  tallies[0].add_sample(2, 4);
  tallies[1].add_sample(0, 0);
  tallies[1].add_sample(0, 0);
  tallies[1].add_sample(0, 0);
  RunInfo info = start_run(e.seed, 1);
  finish_run(info);
  const auto doc = result_to_json(e, tallies, info);
  CHECK(doc.at("schema_version") == kSchemaVersion);
  CHECK(doc.at("semantics") == "exact");
  CHECK(doc.at("experiment") == experiment_to_json(e));
  CHECK(doc.at("provenance").at("seed") == e.seed);
  REQUIRE(doc.at("results").size() == 2);
  const auto& r0 = doc.at("results")[0];
  CHECK(r0.at("D0") == 5.25);
  CHECK(r0.at("metrics").at("p_collision").at("mean") == Approx(2.0 / 3));
  CHECK(r0.at("metrics").at("expected_collisions").contains("se"));
  CHECK(r0.at("severity_given_collision").at("mean") == Approx((2.5 + 4) / 2));
  CHECK(r0.at("hoeffding_samples_eps_0.01") == hoeffding_samples(0.01, 0.05));
  CHECK(r0.contains("hoeffding_epsilon"));
  CHECK(doc.at("results")[1].at("metrics").at("severity_given_collision").at("mean") == 0);

  const RunResult back = result_from_json(nlohmann::json::parse(doc.dump()), "r.json");
  CHECK(back.tallies == tallies);
  CHECK(canonical_experiment_text(back.experiment) == canonical_experiment_text(e));

  auto old = doc;
  old["model_version"] = kModelVersion + 1;
  CHECK_THROWS_WITH(result_from_json(old, "r.json"),
                    Catch::Contains("another version of the model"));
  auto cut = doc;
  cut["results"].erase(1);
  CHECK_THROWS_AS(result_from_json(cut, "r.json"), ValidationError);
}
