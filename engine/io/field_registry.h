#pragma once
//! The one registry of the experiment's fields (issue 12). Each entry names a field once: its JSON
//! key path, its `platoon run` flag, its CSV column, its kind and range, its unit, a one-line help
//! and how to get and set it on an Experiment. The JSON reader and writer (io/experiment_json.h),
//! the run command's flags (cli/run_flags.cpp), the CSV parameter columns (io/csv_table.h),
//! `run --dump-default`'s "_doc" and `run --list-fields` are all driven from this table, so a new
//! field is one entry in field_registry.cpp (plus its rule in model/validate.cpp).
//!
//! Kinds and ranges are checked here (a wrong type, a non-whole integer, an integer outside its
//! range, a name not among the choices); what depends on other fields (r <= N, tau_min <= tau_max,
//! latency a multiple of h) is model/validate.h's job.

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "model/scenario.h"

namespace platoon {

//! What a field holds, as JSON and as a flag.
enum class FieldKind {
  number,            //!< a double; JSON number syntax in flags
  integer,           //!< an int64 in [min_integer, max_integer]
  unsigned_integer,  //!< a uint64 in [min_integer, max_integer] (the seed: 0..2^64-1)
  boolean,           //!< true / false; a flag is a switch
  choice,            //!< one of `choices` (a string in JSON)
  number_list,       //!< a list of doubles; a flag takes one comma-separated value
  integer_list       //!< a list of integers, each in [min_integer, max_integer]
};

struct FieldSpec {
  std::string key;   //!< dotted JSON path ("comms.loss_p"); empty for a flag-only or derived entry
  std::string flag;  //!< the run flag without its dashes ("loss-p"); empty: no flag
  std::string column;  //!< the CSV column ("comms_loss_p"); empty: no column
  FieldKind kind = FieldKind::number;
  std::string unit;  //!< "s", "m", "m/s", "m/s^2", "1/s", "1" (a probability, a gain), "" (a name)
  std::string help;  //!< one line
  std::vector<std::string> choices;  //!< choice: the names, in the enum's order
  std::int64_t min_integer = 0;      //!< integer kinds: the smallest value
  std::uint64_t max_integer = 0;     //!< integer kinds: the largest value
  bool allow_scalar = false;         //!< number_list: a single number reads as a list of one (D0)
  std::size_t list_size = 0;         //!< lists: the exact number of items (0: any)
  //! Fields this flag sets besides `key`, and values it implies when their own flags are not
  //! given ("--pmf-values" implies pmf.shape = "table"; "--tau-range" sets vehicles.tau_min and
  //! vehicles.tau_max and implies vehicles.tau = "uniform").
  std::vector<std::string> also_sets;
  std::vector<std::pair<std::string, nlohmann::json>> implies;
  //! The field's value (checked kind, canonical form).
  std::function<nlohmann::json(const Experiment&)> get;
  //! Sets the field from a value check_field_value() accepted; null for derived columns.
  std::function<void(Experiment&, const nlohmann::json&)> set;
  //! Whether the field is part of this experiment (a pmf shape's own fields); null: always. A
  //! field that is not is neither written to JSON nor to CSV, and may not be given.
  std::function<bool(const Experiment&)> present;
  std::string present_mode;  //!< the choice field `present` depends on ("pmf.shape")
  //! Where the experiment does not use the field (coordination none leaves the law's gains, the
  //! channel, the radar and the vehicles unused; uniform lags leave tau unused; a beacon of one
  //! step is every step), the one value it is written as, so that every spelling of one
  //! experiment has one JSON, one CSV row and one job id (issue 21); nullopt where it is used.
  //! `get` already applies it. Null: always used.
  std::function<std::optional<nlohmann::json>(const Experiment&)> unused_as;
  //! The value the experiment holds, used or not (`get` before unused_as); null: `get`.
  std::function<nlohmann::json(const Experiment&)> held;
  //! Where the field changes nothing whatever its value (a channel stage's, e.g. a beacon of one
  //! step): it is then written as its default (mark_unused_fields). Null: never.
  std::function<bool(const Scenario&)> moot;
  //! Its CSV cell is empty where it has its default, so that tables that never set a field added
  //! later keep their columns (and their bits).
  bool blank_at_default = false;
  //! Added after job ids were published under its mode: at its default it is left out of the
  //! experiment's identity (experiment_identity_json) even where its mode writes it, so that
  //! those jobs keep their ids (sampling.modes, in every cross-entropy job's sampling).
  bool identity_omits_default = false;

  bool is_input() const { return !key.empty(); }
  //! The value the experiment holds, whether it uses it or not (`held`, else `get`).
  nlohmann::json held_value(const Experiment& e) const { return held ? held(e) : get(e); }
  bool is_present(const Experiment& e) const { return !present || present(e); }
  //! What the field takes, for messages and --list-fields: "a number (s)", "an integer in 1..2^40",
  //! "one of none | bernoulli | gilbert_elliott", "a list of numbers (m/s^2)", ...
  std::string allowed_phrase() const;
};

//! Every field, in the order of the CSV columns and of --help.
const std::vector<FieldSpec>& experiment_fields();
//! A second spelling of a field: read from JSON (its key) and from `platoon run` (its flag), and
//! never written: JSON, CSV, job ids and messages use the field's own key, so both spellings of
//! one experiment are one experiment. `arithmetic` / `--arithmetic` spell `precision` (float or
//! double), whose name also means the precision target (issue 18); `precision` stays the written
//! name, because the published tables and their data dictionaries carry it.
struct FieldSpelling {
  std::string key;        //!< the JSON key path of the spelling ("arithmetic")
  std::string flag;       //!< its flag without dashes ("arithmetic")
  std::string canonical;  //!< the key of the field it spells ("precision")
};

//! Every second spelling.
const std::vector<FieldSpelling>& field_spellings();
//! The spelling of the field `canonical` (its key) with this JSON key or flag, or nullptr.
const FieldSpelling* find_spelling_of(const std::string& canonical);

//! The key a field is written under: `key`, or the key of the field a second spelling spells.
std::string written_key(const std::string& key);

//! The field with this JSON key path (or a second spelling of it, field_spellings()), or nullptr.
const FieldSpec* find_field(const std::string& key);
//! The field set by this flag (without dashes), or nullptr.
const FieldSpec* find_field_by_flag(const std::string& flag);

//! Checks a JSON value against the field's kind and range and returns its canonical form (-0.0
//! reads as 0, a whole number 2e4 as the integer 20000, a scalar D0 as a list of one, a connected
//! list sorted). Throws FieldError naming `field` (the dotted path, or "D0[2]" for an item) at
//! `where`, the value and what is allowed.
nlohmann::json check_field_value(const FieldSpec& f, const nlohmann::json& v,
                                 const std::string& where, const std::string& field);

//! The field's value as a CSV cell: numbers in their shortest round-trip form, lists
//! ';'-separated, booleans true/false; "" when the field is not present in this experiment.
std::string field_csv_cell(const FieldSpec& f, const Experiment& e);
//! A canonical JSON value of a field of this kind as a CSV cell (what field_csv_cell writes).
std::string field_value_cell(FieldKind kind, const nlohmann::json& v);

//! {key path: "unit - help"} for every input field: the "_doc" object of --dump-default.
nlohmann::json field_docs();

//! A table of every field (key, flag, kind and range, default, help), for `run --list-fields`.
std::string field_table_text();

}  // namespace platoon
