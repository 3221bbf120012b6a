#include "sweep/spec/search_spec.h"

#include <fmt/format.h>

#include "io/field_registry.h"
#include "io/json_fields.h"
#include "model/validate.h"
#include "sweep/cache/cache_layout.h"
#include "sweep/spec/json_path.h"

namespace platoon {

const char* search_want_name(SearchWant w) {
  return w == SearchWant::smallest ? "smallest" : "largest";
}

namespace {

SearchSpec search_from_json(const nlohmann::json& j, const std::string& where,
                            const std::string& origin,
                            const std::optional<ThresholdSpec>& sweep_threshold) {
  JsonObjectReader in(j, where, origin);
  in.reject_unknown({"name", "field", "values", "want", "threshold"});
  SearchSpec s;
  s.origin = origin;
  if (!in.has("field"))
    throw FieldError(
        in.field("field"), where,
        fmt::format("{}.field is missing: the field searched (e.g. \"d\" or \"hw\")", origin));
  if (!in.at("field").is_string())
    in.type_error("field", in.at("field"), "a field name (a string such as \"d\" or \"hw\")");
  s.field = in.at("field").get<std::string>();
  if (!in.has("values") || !in.at("values").is_array() || in.at("values").empty())
    throw FieldError(in.field("values"), where,
                     fmt::format("{}.values: expected the search grid, a non-empty list of "
                                 "strictly increasing numbers",
                                 origin));
  const nlohmann::json& values = in.at("values");
  for (std::size_t i = 0; i < values.size(); ++i) {
    s.grid.push_back(json_number(values[i], where, fmt::format("{}.values[{}]", origin, i)));
    if (i > 0 && !(s.grid[i - 1] < s.grid[i]))
      throw FieldError(fmt::format("{}.values[{}]", origin, i), where,
                       fmt::format("{}.values[{}] = {} after {}: a search grid must be strictly "
                                   "increasing (bisection assumes the claim changes once along "
                                   "it)",
                                   origin, i, s.grid[i], s.grid[i - 1]));
  }
  if (in.has("want"))
    s.want = in.read_choice("want", {"smallest", "largest"}) == 0 ? SearchWant::smallest
                                                                  : SearchWant::largest;
  if (in.has("threshold")) {
    try {
      s.threshold = threshold_from_json(in.at("threshold"), where);
    } catch (const FieldError& e) {
      throw FieldError(origin + "." + e.field(), where, origin + "." + e.detail());
    }
  } else if (sweep_threshold) {
    s.threshold = *sweep_threshold;
  } else {
    throw FieldError(in.field("threshold"), where,
                     fmt::format("{}.threshold is missing: each probe of a search is a threshold "
                                 "test (e.g. {{\"at_most\": 0.01}}); give it here or as the "
                                 "sweep's \"threshold\"",
                                 origin));
  }
  if (s.threshold.max_samples % kBlockSamples != 0)
    throw FieldError(
        origin + ".threshold.max_samples", where,
        fmt::format("{}.threshold.max_samples = {}: a search's cap must be a whole number of "
                    "blocks ({} samples), since probes of several targets share blocks",
                    origin, s.threshold.max_samples, kBlockSamples));
  in.read("name", s.name);
  if (s.name.empty())
    s.name = fmt::format("{} {} with P {} {:g}", search_want_name(s.want), s.field,
                         s.threshold.side == ThresholdSide::at_most ? "<=" : ">=", s.threshold.p0);
  return s;
}

}  // namespace

std::vector<SearchSpec> searches_from_json(const nlohmann::json& j, const std::string& where,
                                           const std::optional<ThresholdSpec>& sweep_threshold) {
  std::vector<SearchSpec> out;
  if (!j.is_array()) {
    out.push_back(search_from_json(j, where, "search", sweep_threshold));
    return out;
  }
  if (j.empty())
    throw FieldError("search", where,
                     "search = []: expected a search {\"field\", \"values\", ...} or a non-empty "
                     "list of them");
  for (std::size_t k = 0; k < j.size(); ++k) {
    out.push_back(search_from_json(j[k], where, fmt::format("search[{}]", k), sweep_threshold));
    for (std::size_t i = 0; i + 1 < out.size(); ++i)
      if (out[i].name == out.back().name)
        throw FieldError(
            out.back().origin + ".name", where,
            fmt::format("{} and {} have the same name \"{}\": name them apart (\"name\")",
                        out[i].origin, out.back().origin, text_excerpt(out[i].name)));
  }
  return out;
}

void check_search_field(const SearchSpec& s, const nlohmann::json& base, const std::string& where) {
  check_search_field(s.field, base, where, s.origin + ".field");
}

void check_search_field(const std::string& field, const nlohmann::json& base,
                        const std::string& where, const std::string& key) {
  if (field == "D0" || field == "samples" || field == "seed")
    throw FieldError(key, where,
                     fmt::format("{} = \"{}\" cannot be searched: a search runs at every D0 of "
                                 "the sweep, with the sweep's seed, n chosen by its threshold",
                                 key, field));
  const nlohmann::json* v = find_path(base, field);
  if (!v && find_field(field))
    throw FieldError(key, where,
                     fmt::format("{} = \"{}\" is not part of the base experiment as it stands "
                                 "(a field of another mode: pmf.sigma, say, needs pmf.shape = "
                                 "\"normal\"); set that mode in base",
                                 key, text_excerpt(field)));
  if (!v)
    throw FieldError(key, where,
                     fmt::format("{} = \"{}\" is not a field of the experiment; fields are "
                                 "dotted paths such as d, hw, ka, comms.beacon",
                                 key, text_excerpt(field)));
  if (!v->is_number())
    throw FieldError(key, where,
                     fmt::format("{} = \"{}\" is not a number of the experiment (it is {}): a "
                                 "search bisects a numeric grid",
                                 key, text_excerpt(field), json_excerpt(*v)));
}

nlohmann::json search_to_json(const SearchSpec& s) {
  return {{"name", s.name},
          {"field", s.field},
          {"grid", s.grid},
          {"want", search_want_name(s.want)},
          {"threshold", threshold_to_json(s.threshold)}};
}

}  // namespace platoon
