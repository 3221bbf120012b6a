#include "io/tally_json.h"

#include <fmt/format.h>

#include <limits>

#include "io/json_fields.h"

namespace platoon {

nlohmann::json tally_to_json(const Tally& t) {
  nlohmann::json j;
  j["samples"] = t.samples;
  j["collided"] = t.collided;
  j["collisions"] = t.collisions;
  j["collisions_sq"] = t.collisions_sq;
  j["severity"] = t.severity.to_string();
  j["severity_sq"] = t.severity_sq.to_string();
  j["link_collisions"] = t.link_collisions;
  return j;
}

namespace {

std::int64_t required_count(const JsonObjectReader& in, const std::string& key) {
  if (!in.has(key))
    throw FieldError(in.field(key), in.where(),
                     fmt::format("{} is missing from the tally", in.field(key)));
  return json_integer(in.at(key), in.where(), in.field(key), 0,
                      std::numeric_limits<std::int64_t>::max());
}

ExactSum required_sum(const JsonObjectReader& in, const std::string& key) {
  if (!in.has(key))
    throw FieldError(in.field(key), in.where(),
                     fmt::format("{} is missing from the tally", in.field(key)));
  const auto& v = in.at(key);
  if (!v.is_string())
    in.type_error(key, v, "a decimal integer string (an exact sum in 2^-40 units)");
  try {
    return ExactSum::from_string(v.get<std::string>());
  } catch (const std::invalid_argument& e) {
    throw FieldError(in.field(key), in.where(),
                     fmt::format("{} = {}: {}", in.field(key), json_excerpt(v), e.what()));
  }
}

}  // namespace

Tally tally_from_json(const nlohmann::json& j, const std::string& where) {
  JsonObjectReader in(j, where, "tally");
  in.reject_unknown({"samples", "collided", "collisions", "collisions_sq", "severity",
                     "severity_sq", "link_collisions"});
  if (!in.has("link_collisions"))
    throw FieldError("tally.link_collisions", where,
                     "tally.link_collisions is missing from the tally");
  const auto& links = in.at("link_collisions");
  if (!links.is_array()) in.type_error("link_collisions", links, "a list of integers");
  Tally t(static_cast<int>(links.size()));
  t.samples = required_count(in, "samples");
  t.collided = required_count(in, "collided");
  t.collisions = required_count(in, "collisions");
  t.collisions_sq = required_count(in, "collisions_sq");
  t.severity = required_sum(in, "severity");
  t.severity_sq = required_sum(in, "severity_sq");
  std::int64_t link_sum = 0;
  for (std::size_t l = 0; l < links.size(); ++l) {
    t.link_collisions[l] =
        json_integer(links[l], where, fmt::format("tally.link_collisions[{}]", l), 0, t.samples);
    link_sum += t.link_collisions[l];
  }
  const auto inconsistent = [&](const std::string& what) {
    throw FieldError("tally", where, fmt::format("the tally is inconsistent: {}", what));
  };
  if (t.collided > t.samples)
    inconsistent(fmt::format("collided = {} > samples = {}", t.collided, t.samples));
  if (t.collisions < t.collided)
    inconsistent(fmt::format("collisions = {} < collided = {}", t.collisions, t.collided));
  if (link_sum != 0 && link_sum != t.collisions)  // all zero: links not tracked (Tally::add_sample)
    inconsistent(fmt::format("link_collisions sum to {}, collisions = {}", link_sum, t.collisions));
  if (t.collisions_sq < t.collisions)
    inconsistent(
        fmt::format("collisions_sq = {} < collisions = {}", t.collisions_sq, t.collisions));
  return t;
}

}  // namespace platoon
