#include "io/tally_json.h"

#include <fmt/format.h>

#include <limits>
#include <map>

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
  j["collision_time_s"] = histogram_to_json(t.collision_time_s);
  j["impact_speed_mps"] = histogram_to_json(t.impact_speed_mps);
  return j;
}

nlohmann::json histogram_to_json(const Histogram& h) {
  nlohmann::json bins = nlohmann::json::array();
  for (const auto& [b, c] : h.bins()) bins.push_back({b, c});
  return {{"width", h.width()}, {"origin", h.origin()}, {"count", h.count()},
          {"min", h.min()},     {"max", h.max()},       {"bins", bins}};
}

Histogram histogram_from_json(const nlohmann::json& j, const std::string& where,
                              const std::string& path) {
  JsonObjectReader in(j, where, path);
  in.reject_unknown({"width", "origin", "count", "min", "max", "bins"});
  for (const char* key : {"width", "origin", "count", "min", "max", "bins"})
    if (!in.has(key))
      throw FieldError(in.field(key), where, fmt::format("{} is missing", in.field(key)));
  const auto& bins = in.at("bins");
  if (!bins.is_array()) in.type_error("bins", bins, "a list of [bin, count] pairs");
  std::map<std::int64_t, std::int64_t> parts;
  for (std::size_t k = 0; k < bins.size(); ++k) {
    const std::string f = fmt::format("{}[{}]", in.field("bins"), k);
    if (!bins[k].is_array() || bins[k].size() != 2)
      throw FieldError(f, where, fmt::format("{} must be a [bin, count] pair", f));
    const auto b = json_integer(bins[k][0], where, f, std::numeric_limits<std::int64_t>::min(),
                                std::numeric_limits<std::int64_t>::max());
    const auto c = json_integer(bins[k][1], where, f, 1, std::numeric_limits<std::int64_t>::max());
    if (!parts.emplace(b, c).second)
      throw FieldError(f, where, fmt::format("{} repeats bin {}", f, b));
  }
  try {
    Histogram h = Histogram::from_parts(json_number(in.at("width"), where, in.field("width")),
                                        json_number(in.at("origin"), where, in.field("origin")),
                                        std::move(parts), json_number(in.at("min"), where, in.field("min")),
                                        json_number(in.at("max"), where, in.field("max")));
    if (h.count() != json_integer(in.at("count"), where, in.field("count"), 0,
                                  std::numeric_limits<std::int64_t>::max()))
      throw std::invalid_argument("count disagrees with the bins");
    return h;
  } catch (const std::invalid_argument& e) {
    throw FieldError(path, where, fmt::format("{}: {}", path, e.what()));
  }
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
                     "severity_sq", "link_collisions", "collision_time_s", "impact_speed_mps"});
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
  for (const char* key : {"collision_time_s", "impact_speed_mps"})
    if (!in.has(key))
      throw FieldError(in.field(key), where, fmt::format("{} is missing from the tally", in.field(key)));
  t.collision_time_s = histogram_from_json(in.at("collision_time_s"), where, in.field("collision_time_s"));
  t.impact_speed_mps = histogram_from_json(in.at("impact_speed_mps"), where, in.field("impact_speed_mps"));
  if (t.collision_time_s.width() != kCollisionTimeBin_s || t.impact_speed_mps.width() != kImpactSpeedBin_mps ||
      t.collision_time_s.origin() != 0 || t.impact_speed_mps.origin() != 0)
    throw FieldError("tally", where, "the tally's histograms have other bins than this tool's");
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
  if (t.collision_time_s.count() != link_sum || t.impact_speed_mps.count() != link_sum)
    inconsistent(fmt::format("the histograms hold {} and {} collisions, the links {}",
                             t.collision_time_s.count(), t.impact_speed_mps.count(), link_sum));
  if (t.collisions_sq < t.collisions)
    inconsistent(
        fmt::format("collisions_sq = {} < collisions = {}", t.collisions_sq, t.collisions));
  return t;
}

}  // namespace platoon
