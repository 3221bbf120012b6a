#pragma once
//! The one rule for the values of every flag of every subcommand (issue 9):
//! - numbers are decimal in JSON-number syntax (`0.5`, `-1`, `2e-3`): no hex, no leading '+' or
//!   '.', no surrounding spaces, nothing after the number, no empty value; they must be finite;
//!   -0 reads as 0;
//! - integers are decimal digits, or scientific notation whose value is whole (`2e4`), inside the
//!   range each flag states;
//! - a list is one value, its items separated by commas, none empty (`--D0 5,6.5,7`);
//! - a choice is one of the names listed (exactly);
//! - a boolean is a switch (`--leader-lag`), given without a value;
//! - a flag may be given once.
//! Every violation throws FieldError "--<flag> = <value> is not allowed: <what is allowed>"
//! (exit status 2), naming the flag.

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>
#include <vector>

namespace platoon::cli {

//! Where flag values come from, in errors.
inline constexpr const char* kCommandLine = "command line";

//! Throws FieldError "--<flag> = <value> is not allowed: <allowed>" (the value quoted when it is
//! empty or holds spaces).
[[noreturn]] void flag_error(const std::string& flag, const std::string& value,
                             const std::string& allowed);

//! A number in JSON-number syntax, finite.
double parse_number_flag(const std::string& flag, const std::string& text);
//! An integer in [lo, hi]: decimal digits, or scientific notation with a whole value (2e4).
std::int64_t parse_integer_flag(const std::string& flag, const std::string& text, std::int64_t lo,
                                std::int64_t hi);
//! The same for unsigned integers up to 2^64-1 (a seed).
std::uint64_t parse_unsigned_flag(const std::string& flag, const std::string& text,
                                  std::uint64_t lo, std::uint64_t hi);
//! The index of `text` in `allowed`; otherwise an error listing them and the nearest.
int parse_choice_flag(const std::string& flag, const std::string& text,
                      const std::vector<std::string>& allowed);
//! The items of a comma-separated list; an empty value or an empty item is an error.
std::vector<std::string> split_list_flag(const std::string& flag, const std::string& text);

//! The flag's one value, or nullptr when it was not given; throws FieldError when it was given
//! more than once. For options declared with one value (CLI11's default for unbound options).
const std::string* single_flag_value(const CLI::Option* opt, const std::string& flag);
//! Whether a switch was given; throws when it was given twice or with a value (--x=false).
bool switch_given(const CLI::Option* opt, const std::string& flag);
//! Throws FieldError for the first argument CLI11 left over (an unknown flag, with the nearest
//! known one suggested, or a stray value after a flag that takes one), naming it.
void reject_extras(const CLI::App& cmd);

}  // namespace platoon::cli
