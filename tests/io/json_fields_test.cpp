// The suggestion of every "did you mean": the shortest name the key begins, else the nearest by
// edit distance to a name or to one of its last components (issue 35: --sigma suggested --pmf,
// "sigma" in a sweep file "ka").

#include "io/json_fields.h"

#include <catch2/catch.hpp>

#include "io/field_registry.h"

using namespace platoon;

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
