// `platoon run` with targets under --sampling importance (docs/SWEEPS.md, "Target precision"):
// a relative-precision target stops on the asymptotic-weighted sequence and says so in the
// table, the JSON and the CSV; a threshold target's verdict and a design search's probes name
// the same sequence; what is still refused (a target on N or S) says which key to change.

#include <catch2/catch.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "cli/platoon_process.h"
#include "support/temp_dir.h"

using nlohmann::json;
using platoon::test::run_platoon;
using platoon::test::slurp;
namespace fs = std::filesystem;

namespace {

// Three followers, r = 1, a sharp pmf: P(any collision) about 8e-4 at D0 = 7.25; a proposal
// given by hand (a tilt) keeps it cheap.
const char* kRare =
    "run --followers 3 --r 1 --d 6 --T 6 --pmf-sigma 0.4 --D0 7.25 --seed 4 --sampling "
    "importance --proposal tilt --tilt 3 --alpha 0.2";

}  // namespace

TEST_CASE("run --relative-halfwidth under importance sampling stops on the weighted sequence",
          "[cli][importance][precision]") {
  platoon::test::TempDir dir("relative");
  std::string out, err;
  REQUIRE(
      run_platoon(dir.path,
                  std::string(kRare) + " --relative-halfwidth 0.25 --max-samples 200000 --out r",
                  out, err) == 0);
  INFO(out << err);
  CHECK(out.find("(asymptotic-weighted)") != std::string::npos);
  const json p = json::parse(slurp(dir.path / "r.json")).at("precision");
  CHECK(p.at("relative_halfwidth") == 0.25);
  CHECK_FALSE(p.contains("halfwidth"));
  const json& point = p.at("points").at(0);
  CHECK(point.at("sequence") == "asymptotic-weighted");
  CHECK(point.at("stopped_by") == "halfwidth");
  const std::int64_t n = point.at("n_used");
  CHECK(n < 200000);
  CHECK(n % 500 == 0);  // decided at a block boundary
  const double lo = point.at("cs").at(0), hi = point.at("cs").at(1);
  CHECK(lo > 0);
  CHECK((hi - lo) / 2 <= 0.25 * (lo + hi) / 2 * 1.01);  // about the estimate's 25 %
  const std::string csv = slurp(dir.path / "r.csv");
  CHECK(csv.find("cs_sequence") != std::string::npos);
  CHECK(csv.find(",asymptotic-weighted,") != std::string::npos);
  CHECK(csv.find("precision_relative") != std::string::npos);
}

TEST_CASE("run --at-most under importance sampling gives a verdict from the weighted sequence",
          "[cli][importance][threshold]") {
  platoon::test::TempDir dir("threshold");
  std::string out, err;
  REQUIRE(run_platoon(dir.path, std::string(kRare) + " --at-most 0.003 --out t", out, err) == 0);
  INFO(out << err);
  const json doc = json::parse(slurp(dir.path / "t.json"));
  const json& point = doc.at("threshold").at("points").at(0);
  CHECK(point.at("sequence") == "asymptotic-weighted");
  CHECK(point.at("verdict") == "below");
  CHECK(point.at("met") == true);
  CHECK(point.at("cs").at(1) < 0.003);
  const std::string csv = slurp(dir.path / "t.csv");
  CHECK(csv.find("threshold_sequence") != std::string::npos);
  // The same target under crude sampling names the beta-binomial sequence.
  const std::string crude =
      "run --followers 3 --r 1 --d 6 --T 6 --pmf-sigma 0.4 --D0 7.25 --seed 4 --at-most 0.5 "
      "--out c";
  REQUIRE(run_platoon(dir.path, crude, out, err) == 0);
  CHECK(json::parse(slurp(dir.path / "c.json")).at("threshold").at("points").at(0).at("sequence") ==
        "beta-binomial");
}

TEST_CASE("run --search under importance sampling decides its probes on the weighted sequence",
          "[cli][importance][search]") {
  platoon::test::TempDir dir("search");
  std::string out, err;
  REQUIRE(run_platoon(dir.path,
                      std::string(kRare) +
                          " --at-most 0.003 --max-samples 50000 --search d --search-values "
                          "2,4,6,8,10 --out s",
                      out, err) == 0);
  INFO(out << err);
  const json doc = json::parse(slurp(dir.path / "s.json"));
  const json& point = doc.at("search").at("points").at(0);
  REQUIRE_FALSE(point.at("probes").empty());
  // Every probe is decided on the weighted sequence, but for the crude fall-back of a probe that
  // saw no event (issue 36), which directly follows it at the same value.
  const json& probes = point.at("probes");
  for (std::size_t k = 0; k < probes.size(); ++k) {
    const json& p = probes[k];
    if (p.at("crude_fallback").get<bool>()) {
      REQUIRE(k > 0);
      CHECK(probes[k - 1].at("stopped_by") == "no event");
      CHECK(probes[k - 1].at("value") == p.at("value"));
      CHECK(p.at("sequence") == "beta-binomial");
    } else {
      CHECK(p.at("sequence") == "asymptotic-weighted");
    }
  }
  CHECK(slurp(dir.path / "s.csv").find(",asymptotic-weighted") != std::string::npos);
}

TEST_CASE("what importance sampling still refuses names the key to change",
          "[cli][importance][input]") {
  platoon::test::TempDir dir("refused");
  std::string out, err;
  CHECK(run_platoon(dir.path, std::string(kRare) + " --precision-metric severity --halfwidth 1",
                    out, err) != 0);
  CHECK(err.find("sampling.method") != std::string::npos);
  CHECK(err.find("--precision-metric p_collision") != std::string::npos);
  CHECK(run_platoon(dir.path,
                    std::string(kRare) + " --precision-metric expected_collisions --halfwidth 0.1",
                    out, err) != 0);
  CHECK(err.find("expected_collisions") != std::string::npos);
  // The relative target's own checks.
  CHECK(run_platoon(dir.path, std::string(kRare) + " --relative-halfwidth 1.5", out, err) != 0);
  CHECK(err.find("--relative-halfwidth") != std::string::npos);
  CHECK(run_platoon(dir.path, std::string(kRare) + " --relative-halfwidth 0.1 --halfwidth 0.01",
                    out, err) != 0);
  CHECK(err.find("both given") != std::string::npos);
  CHECK(run_platoon(dir.path, std::string(kRare) + " --relative-halfwidth 0.1 --at-most 0.01", out,
                    err) != 0);
  CHECK(err.find("both given") != std::string::npos);
}
