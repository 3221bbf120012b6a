#pragma once
//! A channel stage's field as the stage declares it (model/channel/stages.h): what the registry
//! (io/field_registry.cpp) needs to make its flag, JSON key, CSV column and docs, and the rules
//! validation (model/validate.cpp) applies to every such field alike. JSON-free: plain strings and
//! accessors on the Scenario, as pbrt's parameter lists read their own defaults.
//!
//! A field may belong to one mode of a choice field of its stage (`mode`: "comms.loss_p" belongs to
//! comms.loss = bernoulli). That one property gives both rules: given alone, the field implies its
//! mode (--loss-p 0.1 sets comms.loss = bernoulli); with another mode it must keep its default
//! ("comms.loss_p is used only with comms.loss = bernoulli, and comms.loss is none").

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "model/scenario.h"

namespace platoon {

//! What a stage field holds (a subset of the registry's kinds).
enum class StageFieldKind {
  number,        //!< a double
  choice,        //!< an enum with `choices`, 0..n-1 in order
  integer_list,  //!< a list of ints (the connected positions)
  given_number,  //!< a std::optional<double>: part of the input only when given
  derived        //!< a CSV column computed from the scenario, not an input
};

//! The range a number must lie in (checked by validate() with the field's name in the message).
enum class StageRange {
  any,            //!< no check of its own
  non_negative,   //!< >= 0
  probability,    //!< in [0, 1]
  multiple_of_h,  //!< a whole number of steps h, at most T (`zero_means` says what 0 is)
  std_dev         //!< >= 0 and at most kMaxNoiseSigma (model/validate.h)
};

//! One field of a stage.
struct StageField {
  std::string key, flag, column, unit, help;
  StageFieldKind kind = StageFieldKind::number;
  std::vector<std::string> choices;  //!< choice: the names, in the enum's order
  double& (*number)(Scenario&) = nullptr;
  int (*get_choice)(const Scenario&) = nullptr;
  void (*set_choice)(Scenario&, int) = nullptr;
  std::vector<int>& (*list)(Scenario&) = nullptr;
  int list_min = 0, list_max = 0;  //!< integer_list: the range of each item
  std::optional<double>& (*given)(Scenario&) = nullptr;
  double (*derive)(const Scenario&) = nullptr;
  StageRange range = StageRange::any;
  std::string zero_means;  //!< multiple_of_h: what 0 means ("0 = every step")
  //! The mode this field belongs to: {choice field's key, choice name}; empty key: every mode.
  std::string mode_key, mode_value;
  //! Where the field changes nothing whatever its value (a beacon of one step is every step): it
  //! is then written as its default, so that both spellings have one job id. Null: never (beyond
  //! coordination none, which leaves every channel field unused).
  bool (*moot)(const Scenario&) = nullptr;
  //! A field added after the published tables: its CSV cell is empty where it has its default, so
  //! that tables which never set it keep their columns.
  bool blank_at_default = false;
  //! Whether the field is part of this experiment at all (the trucks' lag without trucks is not):
  //! a field that is not is neither written nor may be given (io/field_registry.h, `present`).
  //! Null: always. `present_mode` names the field that decides it, for messages.
  bool (*present)(const Scenario&) = nullptr;
  std::string present_mode;
};

//! The name of the current choice of a choice field.
inline const std::string& choice_name(const StageField& f, const Scenario& s) {
  return f.choices.at(static_cast<std::size_t>(f.get_choice(s)));
}

//! A number field's value (the accessor is mutable only so that one accessor serves both ways).
inline double number_of(const StageField& f, const Scenario& s) {
  return f.number(const_cast<Scenario&>(s));
}

//! A number field of a stage.
inline StageField stage_number(std::string key, std::string flag, std::string column,
                               std::string unit, std::string help, double& (*acc)(Scenario&),
                               StageRange range = StageRange::any) {
  StageField f;
  f.key = std::move(key), f.flag = std::move(flag), f.column = std::move(column);
  f.unit = std::move(unit), f.help = std::move(help);
  f.kind = StageFieldKind::number, f.number = acc, f.range = range;
  return f;
}

//! A duration field of a stage in seconds that must be a whole number of steps h, at most T;
//! `zero_means` says what 0 stands for ("0 = every step").
inline StageField stage_steps(std::string key, std::string flag, std::string column,
                              std::string help, double& (*acc)(Scenario&), std::string zero_means) {
  StageField f = stage_number(std::move(key), std::move(flag), std::move(column), "s",
                              std::move(help), acc, StageRange::multiple_of_h);
  f.zero_means = std::move(zero_means);
  return f;
}

//! A given_number field of a stage: part of the input only when given, no CSV column.
inline StageField stage_given(std::string key, std::string flag, std::string unit,
                              std::string help, std::optional<double>& (*acc)(Scenario&)) {
  StageField f;
  f.key = std::move(key), f.flag = std::move(flag), f.unit = std::move(unit);
  f.help = std::move(help), f.kind = StageFieldKind::given_number, f.given = acc;
  return f;
}

//! A choice field of a stage: get and set its enum as 0..n-1 in the order of `names`.
inline StageField stage_choice(std::string key, std::string flag, std::string column,
                               std::string help, std::vector<std::string> names,
                               int (*get)(const Scenario&), void (*set)(Scenario&, int)) {
  StageField f;
  f.key = std::move(key), f.flag = std::move(flag), f.column = std::move(column);
  f.help = std::move(help), f.kind = StageFieldKind::choice, f.choices = std::move(names);
  f.get_choice = get, f.set_choice = set;
  return f;
}

//! The field, belonging to the mode key = value.
inline StageField in_mode(StageField f, std::string key, std::string value) {
  f.mode_key = std::move(key), f.mode_value = std::move(value);
  return f;
}

//! The fields of the given stages, in order (the registry lists them where their columns go).
template <class... Stages>
std::vector<StageField> stage_fields() {
  std::vector<StageField> out;
  (
      [&] {
        for (StageField& f : Stages::fields()) out.push_back(std::move(f));
      }(),
      ...);
  return out;
}

}  // namespace platoon
