#include "cli/flag_parse.h"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "io/json_fields.h"
#include "model/validate.h"

namespace platoon::cli {

namespace {

__extension__ typedef unsigned __int128 U128;
__extension__ typedef __int128 I128;

//! A flag's value as a message shows it: cut to an excerpt (text_excerpt), quoted when it is
//! empty or holds spaces or control characters.
std::string shown(const std::string& value) {
  const std::string v = text_excerpt(value);
  bool plain = !v.empty();
  for (const char c : v)
    if (c == ' ' || c == '\t' || c == '\n' || c == '"' || static_cast<unsigned char>(c) < 0x20)
      plain = false;
  if (plain) return v;
  std::string q = "\"";
  for (const char c : v) {
    if (c == '"' || c == '\\') q += '\\';
    if (static_cast<unsigned char>(c) < 0x20)
      q += fmt::format("\\x{:02x}", static_cast<unsigned char>(c));
    else
      q += c;
  }
  return q + "\"";
}

bool digit(char c) {
  return c >= '0' && c <= '9';
}

//! The parts of a JSON number: [-] int [. frac] [e|E [+|-] exp]; false when the text is not one.
struct NumberParts {
  bool negative = false;
  std::string int_digits, frac_digits, exp_digits;
  bool exp_negative = false;
};

bool split_number(const std::string& t, NumberParts& p) {
  std::size_t i = 0;
  const std::size_t n = t.size();
  if (i < n && t[i] == '-') p.negative = true, ++i;
  if (i >= n || !digit(t[i])) return false;
  if (t[i] == '0') {
    p.int_digits = "0", ++i;
  } else {
    while (i < n && digit(t[i])) p.int_digits += t[i++];
  }
  if (i < n && t[i] == '.') {
    ++i;
    if (i >= n || !digit(t[i])) return false;
    while (i < n && digit(t[i])) p.frac_digits += t[i++];
  }
  if (i < n && (t[i] == 'e' || t[i] == 'E')) {
    ++i;
    if (i < n && (t[i] == '+' || t[i] == '-')) p.exp_negative = t[i++] == '-';
    if (i >= n || !digit(t[i])) return false;
    while (i < n && digit(t[i])) p.exp_digits += t[i++];
  }
  return i == n;
}

const char* kNumberSyntax =
    "expected a decimal number such as 0.5, -2 or 1e-3 (JSON number syntax: no hex, no leading "
    "'+' or '.', no spaces)";

//! The exact integer a JSON number denotes, or false when it is not whole or is beyond 2^64.
bool exact_integer(const NumberParts& p, U128& magnitude) {
  long long exp = 0;
  if (p.exp_digits.size() > 6) {  // |exponent| >= 10^6: either 0.000...0 (not whole) or huge
    const bool all_zero = p.int_digits.find_first_not_of('0') == std::string::npos &&
                          p.frac_digits.find_first_not_of('0') == std::string::npos;
    if (all_zero) return magnitude = 0, true;
    return false;
  }
  if (!p.exp_digits.empty()) exp = std::stoll(p.exp_digits);
  if (p.exp_negative) exp = -exp;
  std::string digits = p.int_digits + p.frac_digits;
  long long shift = exp - static_cast<long long>(p.frac_digits.size());
  if (shift < 0) {
    const std::size_t drop = static_cast<std::size_t>(-shift);
    const std::size_t keep = digits.size() > drop ? digits.size() - drop : 0;
    if (digits.find_first_not_of('0', keep) != std::string::npos) return false;  // not whole
    digits = digits.substr(0, keep);
    shift = 0;
  }
  const std::size_t first = digits.find_first_not_of('0');
  digits = first == std::string::npos ? "" : digits.substr(first);
  if (digits.empty()) return magnitude = 0, true;
  if (digits.size() + static_cast<std::size_t>(shift) > 21) return false;  // beyond 2^64 anyway
  digits.append(static_cast<std::size_t>(shift), '0');
  U128 m = 0;
  for (const char c : digits) m = m * 10 + static_cast<unsigned>(c - '0');
  magnitude = m;
  return true;
}

//! Parses an integer flag into a sign and magnitude, reporting syntax and wholeness.
void integer_parts(const std::string& flag, const std::string& text, const std::string& allowed,
                   bool& negative, U128& magnitude, bool& too_big) {
  NumberParts p;
  if (!split_number(text, p)) flag_error(flag, text, "expected " + allowed);
  negative = p.negative;
  too_big = false;
  if (!exact_integer(p, magnitude)) {
    // Not whole, or too large to hold: tell which.
    const double x = std::strtod(text.c_str(), nullptr);
    if (std::isfinite(x) && std::abs(x) < 0x1.0p64 && x != std::floor(x))
      flag_error(flag, text, "not a whole number: expected " + allowed);
    too_big = true;
  }
  if (magnitude == 0) negative = false;
}

}  // namespace

void flag_error(const std::string& flag, const std::string& value, const std::string& allowed) {
  throw FieldError(flag, kCommandLine,
                   fmt::format("--{} = {} is not allowed: {}", flag, shown(value), allowed));
}

double parse_number_flag(const std::string& flag, const std::string& text) {
  NumberParts p;
  if (text.empty()) flag_error(flag, text, "an empty value: " + std::string(kNumberSyntax));
  if (!split_number(text, p)) flag_error(flag, text, kNumberSyntax);
  errno = 0;
  const double x = std::strtod(text.c_str(), nullptr);
  if (!std::isfinite(x))
    flag_error(flag, text,
               fmt::format("out of range: a number must be finite (at most {:g} in magnitude)",
                           std::numeric_limits<double>::max()));
  return x == 0 ? 0.0 : x;  // -0 reads as 0
}

std::int64_t parse_integer_flag(const std::string& flag, const std::string& text, std::int64_t lo,
                                std::int64_t hi) {
  const std::string allowed =
      "an integer in " +
      integer_range_phrase(lo, static_cast<std::uint64_t>(std::max<std::int64_t>(hi, 0)));
  if (text.empty()) flag_error(flag, text, "an empty value: expected " + allowed);
  bool negative = false, too_big = false;
  U128 m = 0;
  integer_parts(flag, text, allowed, negative, m, too_big);
  if (too_big || m > (U128{1} << 63)) flag_error(flag, text, "out of range: expected " + allowed);
  const I128 v = negative ? -static_cast<I128>(m) : static_cast<I128>(m);
  if (v < lo || v > hi) flag_error(flag, text, "out of range: expected " + allowed);
  return static_cast<std::int64_t>(v);
}

std::uint64_t parse_unsigned_flag(const std::string& flag, const std::string& text,
                                  std::uint64_t lo, std::uint64_t hi) {
  const std::string allowed =
      "an integer in " + integer_range_phrase(static_cast<std::int64_t>(lo), hi);
  if (text.empty()) flag_error(flag, text, "an empty value: expected " + allowed);
  bool negative = false, too_big = false;
  U128 m = 0;
  integer_parts(flag, text, allowed, negative, m, too_big);
  if (too_big || negative || m < lo || m > hi)
    flag_error(flag, text, "out of range: expected " + allowed);
  return static_cast<std::uint64_t>(m);
}

int parse_choice_flag(const std::string& flag, const std::string& text,
                      const std::vector<std::string>& allowed) {
  for (std::size_t i = 0; i < allowed.size(); ++i)
    if (text == allowed[i]) return static_cast<int>(i);
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : " | ") + a;
  flag_error(flag, text,
             fmt::format("expected {} (did you mean {}?)", list, nearest_key(text, allowed)));
}

std::vector<std::string> split_list_flag(const std::string& flag, const std::string& text) {
  if (text.empty())
    flag_error(flag, text, "an empty value: expected a comma-separated list such as 5,6.5");
  std::vector<std::string> items;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = text.find(',', start);
    items.push_back(
        text.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (items.back().empty())
      flag_error(flag, text,
                 fmt::format("item {} is empty: expected a comma-separated list such as 5,6.5 "
                             "(one value, no empty items)",
                             items.size()));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return items;
}

const std::string* single_flag_value(const CLI::Option* opt, const std::string& flag) {
  if (opt == nullptr || opt->count() == 0) return nullptr;
  const auto& r = opt->results();
  if (r.size() > 1)
    throw FieldError(flag, kCommandLine,
                     fmt::format("--{} is given {} times ({}): give it once (a list is one "
                                 "comma-separated value, e.g. --D0 5,6)",
                                 flag, r.size(), shown(r[0]) + ", " + shown(r[1])));
  return &r[0];
}

bool switch_given(const CLI::Option* opt, const std::string& flag) {
  if (opt == nullptr || opt->count() == 0) return false;
  const auto& r = opt->results();
  if (r.size() > 1)
    throw FieldError(flag, kCommandLine,
                     fmt::format("--{} is given {} times: give it once", flag, r.size()));
  if (!r[0].empty() && r[0] != "true")
    throw FieldError(flag, kCommandLine,
                     fmt::format("--{} = {} is not allowed: --{} is a switch, given without a "
                                 "value (leave it out for false)",
                                 flag, shown(r[0]), flag));
  return true;
}

void reject_extras(const CLI::App& cmd) {
  const std::vector<std::string> rest = cmd.remaining();
  if (rest.empty()) return;
  const std::string& a = rest.front();
  if (a.rfind("-", 0) == 0 && a.size() > 1) {
    std::vector<std::string> names;
    for (const CLI::Option* o : cmd.get_options())
      for (const auto& n : o->get_lnames()) names.push_back("--" + n);
    const std::string bare = a.substr(0, a.find('='));
    throw FieldError(
        bare, kCommandLine,
        fmt::format("{}: unknown flag {} (did you mean {}?); see {} --help", cmd.get_name(),
                    shown(bare), nearest_key(bare, names), cmd.get_name()));
  }
  throw FieldError("", kCommandLine,
                   fmt::format("{}: unexpected argument {}: a flag takes one value, and a list "
                               "is one comma-separated value (e.g. --D0 5,6)",
                               cmd.get_name(), shown(a)));
}

}  // namespace platoon::cli
