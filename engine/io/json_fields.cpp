#include "io/json_fields.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>

namespace platoon {

std::size_t edit_distance(const std::string& a, const std::string& b) {
  // Optimal string alignment: insertions, deletions, substitutions and adjacent transpositions
  // ("tua" -> "tau") each cost 1.
  const auto same = [&](std::size_t i, std::size_t j) {
    return std::tolower(static_cast<unsigned char>(a[i])) ==
           std::tolower(static_cast<unsigned char>(b[j]));
  };
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i)
    for (std::size_t j = 1; j <= b.size(); ++j) {
      d[i][j] = std::min(
          {d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (same(i - 1, j - 1) ? 0 : 1)});
      if (i > 1 && j > 1 && same(i - 1, j - 2) && same(i - 2, j - 1))
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[a.size()][b.size()];
}

namespace {

//! A name without its leading dashes ("--pmf-sigma" -> "pmf-sigma").
std::string undashed(const std::string& s) {
  const std::size_t b = s.find_first_not_of('-');
  return b == std::string::npos ? std::string() : s.substr(b);
}

//! The name and its tails after each '.' or '-' ("pmf-sigma" -> "sigma"; "comms.mean_loss" ->
//! "mean_loss"): what a user who remembers a field's last component types.
std::vector<std::string> name_tails(const std::string& name) {
  std::vector<std::string> out = {name};
  for (std::size_t i = 0; i < name.size(); ++i)
    if ((name[i] == '.' || name[i] == '-') && i + 1 < name.size())
      out.push_back(name.substr(i + 1));
  return out;
}

}  // namespace

std::string nearest_key(const std::string& key, const std::vector<std::string>& candidates) {
  const auto lower = [](std::string s) {
    for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
  };
  // A candidate that the key begins ("gilbert" -> "gilbert_elliott") is what was meant.
  std::string best;
  if (!key.empty())
    for (const auto& c : candidates)
      if (lower(c).rfind(lower(key), 0) == 0 && (best.empty() || c.size() < best.size())) best = c;
  if (!best.empty()) return best;
  // Else the nearest by edit distance to the whole name or to one of its last components
  // ("--sigma" -> "--pmf-sigma", "sigma" -> "pmf.sigma"); a tie goes to the nearer whole name,
  // then to the first listed.
  const std::string k = undashed(key);
  std::size_t best_d = std::numeric_limits<std::size_t>::max(), best_whole = best_d;
  for (const auto& c : candidates) {
    const std::string name = undashed(c);
    const std::size_t whole = edit_distance(k, name);
    std::size_t d = whole;
    for (const std::string& tail : name_tails(name)) d = std::min(d, edit_distance(k, tail));
    if (d < best_d || (d == best_d && whole < best_whole)) best_d = d, best_whole = whole, best = c;
  }
  return best;
}

std::string json_excerpt(const nlohmann::json& v) {
  std::string s = v.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  if (s.size() > kExcerptChars) s = s.substr(0, kExcerptChars - 3) + "...";
  return s;
}

std::string text_excerpt(const std::string& s) {
  if (s.size() <= kExcerptChars) return s;
  std::size_t cut = kExcerptChars - 3;
  while (cut > 0 && (static_cast<unsigned char>(s[cut]) & 0xC0) == 0x80) --cut;  // mid-character
  return fmt::format("{}... ({} characters)", s.substr(0, cut), s.size());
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

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

std::string power_of_two_phrase(std::uint64_t x) {
  for (int k = 20; k < 64; ++k) {
    const std::uint64_t p = std::uint64_t{1} << k;
    if (x == p) return fmt::format("2^{}", k);
    if (x == p - 1) return fmt::format("2^{}-1", k);
  }
  if (x == std::numeric_limits<std::uint64_t>::max()) return "2^64-1";
  return std::to_string(x);
}

[[noreturn]] void range_fail(const std::string& where, const std::string& field,
                             const nlohmann::json& v, const std::string& allowed,
                             const char* what) {
  throw FieldError(field, where,
                   fmt::format("{} = {} {}: expected {}", field, json_excerpt(v), what, allowed));
}

}  // namespace

std::string integer_range_phrase(std::int64_t lo, std::uint64_t hi) {
  const std::string l =
      lo < 0 && lo == std::numeric_limits<std::int64_t>::min()
          ? "-2^63"
          : (lo >= 0 ? power_of_two_phrase(static_cast<std::uint64_t>(lo)) : std::to_string(lo));
  return fmt::format("{}..{}", l, power_of_two_phrase(hi));
}

void json_type_error(const std::string& where, const std::string& field, const nlohmann::json& v,
                     const std::string& expected) {
  throw FieldError(field, where,
                   fmt::format("{} = {} has the wrong type ({}): expected {}", field,
                               json_excerpt(v), json_type_phrase(v), expected));
}

double json_number(const nlohmann::json& v, const std::string& where, const std::string& field) {
  if (!v.is_number()) json_type_error(where, field, v, "a number");
  const double x = v.get<double>();
  return x == 0 ? 0.0 : x;  // -0.0 reads as 0: one experiment, one id
}

std::int64_t json_integer(const nlohmann::json& v, const std::string& where,
                          const std::string& field, std::int64_t lo, std::int64_t hi) {
  const std::string allowed =
      "an integer in " +
      integer_range_phrase(lo, static_cast<std::uint64_t>(std::max<std::int64_t>(hi, 0)));
  if (!v.is_number()) json_type_error(where, field, v, allowed);
  if (v.is_number_unsigned()) {
    // nlohmann reads every non-negative integer as unsigned: both bounds apply to it (the lower
    // one was missed here once, so 0 passed as pilot_rounds in 1..50).
    const auto u = v.get<std::uint64_t>();
    if (hi < 0 || u > static_cast<std::uint64_t>(hi) ||
        (lo > 0 && u < static_cast<std::uint64_t>(lo)))
      range_fail(where, field, v, allowed, "is out of range");
    return static_cast<std::int64_t>(u);
  }
  if (v.is_number_integer()) {
    const auto x = v.get<std::int64_t>();
    if (x < lo || x > hi) range_fail(where, field, v, allowed, "is out of range");
    return x;
  }
  const double d = v.get<double>();
  if (!(d == std::floor(d))) range_fail(where, field, v, allowed, "is not a whole number");
  // Compare as doubles first: 2^63 and above do not convert to int64.
  if (!(d >= static_cast<double>(lo) && d <= static_cast<double>(hi)) || d >= 0x1.0p63)
    range_fail(where, field, v, allowed, "is out of range");
  const auto x = static_cast<std::int64_t>(d);
  if (x < lo || x > hi) range_fail(where, field, v, allowed, "is out of range");
  return x;
}

std::uint64_t json_unsigned(const nlohmann::json& v, const std::string& where,
                            const std::string& field, std::uint64_t lo, std::uint64_t hi) {
  const std::string allowed =
      "an integer in " + integer_range_phrase(static_cast<std::int64_t>(lo), hi);
  if (!v.is_number()) json_type_error(where, field, v, allowed);
  std::uint64_t u = 0;
  if (v.is_number_unsigned()) {
    u = v.get<std::uint64_t>();
  } else if (v.is_number_integer()) {
    const auto x = v.get<std::int64_t>();
    if (x < 0) range_fail(where, field, v, allowed, "is out of range");
    u = static_cast<std::uint64_t>(x);
  } else {
    const double d = v.get<double>();
    if (!(d == std::floor(d))) range_fail(where, field, v, allowed, "is not a whole number");
    if (!(d >= 0 && d < 0x1.0p64)) range_fail(where, field, v, allowed, "is out of range");
    u = static_cast<std::uint64_t>(d);
  }
  if (u < lo || u > hi) range_fail(where, field, v, allowed, "is out of range");
  return u;
}

int json_choice(const nlohmann::json& v, const std::string& where, const std::string& field,
                const std::vector<std::string>& allowed) {
  std::string quoted;
  for (const auto& a : allowed) quoted += (quoted.empty() ? "\"" : " | \"") + a + "\"";
  if (!v.is_string()) json_type_error(where, field, v, "one of " + quoted);
  const auto s = v.get<std::string>();
  for (std::size_t i = 0; i < allowed.size(); ++i)
    if (s == allowed[i]) return static_cast<int>(i);
  throw FieldError(
      field, where,
      fmt::format("{} = {} is not allowed: expected one of {} (did you mean \"{}\"?)",
                  text_excerpt(field), json_excerpt(v), quoted, nearest_key(s, allowed)));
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

void JsonObjectReader::reject_unknown(const std::vector<std::string>& known,
                                      const std::vector<std::string>& elsewhere) const {
  for (const auto& [key, value] : j_.items()) {
    if (std::find(known.begin(), known.end(), key) != known.end()) continue;
    std::vector<std::string> candidates = known;
    candidates.insert(candidates.end(), elsewhere.begin(), elsewhere.end());
    const std::string near = nearest_key(key, candidates);
    const bool here = std::find(known.begin(), known.end(), near) != known.end();
    throw FieldError(field(key), where_,
                     fmt::format("unknown key \"{}\" (did you mean \"{}\"?); allowed keys{}: {}",
                                 text_excerpt(field(key)), here ? field(near) : near,
                                 path_.empty() ? "" : " in " + path_, join(known)));
  }
}

void JsonObjectReader::type_error(const std::string& key, const nlohmann::json& v,
                                  const std::string& expected) const {
  json_type_error(where_, field(key), v, expected);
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
  if (has(key))
    out = json_unsigned(at(key), where_, field(key), 0, std::numeric_limits<std::uint64_t>::max());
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
  return json_choice(at(key), where_, field(key), allowed);
}

}  // namespace platoon
