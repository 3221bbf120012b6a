// run_stability_sweep writes its files (and the figure when Debian's matplotlib is there).

#include "studies/stability_sweep.h"

#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "model/validation_error.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

fs::path temp_dir(const std::string& tag) {
  const fs::path d =
      fs::temp_directory_path() / ("platoon_stability_" + tag + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool have_matplotlib() {
  return std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") == 0;
}

json small_sweep() {
  return json::parse(R"({"name": "fig4_test", "kind": "stability", "r": [1, 2, 3, 4],
    "ka": 0.2, "hw": 0.86, "tau0": 0.5, "point": {"kv": 0.92, "kp": 0.03},
    "check": {"grid": [4, 4], "n_w": 400, "n_tau": 4}})");
}

}  // namespace

TEST_CASE("the stability sweep writes region, checks, summary and the figure", "[stability]") {
  const fs::path out = temp_dir("sweep");
  const bool plot = have_matplotlib();
  if (!plot) WARN("/usr/bin/python3 has no matplotlib: the figure is not drawn in this test");
  platoon::StabilitySweepOptions opt;
  opt.plot = plot;
  opt.source_dir = PLATOON_SOURCE_DIR;
  platoon::run_stability_sweep(small_sweep(), PLATOON_SOURCE_DIR "/sweeps/paper_fig4.json", out,
                               opt);

  REQUIRE(fs::exists(out / "region.csv"));
  REQUIRE(fs::exists(out / "checks.csv"));
  REQUIRE(fs::exists(out / "summary.json"));
  const std::string region = slurp(out / "region.csv");
  CHECK(region.rfind("r,vertex,kv,kp\n", 0) == 0);
  const std::string checks = slurp(out / "checks.csv");
  CHECK(checks.find("1,paper_point,,0.92,0.03,") != std::string::npos);

  const json summary = json::parse(slurp(out / "summary.json"));
  CHECK(summary.at("kind") == "stability");
  CHECK(summary.contains("git_commit"));
  CHECK(summary.contains("tool_version"));
  CHECK(summary.contains("date"));
  CHECK(summary.at("sweep") == small_sweep());
  CHECK(summary.at("checks").at("sufficiency_failures") == 0);
  CHECK(summary.at("checks").at("exact_disagreements") == 0);
  const json& r1 = summary.at("regions").at(0);
  CHECK(r1.at("r") == 1);
  CHECK(r1.at("paper_point").at("inside_region") == true);
  CHECK(r1.at("paper_point").at("lhs1").get<double>() == Approx(0.985).margin(5e-4));
  CHECK(r1.at("paper_point").at("lhs2").get<double>() == Approx(1.003).margin(5e-4));
  for (int i = 1; i < 4; ++i)
    CHECK(summary.at("regions").at(i).at("paper_point").at("inside_region") == false);

  // No temporary files left behind.
  for (const auto& e : fs::directory_iterator(out))
    CHECK(e.path().filename().string().find(".tmp") == std::string::npos);

  if (plot) {
    CHECK(summary.at("figures").at("status") == "written");
    CHECK(fs::file_size(out / "figures" / "fig4_stability_region.png") > 1000);
    CHECK(fs::file_size(out / "figures" / "fig4_stability_region.svg") > 1000);
  } else {
    CHECK(summary.at("figures").at("status") == "skipped");
  }
  fs::remove_all(out);
}

TEST_CASE("a bad stability sweep names the file and the field", "[stability]") {
  const fs::path out = temp_dir("bad");
  platoon::StabilitySweepOptions opt;
  opt.plot = false;
  json s = small_sweep();
  s["speed"] = 3;
  CHECK_THROWS_WITH(platoon::run_stability_sweep(s, "x.json", out, opt),
                    Catch::Contains("x.json") && Catch::Contains("speed"));
  s = small_sweep();
  s["r"] = json::array({1, 0});
  CHECK_THROWS_AS(platoon::run_stability_sweep(s, "x.json", out, opt), platoon::ValidationError);
  CHECK_THROWS_WITH(platoon::run_stability_sweep(s, "x.json", out, opt), Catch::Contains("r[1]"));
  s = small_sweep();
  s["check"]["n_w"] = 2;
  CHECK_THROWS_WITH(platoon::run_stability_sweep(s, "x.json", out, opt),
                    Catch::Contains("check.n_w"));
  s = small_sweep();
  s.erase("tau0");
  CHECK_THROWS_WITH(platoon::run_stability_sweep(s, "x.json", out, opt), Catch::Contains("tau0"));
  CHECK_FALSE(fs::exists(out / "summary.json"));
  fs::remove_all(out);
}

TEST_CASE("platoon stability answers for the paper's point", "[stability][cli]") {
  const fs::path out = temp_dir("cli");
  const std::string cmd = std::string(PLATOON_BINARY) +
                          " stability --r 1 --kv 0.92 --kp 0.03 --json > " +
                          (out / "r1.json").string();
  REQUIRE(std::system(cmd.c_str()) == 0);
  const json j = json::parse(slurp(out / "r1.json"));
  CHECK(j.at("inside_region") == true);
  CHECK(j.at("lhs1").get<double>() == Approx(0.985208).margin(1e-5));
  CHECK(j.at("lhs2").get<double>() == Approx(1.002868).margin(1e-5));
  CHECK(j.at("numeric").at("pass") == true);
  const std::string cmd2 =
      std::string(PLATOON_BINARY) + " stability --r 2 --json > " + (out / "r2.json").string();
  REQUIRE(std::system(cmd2.c_str()) == 0);
  const json j2 = json::parse(slurp(out / "r2.json"));
  CHECK(j2.at("inside_region") == false);
  CHECK(j2.at("numeric").at("max_rh").get<double>() > 1.1);
  // Invalid input exits 2.
  const std::string bad = std::string(PLATOON_BINARY) + " stability --hw -1 2>/dev/null";
  const int rc = std::system(bad.c_str());
  CHECK(WEXITSTATUS(rc) == 2);
  fs::remove_all(out);
}
