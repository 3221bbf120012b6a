#include "cli/experiment_flags.h"

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <limits>
#include <nlohmann/json.hpp>
#include <vector>

#include "cli/flag_parse.h"
#include "cli/interrupt.h"
#include "io/experiment_json.h"
#include "io/field_registry.h"
#include "io/json_text.h"
#include "io/pmf_json.h"
#include "model/burst_spelling.h"
#include "model/enumeration.h"
#include "model/validate.h"

namespace platoon::cli {

namespace {

//! The flag that gives field `f` on this command line: its own or its second spelling's
//! (io/field_registry.h, field_spellings()); nullptr when neither. Both is an error.
const std::string* given_flag(const FieldSpec& f, const RunFlags& flags) {
  if (f.flag.empty()) return nullptr;
  const FieldSpelling* sp = find_spelling_of(f.key);
  const bool own = flags.given(f.flag), other = sp && flags.given(sp->flag);
  if (own && other)
    throw FieldError(sp->flag, kCommandLine,
                     fmt::format("--{} and --{} are two spellings of one field: give one of them",
                                 sp->flag, f.flag));
  return own ? &f.flag : other ? &sp->flag : nullptr;
}

//! A field's flag value, given as --`name`, as the JSON value check_field_value() takes.
nlohmann::json flag_json(const FieldSpec& f, const RunFlags& flags, const std::string& name) {
  if (f.kind == FieldKind::boolean) return switch_given(flags.opt.at(name), name);
  std::string text;
  if (f.list_size == 2) {
    // --tau-range MIN MAX, or MIN,MAX: two numbers in all.
    const auto& r = flags.opt.at(name)->results();
    if (r.size() > 2)
      throw FieldError(name, kCommandLine,
                       fmt::format("--{} is given more than once or with more than two values: "
                                   "give it once, as --{} MIN MAX",
                                   name, name));
    for (const auto& x : r) text += (text.empty() ? "" : ",") + x;
  } else {
    text = *flags.value(name);
  }
  switch (f.kind) {
    case FieldKind::number:
      return parse_number_flag(name, text);
    case FieldKind::integer:
      return parse_integer_flag(name, text, f.min_integer,
                                static_cast<std::int64_t>(std::min<std::uint64_t>(
                                    f.max_integer, std::numeric_limits<std::int64_t>::max())));
    case FieldKind::unsigned_integer:
      return parse_unsigned_flag(name, text, static_cast<std::uint64_t>(f.min_integer),
                                 f.max_integer);
    case FieldKind::choice:
      return f.choices.at(static_cast<std::size_t>(parse_choice_flag(name, text, f.choices)));
    case FieldKind::number_list:
    case FieldKind::integer_list: {
      nlohmann::json list = nlohmann::json::array();
      const auto items = split_list_flag(name, text);
      if (f.list_size && items.size() != f.list_size)
        flag_error(name, text, fmt::format("expected {} numbers, MIN MAX", f.list_size));
      for (const auto& item : items) {
        if (f.kind == FieldKind::number_list) {
          list.push_back(parse_number_flag(name, item));
        } else {
          list.push_back(parse_integer_flag(name, item, f.min_integer,
                                            static_cast<std::int64_t>(f.max_integer)));
        }
      }
      return list;
    }
    case FieldKind::boolean:
      break;
  }
  return nullptr;
}

//! Applies every field flag given over `e`: first the values flags imply (--pmf-values implies
//! pmf.shape = table unless --pmf-shape is given), then the flags' own values.
void apply_field_flags(const RunFlags& flags, Experiment& e, Origins& origins) {
  const auto& fields = experiment_fields();
  std::map<std::string, std::string> set_by;  // key -> the flag that sets it
  for (const auto& f : fields) {
    const std::string* flag = given_flag(f, flags);
    if (!flag) continue;
    std::vector<std::string> keys = f.also_sets;
    if (!f.key.empty()) keys.push_back(f.key);
    for (const auto& k : keys) {
      if (const auto it = set_by.find(k); it != set_by.end())
        throw FieldError(
            *flag, kCommandLine,
            fmt::format("--{} and --{} both set {}: give one of them", it->second, *flag, k));
      set_by[k] = *flag;
    }
  }
  for (const auto& f : fields) {
    const std::string* flag = given_flag(f, flags);
    if (!flag) continue;
    for (const auto& [key, value] : f.implies) {
      if (set_by.count(key)) continue;  // its own flag decides
      const FieldSpec* target = find_field(key);
      target->set(e, value);
      origins[key] = fmt::format("command line (--{} implies {} = {})", *flag, key,
                                 value.is_string() ? value.get<std::string>() : value.dump());
    }
  }
  for (const auto& f : fields) {
    const std::string* flag = given_flag(f, flags);
    if (!flag) continue;
    const std::string origin = fmt::format("command line (--{})", *flag);
    nlohmann::json v = flag_json(f, flags, *flag);
    if (f.kind == FieldKind::boolean && !v.get<bool>()) continue;
    v = check_field_value(f, v, origin, f.key.empty() ? *flag : f.key);
    f.set(e, v);
    if (!f.key.empty()) origins[f.key] = origin;
    for (const auto& k : f.also_sets) origins[k] = origin;
  }
  // A flag of another mode (--pmf-sigma with shape table) is refused, naming what the mode takes.
  // The text is the config's (io/experiment_json.h), after the flag and its value.
  for (const auto& f : fields) {
    if (f.flag.empty() || !flags.given(f.flag) || f.is_present(e)) continue;
    const std::string* given = flags.value(f.flag);
    throw FieldError(f.flag, kCommandLine,
                     fmt::format("--{} = {}: {}", f.flag, given ? text_excerpt(*given) : "",
                                 unused_field_detail(f, e)));
  }
}

}  // namespace

//! The experiment the flags describe: the config (or the defaults), the --pmf file, then every
//! field flag given.
Experiment build_experiment(const RunFlags& f, std::string& where, std::string& config_text,
                            Origins& origins, std::string& pmf_text) {
  Experiment e;
  where = kCommandLine;
  if (const std::string* config = f.value("config")) {
    where = *config == "-" ? "<stdin>" : *config;
    config_text = read_text_file(*config, kMaxInputBytes, &interrupt_flag());
    e = parse_experiment_text(config_text, where);
  }
  if (const std::string* pmf = f.value("pmf")) {
    if (*pmf == "-" && f.value("config") && *f.value("config") == "-")
      flag_error("pmf", *pmf, "--config already reads standard input");
    const std::string pmf_where = *pmf == "-" ? "<stdin>" : *pmf;
    pmf_text = read_text_file(*pmf, kMaxInputBytes, &interrupt_flag());
    const auto j = parse_json_text(pmf_text, pmf_where);
    try {
      e.scenario.decel = pmf_from_json(j, pmf_where, "pmf");
    } catch (const FieldError& err) {
      throw with_line(err, pmf_text);
    }
    origins["pmf"] = pmf_where;
  }
  apply_field_flags(f, e, origins);
  return e;
}

//! resolve_burst_spelling() (the channel in seconds to its per-message form, once every flag is
//! in) and validate(), with each error pointed at where its value came from: a flag, a file's line.
void validate_with_origins(Experiment& e, const std::string& where, const std::string& config_text,
                           const Origins& origins, const std::string& pmf_text) {
  try {
    resolve_burst_spelling(e, where);
    resolve_enumeration(e);  // n = the combinations under sampling.method exact
    validate(e, where);
  } catch (const FieldError& err) {
    std::string key = err.field();
    if (const auto b = key.find('['); b != std::string::npos) key = key.substr(0, b);
    for (const std::string& k : {err.field(), key, key.substr(0, key.find('.'))}) {
      const auto it = origins.find(k);
      if (it == origins.end()) continue;
      if (k == "pmf" && !pmf_text.empty() && it->second.rfind("command line", 0) != 0)
        throw with_line(FieldError(err.field(), it->second, err.detail()), pmf_text);
      throw FieldError(err.field(), it->second, err.detail());
    }
    if (!config_text.empty()) throw with_line(err, config_text);
    throw;
  }
}

}  // namespace platoon::cli
