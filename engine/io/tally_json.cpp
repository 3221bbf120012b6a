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
  if (t.weighted.on) j["weighted"] = weighted_tally_to_json(t.weighted);
  return j;
}

nlohmann::json weighted_tally_to_json(const WeightedTally& w) {
  nlohmann::json j;
  j["event_from"] = w.event_from;
  j["event_samples"] = w.event_samples;
  const std::pair<const char*, const WideSum*> sums[] = {
      {"weight", &w.weight},         {"weight_sq", &w.weight_sq},
      {"event", &w.event},           {"event_sq", &w.event_sq},
      {"collisions", &w.collisions}, {"collisions_sq", &w.collisions_sq},
      {"severity", &w.severity},     {"severity_sq", &w.severity_sq}};
  for (const auto& [key, sum] : sums) j[key] = sum->to_string();
  nlohmann::json link = nlohmann::json::array(), link_sq = nlohmann::json::array();
  for (std::size_t l = 0; l < w.link.size(); ++l) {
    link.push_back(w.link[l].to_string());
    link_sq.push_back(w.link_sq[l].to_string());
  }
  j["link"] = link;
  j["link_sq"] = link_sq;
  j["max_event_weight"] = w.max_event_weight;
  j["max_weight"] = w.max_weight;
  j["proposal"] = w.proposal;
  j["pilot_samples"] = w.pilot_samples;
  if (w.exact) j["exact"] = true;  // only where set: sampled tallies keep their bytes
  return j;
}

WeightedTally weighted_tally_from_json(const nlohmann::json& j, const std::string& where,
                                       std::size_t links) {
  JsonObjectReader in(j, where, "tally.weighted");
  static const char* kSums[] = {"weight", "event", "collisions", "severity",
                                "weight_sq", "event_sq", "collisions_sq", "severity_sq"};
  std::vector<std::string> known = {"event_from", "event_samples", "link", "link_sq",
                                    "max_event_weight", "max_weight", "proposal", "pilot_samples"};
  for (const char* k : kSums) known.push_back(k);
  std::vector<std::string> allowed = known;
  allowed.push_back("exact");  // optional: written only for an exact enumeration
  in.reject_unknown(allowed);
  for (const auto& k : known)
    if (!in.has(k))
      throw FieldError(in.field(k), where, fmt::format("{} is missing from the tally", in.field(k)));
  const auto wide = [&](const nlohmann::json& v, const std::string& field) {
    try {
      if (!v.is_string()) throw std::invalid_argument("not a string");
      return WideSum::from_string(v.get<std::string>());
    } catch (const std::invalid_argument& e) {
      throw FieldError(field, where, fmt::format("{} = {}: {}", field, json_excerpt(v), e.what()));
    }
  };
  WeightedTally w = WeightedTally::kept(
      static_cast<int>(links),
      static_cast<int>(json_integer(in.at("event_from"), where, in.field("event_from"), 1,
                                    std::numeric_limits<int>::max())));
  w.event_samples = json_integer(in.at("event_samples"), where, in.field("event_samples"), 0,
                                 std::numeric_limits<std::int64_t>::max());
  WideSum* sums[] = {&w.weight, &w.event, &w.collisions, &w.severity,
                     &w.weight_sq, &w.event_sq, &w.collisions_sq, &w.severity_sq};
  for (std::size_t k = 0; k < 8; ++k) *sums[k] = wide(in.at(kSums[k]), in.field(kSums[k]));
  for (const char* key : {"link", "link_sq"}) {
    const auto& v = in.at(key);
    if (!v.is_array() || v.size() != links)
      throw FieldError(in.field(key), where,
                       fmt::format("{} must list one sum per link ({})", in.field(key), links));
    for (std::size_t l = 0; l < links; ++l)
      (std::string(key) == "link" ? w.link : w.link_sq)[l] =
          wide(v[l], fmt::format("{}[{}]", in.field(key), l));
  }
  w.max_event_weight = json_number(in.at("max_event_weight"), where, in.field("max_event_weight"));
  w.max_weight = json_number(in.at("max_weight"), where, in.field("max_weight"));
  const auto& q = in.at("proposal");
  if (!q.is_array()) in.type_error("proposal", q, "a list of numbers");
  for (std::size_t k = 0; k < q.size(); ++k)
    w.proposal.push_back(json_number(q[k], where, fmt::format("{}[{}]", in.field("proposal"), k)));
  w.pilot_samples = json_integer(in.at("pilot_samples"), where, in.field("pilot_samples"), 0,
                                 std::numeric_limits<std::int64_t>::max());
  if (in.has("exact")) {
    const auto& x = in.at("exact");
    if (!x.is_boolean()) in.type_error("exact", x, "true or false");
    w.exact = x.get<bool>();
  }
  return w;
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
                     "severity_sq", "link_collisions", "collision_time_s", "impact_speed_mps",
                     "weighted"});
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
  if (in.has("weighted")) {
    t.weighted = weighted_tally_from_json(in.at("weighted"), where, links.size());
    if (t.weighted.event_samples > t.collided)
      inconsistent(fmt::format("weighted.event_samples = {} > collided = {}",
                               t.weighted.event_samples, t.collided));
  }
  return t;
}

}  // namespace platoon
