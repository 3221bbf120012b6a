#include "cli/flag_lists.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>

#include "cli/flag_parse.h"
#include "io/field_registry.h"
#include "model/validate.h"

namespace platoon::cli {

namespace {

//! The targets' numeric flags (cli/target_flags.h).
constexpr std::array<const char*, 6> kTargetNumbers = {
    "halfwidth", "relative-halfwidth", "at-most", "at-least", "max-samples", "target-confidence"};

bool numeric(FieldKind k) {
  return k == FieldKind::number || k == FieldKind::integer || k == FieldKind::unsigned_integer;
}

//! Every numeric flag in --list-fields order (a field's second spelling beside it), then the
//! targets'.
std::vector<std::string> numeric_flags() {
  std::vector<std::string> out;
  for (const FieldSpec& f : experiment_fields()) {
    if (f.flag.empty() || !numeric(f.kind) || f.list_size != 0) continue;
    out.push_back(f.flag);
    if (const FieldSpelling* sp = find_spelling_of(f.key)) out.push_back(sp->flag);
  }
  for (const char* t : kTargetNumbers) out.emplace_back(t);
  return out;
}

}  // namespace

std::vector<FlagList> listed_flags(const RunFlags& f) {
  std::vector<FlagList> out;
  for (const std::string& flag : numeric_flags()) {
    const auto it = f.opt.find(flag);
    if (it == f.opt.end()) continue;
    const std::string* v = single_flag_value(it->second, flag);
    if (!v || v->find(',') == std::string::npos) continue;
    out.push_back({flag, split_list_flag(flag, *v)});
  }
  return out;
}

std::vector<std::map<std::string, std::string>> flag_combinations(
    const std::vector<FlagList>& lists) {
  std::size_t count = 1;
  for (const FlagList& l : lists) {
    count *= l.items.size();
    if (count > kMaxFlagCombinations) {
      std::string names;
      for (const FlagList& m : lists) names += (names.empty() ? "--" : ", --") + m.flag;
      throw FieldError(lists.front().flag, kCommandLine,
                       fmt::format("the lists of {} make more than {} combinations: a run takes "
                                   "at most {} (a sweep file takes more)",
                                   names, kMaxFlagCombinations, kMaxFlagCombinations));
    }
  }
  std::vector<std::map<std::string, std::string>> out(1);
  for (const FlagList& l : lists) {
    std::vector<std::map<std::string, std::string>> next;
    for (const auto& partial : out)
      for (const std::string& item : l.items) {
        auto c = partial;
        c[l.flag] = item;
        next.push_back(std::move(c));
      }
    out = std::move(next);
  }
  return out;
}

std::string combination_label(const std::vector<FlagList>& lists,
                              const std::map<std::string, std::string>& combination) {
  std::string out;
  for (const FlagList& l : lists)
    out += fmt::format("{}{} = {}", out.empty() ? "" : ", ", l.flag, combination.at(l.flag));
  return out;
}

}  // namespace platoon::cli
