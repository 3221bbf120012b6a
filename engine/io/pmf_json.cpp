#include "io/pmf_json.h"

#include <fmt/format.h>

#include <algorithm>

#include "io/json_fields.h"

namespace platoon {

namespace {

const std::vector<std::string> kShapes = {"table", "normal", "uniform"};

std::vector<std::string> keys_of(PmfSpec::Shape shape) {
  switch (shape) {
    case PmfSpec::Shape::table:
      return {"shape", "values", "probabilities"};
    case PmfSpec::Shape::normal:
      return {"shape", "lower", "upper", "count", "mean", "sigma"};
    case PmfSpec::Shape::uniform:
      return {"shape", "lower", "upper", "count"};
  }
  return {};
}

}  // namespace

PmfSpec pmf_from_json(const nlohmann::json& j, const std::string& where, const std::string& path,
                      const PmfSpec& base) {
  JsonObjectReader in(j, where, path);
  PmfSpec p = base;
  const int shape = in.read_choice("shape", kShapes);
  if (shape >= 0) p.shape = static_cast<PmfSpec::Shape>(shape);
  static_assert(static_cast<int>(PmfSpec::Shape::table) == 0 &&
                static_cast<int>(PmfSpec::Shape::normal) == 1 &&
                static_cast<int>(PmfSpec::Shape::uniform) == 2);
  const auto used = keys_of(p.shape);
  for (const auto& [key, value] : j.items()) {
    if (std::find(used.begin(), used.end(), key) != used.end()) continue;
    const std::vector<std::string> all = {"shape", "values", "probabilities", "lower",
                                          "upper", "count",  "mean",          "sigma"};
    if (std::find(all.begin(), all.end(), key) != all.end()) {
      std::string list;
      for (const auto& k : used) list += (list.empty() ? "" : ", ") + k;
      throw FieldError(in.field(key), where,
                       fmt::format("{} is not used by pmf shape \"{}\": that shape takes {}",
                                   in.field(key), shape_name(p.shape), list));
    }
  }
  in.reject_unknown(used);
  in.read("values", p.values_mps2);
  in.read("probabilities", p.probabilities);
  in.read("lower", p.lower_mps2);
  in.read("upper", p.upper_mps2);
  in.read("count", p.count);
  in.read("mean", p.mean_mps2);
  in.read("sigma", p.sigma_mps2);
  return p;
}

nlohmann::json pmf_to_json(const PmfSpec& p) {
  nlohmann::json j;
  j["shape"] = shape_name(p.shape);
  if (p.shape == PmfSpec::Shape::table) {
    j["values"] = p.values_mps2;
    j["probabilities"] = p.probabilities;
  } else {
    j["lower"] = p.lower_mps2;
    j["upper"] = p.upper_mps2;
    j["count"] = p.count;
    if (p.shape == PmfSpec::Shape::normal) {
      j["mean"] = p.mean_mps2;
      j["sigma"] = p.sigma_mps2;
    }
  }
  return j;
}

}  // namespace platoon
