#pragma once
//! The flags of `platoon run`: the registry's fields (io/field_registry.h), one unbound CLI11
//! option each, read with cli/flag_parse.h's rule, plus the flags about the run itself (--config,
//! --out, --threads, the targets and the design search).

#include <map>
#include <string>

namespace CLI {
class App;
class Option;
}  // namespace CLI

namespace platoon::cli {

//! The command's options, by flag name without dashes.
struct RunFlags {
  CLI::App* cmd = nullptr;
  std::map<std::string, CLI::Option*> opt;  //!< by flag name without dashes
  //! One item of a flag given a list (`--d 7,8`: one combination of run's lists), read by value()
  //! instead of the flag's own value; by flag name.
  std::map<std::string, std::string> overrides;

  //! The flag's one value (its override when it has one), or nullptr when it was not given
  //! (flag_parse.h's single_flag_value).
  const std::string* value(const std::string& name) const;
  //! Whether the flag was given at all.
  bool given(const std::string& name) const;
};

//! Declares every flag of `platoon run` on `cmd` into `f`.
void add_run_flags(CLI::App* cmd, RunFlags& f);

}  // namespace platoon::cli
