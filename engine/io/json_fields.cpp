#include "io/json_fields.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>

namespace platoon {

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                        std::tolower(static_cast<unsigned char>(b[j - 1]));
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (same ? 0 : 1)});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string nearest_key(const std::string& key, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(key, c);
    if (d < best_d) best_d = d, best = c;
  }
  return best;
}

std::string json_excerpt(const nlohmann::json& v) {
  std::string s = v.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

std::string json_type_phrase(const nlohmann::json& v) {
  switch (v.type()) {
    case nlohmann::json::value_t::null:
      return "null";
    case nlohmann::json::value_t::object:
      return "an object";
    case nlohmann::json::value_t::array:
      return "a list";
    case nlohmann::json::value_t::string:
      return "a string";
    case nlohmann::json::value_t::boolean:
      return "a boolean";
    case nlohmann::json::value_t::number_integer:
    case nlohmann::json::value_t::number_unsigned:
      return "an integer";
    case nlohmann::json::value_t::number_float:
      return "a number";
    default:
      return "an unsupported value";
  }
}

namespace {

[[noreturn]] void type_fail(const std::string& where, const std::string& field,
                            const nlohmann::json& v, const std::string& expected) {
  throw FieldError(field, where,
                   fmt::format("{} = {} has the wrong type ({}): expected {}", field,
                               json_excerpt(v), json_type_phrase(v), expected));
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

}  // namespace

double json_number(const nlohmann::json& v, const std::string& where, const std::string& field) {
  if (!v.is_number()) type_fail(where, field, v, "a number");
  return v.get<double>();
}

std::int64_t json_integer(const nlohmann::json& v, const std::string& where,
                          const std::string& field, std::int64_t lo, std::int64_t hi) {
  const std::string allowed = fmt::format("an integer in {}..{}", lo, hi);
  if (v.is_number_unsigned()) {
    const auto u = v.get<std::uint64_t>();
    if (u > static_cast<std::uint64_t>(hi))
      throw FieldError(field, where,
                       fmt::format("{} = {} is out of range: expected {}", field, u, allowed));
    return static_cast<std::int64_t>(u);
  }
  std::int64_t x = 0;
  if (v.is_number_integer()) {
    x = v.get<std::int64_t>();
  } else if (v.is_number_float()) {
    const double d = v.get<double>();
    if (!(d == std::floor(d)) || !(std::abs(d) < 0x1.0p62))
      throw FieldError(field, where,
                       fmt::format("{} = {} is not a whole number: expected {}", field,
                                   json_excerpt(v), allowed));
    x = static_cast<std::int64_t>(d);
  } else {
    type_fail(where, field, v, allowed);
  }
  if (x < lo || x > hi)
    throw FieldError(field, where,
                     fmt::format("{} = {} is out of range: expected {}", field, x, allowed));
  return x;
}

JsonObjectReader::JsonObjectReader(const nlohmann::json& j, std::string where, std::string path)
    : j_(j), where_(std::move(where)), path_(std::move(path)) {
  if (!j_.is_object()) {
    const std::string f = path_.empty() ? "(top level)" : path_;
    throw FieldError(path_, where_,
                     fmt::format("{} = {} has the wrong type ({}): expected an object {{...}}", f,
                                 json_excerpt(j_), json_type_phrase(j_)));
  }
}

void JsonObjectReader::reject_unknown(const std::vector<std::string>& known) const {
  for (const auto& [key, value] : j_.items()) {
    if (std::find(known.begin(), known.end(), key) != known.end()) continue;
    const std::string near = nearest_key(key, known);
    throw FieldError(
        field(key), where_,
        fmt::format("unknown key \"{}\" (did you mean \"{}\"?); allowed keys{}: {}", field(key),
                    field(near), path_.empty() ? "" : " in " + path_, join(known)));
  }
}

void JsonObjectReader::type_error(const std::string& key, const nlohmann::json& v,
                                  const std::string& expected) const {
  type_fail(where_, field(key), v, expected);
}

void JsonObjectReader::read(const std::string& key, double& out) const {
  if (has(key)) out = json_number(at(key), where_, field(key));
}

void JsonObjectReader::read(const std::string& key, bool& out) const {
  if (!has(key)) return;
  if (!at(key).is_boolean()) type_error(key, at(key), "true or false");
  out = at(key).get<bool>();
}

void JsonObjectReader::read(const std::string& key, int& out) const {
  if (has(key))
    out =
        static_cast<int>(json_integer(at(key), where_, field(key), std::numeric_limits<int>::min(),
                                      std::numeric_limits<int>::max()));
}

void JsonObjectReader::read(const std::string& key, std::int64_t& out) const {
  if (has(key))
    out = json_integer(at(key), where_, field(key), std::numeric_limits<std::int64_t>::min(),
                       std::numeric_limits<std::int64_t>::max());
}

void JsonObjectReader::read(const std::string& key, std::uint64_t& out) const {
  if (!has(key)) return;
  const auto& v = at(key);
  if (v.is_number_unsigned()) {
    out = v.get<std::uint64_t>();
  } else {
    out = static_cast<std::uint64_t>(
        json_integer(v, where_, field(key), 0, std::numeric_limits<std::int64_t>::max()));
  }
}

void JsonObjectReader::read(const std::string& key, std::string& out) const {
  if (!has(key)) return;
  if (!at(key).is_string()) type_error(key, at(key), "a string");
  out = at(key).get<std::string>();
}

void JsonObjectReader::read(const std::string& key, std::vector<double>& out,
                            bool allow_scalar) const {
  if (!has(key)) return;
  const auto& v = at(key);
  if (allow_scalar && v.is_number()) {
    out = {v.get<double>()};
    return;
  }
  if (!v.is_array())
    type_error(key, v, allow_scalar ? "a number or a list of numbers" : "a list of numbers");
  std::vector<double> r;
  r.reserve(v.size());
  for (std::size_t i = 0; i < v.size(); ++i)
    r.push_back(json_number(v[i], where_, fmt::format("{}[{}]", field(key), i)));
  out = std::move(r);
}

int JsonObjectReader::read_choice(const std::string& key,
                                  const std::vector<std::string>& allowed) const {
  if (!has(key)) return -1;
  std::string quoted;
  for (const auto& a : allowed) quoted += (quoted.empty() ? "\"" : " | \"") + a + "\"";
  const auto& v = at(key);
  if (!v.is_string()) type_error(key, v, "one of " + quoted);
  const auto s = v.get<std::string>();
  for (std::size_t i = 0; i < allowed.size(); ++i)
    if (s == allowed[i]) return static_cast<int>(i);
  throw FieldError(
      field(key), where_,
      fmt::format("{} = \"{}\" is not allowed: expected one of {} (did you mean \"{}\"?)",
                  field(key), s, quoted, nearest_key(s, allowed)));
}

}  // namespace platoon
