#pragma once
//! Strict reading of JSON objects for inputs: unknown keys (with the nearest known one suggested),
//! wrong types and out-of-range integers throw FieldError naming the field's dotted path, the value
//! and what is allowed. Shared by the experiment, pmf and sweep adapters.

#include <cstdint>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "model/validate.h"

namespace platoon {

//! Levenshtein distance (case-insensitive), for "did you mean" suggestions.
std::size_t edit_distance(const std::string& a, const std::string& b);
//! The shortest candidate that begins with `key`, else the nearest by edit distance to a
//! candidate or to one of its last components after a '.' or '-' ("--sigma" -> "--pmf-sigma",
//! "sigma" -> "pmf.sigma"), leading dashes aside (ties: the nearer whole name, then the first
//! listed).
std::string nearest_key(const std::string& key, const std::vector<std::string>& candidates);
//! A JSON value as it would appear in a message: short, one line.
std::string json_excerpt(const nlohmann::json& v);
//! Any text a user gave (a flag's value, a key, a name), as it may appear in a message: at most
//! kExcerptChars characters, longer text cut (at a UTF-8 boundary) with "..." and its length.
std::string text_excerpt(const std::string& s);
//! Most characters of a value echoed in a message.
inline constexpr std::size_t kExcerptChars = 60;
//! The JSON type's name in messages: "a number", "a string", "an object", ...
std::string json_type_phrase(const nlohmann::json& v);

//! Reads the members of one JSON object, each at most once, under a dotted path prefix.
class JsonObjectReader {
 public:
  //! Throws FieldError unless `j` is an object; `path` is "" at the top level, else e.g. "pmf".
  JsonObjectReader(const nlohmann::json& j, std::string where, std::string path);

  //! Throws FieldError for the first key not in `known`, suggesting the nearest known key, or
  //! the nearest of `elsewhere` (full dotted paths of the same document: "sigma" at the top level
  //! suggests "pmf.sigma") when that is nearer.
  void reject_unknown(const std::vector<std::string>& known,
                      const std::vector<std::string>& elsewhere = {}) const;
  bool has(const std::string& key) const { return j_.contains(key); }
  const nlohmann::json& at(const std::string& key) const { return j_.at(key); }
  //! "pmf.sigma" for key "sigma" under path "pmf".
  std::string field(const std::string& key) const {
    return path_.empty() ? key : path_ + "." + key;
  }
  const std::string& where() const { return where_; }

  //! Each reads the key into `out` if present (else leaves the default) and throws on a wrong type.
  void read(const std::string& key, double& out) const;
  void read(const std::string& key, bool& out) const;
  void read(const std::string& key, int& out) const;
  void read(const std::string& key, std::int64_t& out) const;
  //! Any value in 0..2^64-1 (2e19 and 1.8e19 count when whole).
  void read(const std::string& key, std::uint64_t& out) const;
  void read(const std::string& key, std::string& out) const;
  //! A list of numbers; with `allow_scalar` a single number reads as a list of one.
  void read(const std::string& key, std::vector<double>& out, bool allow_scalar = false) const;
  //! A string among `allowed`; returns its index or -1 if absent.
  int read_choice(const std::string& key, const std::vector<std::string>& allowed) const;

  //! Throws FieldError "<field> = <value>: expected <expected>".
  [[noreturn]] void type_error(const std::string& key, const nlohmann::json& v,
                               const std::string& expected) const;

 private:
  const nlohmann::json& j_;
  std::string where_, path_;
};

//! "1..2^40", "0..2^64-1", "1..100000": an integer range as every message states it.
std::string integer_range_phrase(std::int64_t lo, std::uint64_t hi);

//! Throws FieldError "<field> = <value> has the wrong type (<type>): expected <expected>".
[[noreturn]] void json_type_error(const std::string& where, const std::string& field,
                                  const nlohmann::json& v, const std::string& expected);
//! A number read as a double (integers too), -0.0 read as 0; throws FieldError otherwise.
double json_number(const nlohmann::json& v, const std::string& where, const std::string& field);
//! An integral number (1e6 and 3.0 count) in [lo, hi]; throws FieldError stating that range
//! otherwise (for a non-whole number too).
std::int64_t json_integer(const nlohmann::json& v, const std::string& where,
                          const std::string& field, std::int64_t lo, std::int64_t hi);
//! The same for unsigned integers: [lo, hi] may reach 2^64-1 (a seed).
std::uint64_t json_unsigned(const nlohmann::json& v, const std::string& where,
                            const std::string& field, std::uint64_t lo, std::uint64_t hi);
//! A string among `allowed`: its index; throws FieldError naming the choices and the nearest one.
int json_choice(const nlohmann::json& v, const std::string& where, const std::string& field,
                const std::vector<std::string>& allowed);

}  // namespace platoon
