// Issue 36, item 6: one check per field, whatever the spelling. Every field of the registry is
// given values at and beyond the edges of its range in each of its four spellings (a flag of
// `platoon run`, a JSON config, a sweep file's base, a sweep axis), through the real binary; the
// spellings must agree: a value one refuses, all refuse (exit 2, saying the same thing, naming the
// field), and a value outside the registry's own range (an integer's, a choice's) is refused by
// every one. The targets' keys (run's --halfwidth ... beside a sweep's "precision" and
// "threshold") are walked the same way. (Before: 0 passed as sampling.pilot_rounds in JSON while
// the flag refused it, and a sweep base dropped an out-of-range value of a field it leaves unused,
// comms.beacon = -1, before checking it.)

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli/platoon_process.h"
#include "io/field_registry.h"
#include "support/temp_dir.h"
#include "sweep/spec/json_path.h"

using namespace platoon;
namespace fs = std::filesystem;
using nlohmann::json;
using platoon::test::run_platoon;
using platoon::test::TempDir;

namespace {

__extension__ typedef __int128 I128;
__extension__ typedef unsigned __int128 U128;

std::string int_text(I128 x) {
  if (x == 0) return "0";
  const bool neg = x < 0;
  U128 m = neg ? static_cast<U128>(-x) : static_cast<U128>(x);
  std::string s;
  while (m > 0) s.insert(s.begin(), static_cast<char>('0' + static_cast<int>(m % 10))), m /= 10;
  return neg ? "-" + s : s;
}

//! What a run printed last as an error, without its time stamp: "[error] where: detail".
std::string error_line(const std::string& err) {
  const auto at = err.rfind("[error] ");
  if (at == std::string::npos) return "";
  const auto end = err.find('\n', at);
  return err.substr(at + 8, end == std::string::npos ? std::string::npos : end - at - 8);
}

//! The detail of an error about `file`: what follows "file:<line>: " or "file: ".
std::string detail_after(const std::string& line, const std::string& file) {
  auto at = line.find(file);
  if (at == std::string::npos) return line;
  at = line.find(": ", at);
  return at == std::string::npos ? line : line.substr(at + 2);
}

void write(const fs::path& p, const json& j) {
  std::ofstream(p, std::ios::binary) << j.dump();
}

//! One value of a field, as flag text and as JSON.
struct Value {
  std::string text;           //!< the flag's value (and, for a number, its JSON)
  json value;                 //!< the JSON value of the field
  bool out_of_range = false;  //!< outside the registry's own range: every spelling must refuse
};

std::vector<Value> values_of(const FieldSpec& f) {
  std::vector<Value> out;
  const auto integers = [&](bool list) {
    const I128 lo = f.min_integer;
    const I128 hi = static_cast<I128>(f.max_integer);
    std::vector<std::pair<I128, bool>> xs = {
        {lo - 1, true}, {hi + 1, true}, {lo, false}, {hi, false}};
    for (const auto& [x, bad] : xs) {
      const std::string t = int_text(x);
      const json v = json::parse(t);  // 2^64 reads as a double: out of range all the same
      out.push_back({t, list ? json::array({v}) : v, bad});
    }
    out.push_back({"1.5", list ? json::array({1.5}) : json(1.5), true});
  };
  switch (f.kind) {
    case FieldKind::integer:
    case FieldKind::unsigned_integer:
      integers(false);
      break;
    case FieldKind::integer_list:
      integers(true);
      break;
    case FieldKind::number:
      for (const char* t : {"-1", "0", "1e-300", "0.25", "1e300", "-1e300"})
        out.push_back({t, json::parse(t), false});
      break;
    case FieldKind::number_list:
      for (const char* t : {"-1", "0", "1e300"})
        out.push_back({t, json::array({json::parse(t)}), false});
      break;
    case FieldKind::choice:
      out.push_back({"bogus", "bogus", true});
      break;
    case FieldKind::boolean:
      break;
  }
  return out;
}

//! The fields a flag implies (--loss-p implies comms.loss = bernoulli), as a config.
json context_of(const FieldSpec& f) {
  json ctx = json::object();
  for (const auto& [key, value] : f.implies) set_path(ctx, key, value);
  return ctx;
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
    s.replace(at, from.size(), to);
  return s;
}

}  // namespace

TEST_CASE("every field refuses the same values in every spelling: flag, config, base, axis",
          "[cli][rules][spellings]") {
  TempDir dir("spellings");
  int cases = 0, refused = 0;
  for (const FieldSpec& f : experiment_fields()) {
    if (!f.is_input() || f.flag.empty() || f.kind == FieldKind::boolean || f.list_size == 2)
      continue;
    const json ctx = context_of(f);
    write(dir.path / "ctx.json", ctx);
    for (const Value& v : values_of(f)) {
      ++cases;
      INFO("field " << f.key << " (--" << f.flag << ") = " << v.text);
      std::string out, err;
      const int rc_flag = run_platoon(
          dir.path, "run --config ctx.json '--" + f.flag + "=" + v.text + "' --dump-default", out,
          err);
      const std::string flag_error = error_line(err);
      json cfg = ctx;
      set_path(cfg, f.key, v.value);
      write(dir.path / "cfg.json", cfg);
      const int rc_config = run_platoon(dir.path, "run --config cfg.json --dump-default", out, err);
      const std::string config_error = error_line(err);
      INFO("flag: " << rc_flag << " " << flag_error);
      INFO("config: " << rc_config << " " << config_error);
      REQUIRE((rc_flag == 0 || rc_flag == 2));
      CHECK(rc_config == rc_flag);
      if (v.out_of_range) CHECK(rc_flag == 2);
      if (rc_flag != 2) continue;
      ++refused;
      const std::string detail = detail_after(config_error, "cfg.json");
      // The flag says what the config says, or refuses the text itself, naming the flag.
      const bool flag_named = flag_error.find("--" + f.flag + " = ") != std::string::npos;
      CHECK((flag_error.find(detail) != std::string::npos || flag_named));
      if (v.out_of_range) CHECK((flag_named || flag_error.find(f.key) != std::string::npos));
      if (v.out_of_range) CHECK(config_error.find(f.key) != std::string::npos);

      write(dir.path / "base.json", {{"name", "base"}, {"base", cfg}});
      const int rc_base =
          run_platoon(dir.path, "sweep base.json --dry-run --results res", out, err);
      const std::string base_error = error_line(err);
      INFO("base: " << rc_base << " " << base_error);
      CHECK(rc_base == 2);
      CHECK(base_error.find(detail) != std::string::npos);

      // An axis names the field as it is written ("arithmetic" varies "precision"); n cannot
      // vary within a sweep, so its fourth spelling (and the seed's fifth) is the sweep's own key.
      const std::string key = written_key(f.key);
      const json axis_value = f.key == "D0" ? v.value.at(0) : v.value;
      json axis = {{"name", "axis"}, {"base", ctx}};
      if (f.key == "samples")
        axis["samples"] = v.value;
      else
        axis["axes"] = json::array({{{"field", f.key}, {"values", json::array({axis_value})}}});
      write(dir.path / "axis.json", axis);
      const int rc_axis =
          run_platoon(dir.path, "sweep axis.json --dry-run --results res", out, err);
      const std::string axis_error = error_line(err);
      INFO("axis: " << rc_axis << " " << axis_error);
      CHECK(rc_axis == 2);
      CHECK(axis_error.find(replace_all(detail, f.key, key)) != std::string::npos);
      if (f.key == "seed") {
        write(dir.path / "top.json", {{"name", "top"}, {"base", ctx}, {"seed", v.value}});
        const int rc_top =
            run_platoon(dir.path, "sweep top.json --dry-run --results res", out, err);
        INFO("the sweep's seed: " << rc_top << " " << error_line(err));
        CHECK(rc_top == 2);
        CHECK_THAT(error_line(err), Catch::Contains(detail));
      }
    }
  }
  CHECK(cases > 250);  // about 70 fields
  CHECK(refused > 150);
}

TEST_CASE("a target's keys refuse the same values as run's flags and as a sweep's keys",
          "[cli][rules][spellings]") {
  TempDir dir("target-spellings");
  struct Key {
    std::string flag, object, key;  //!< --flag; the sweep's "object": {"key": ...}
    std::string flag_with;          //!< the target the flag needs beside it
    json with;                      //!< the same in the sweep's object
    std::vector<std::string> values;
  };
  const std::vector<Key> keys = {
      {"halfwidth",
       "precision",
       "halfwidth",
       "",
       json::object(),
       {"-1", "0", "0.01", "0.5", "1e300"}},
      {"relative-halfwidth",
       "precision",
       "relative_halfwidth",
       "",
       json::object(),
       {"-0.1", "0", "0.1", "1", "1.5"}},
      {"target-confidence",
       "precision",
       "confidence",
       "--halfwidth 0.01",
       {{"halfwidth", 0.01}},
       {"-1", "0", "0.9", "1", "2"}},
      {"max-samples",
       "precision",
       "max_samples",
       "--halfwidth 0.01",
       {{"halfwidth", 0.01}},
       {"0", "1", "1099511627776", "1099511627777", "1.5"}},
      {"at-most", "threshold", "at_most", "", json::object(), {"-1", "0", "0.01", "1", "2"}},
      {"at-least", "threshold", "at_least", "", json::object(), {"-1", "0", "0.99", "1", "2"}},
      {"target-confidence",
       "threshold",
       "confidence",
       "--at-most 0.01",
       {{"at_most", 0.01}},
       {"0", "0.5", "1"}},
  };
  int cases = 0;
  for (const Key& k : keys)
    for (const std::string& v : k.values) {
      ++cases;
      INFO("--" << k.flag << " = " << v << " / " << k.object << "." << k.key);
      std::string out, err;
      const int rc_flag = run_platoon(
          dir.path, "run --T 5 " + k.flag_with + " '--" + k.flag + "=" + v + "' --dump-default",
          out, err);
      const std::string flag_error = error_line(err);
      json target = k.with;
      target[k.key] = json::parse(v);
      write(dir.path / "t.json",
            {{"name", "t"}, {"base", {{"T", 5}, {"followers", 2}}}, {k.object, target}});
      const int rc_sweep = run_platoon(dir.path, "sweep t.json --dry-run --results res", out, err);
      const std::string sweep_error = error_line(err);
      INFO("flag: " << rc_flag << " " << flag_error);
      INFO("sweep: " << rc_sweep << " " << sweep_error);
      REQUIRE((rc_flag == 0 || rc_flag == 2));
      CHECK(rc_sweep == rc_flag);
      if (rc_flag != 2) continue;
      CHECK_THAT(flag_error, Catch::Contains("--" + k.flag + " = "));
      CHECK_THAT(sweep_error, Catch::Contains(k.object + "." + k.key + " = "));
    }
  CHECK(cases == 33);
}
