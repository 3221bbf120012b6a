#pragma once
//! Lists on `platoon run`'s numeric flags (issue 35): `--d 7,8 --followers 3,4` runs every
//! combination, a row per combination and D0, as a list of D0 values gives a row per D0. A numeric
//! flag is a number or integer field of the registry (not a list field: D0, pmf.values and the
//! like take lists of their own) or a target's number (--halfwidth, --at-most, --max-samples ...).

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "cli/run_flags.h"

namespace platoon::cli {

//! The most combinations one run takes (each is a full experiment, checked before any work).
inline constexpr std::size_t kMaxFlagCombinations = 10000;

//! A numeric flag given more than one value.
struct FlagList {
  std::string flag;                //!< without dashes
  std::vector<std::string> items;  //!< each read by the flag's own rule later
};

//! The numeric flags given a comma-separated list, in --list-fields order, then the targets'.
//! An empty item is refused, naming the flag.
std::vector<FlagList> listed_flags(const RunFlags& f);

//! Every combination of the lists, the first list varying slowest: flag -> item (for
//! RunFlags::overrides). One empty combination without lists. More than kMaxFlagCombinations is
//! refused, naming the flags.
std::vector<std::map<std::string, std::string>> flag_combinations(
    const std::vector<FlagList>& lists);

//! "d = 7, followers = 3": a combination as the output labels it, in the lists' order.
std::string combination_label(const std::vector<FlagList>& lists,
                              const std::map<std::string, std::string>& combination);

}  // namespace platoon::cli
