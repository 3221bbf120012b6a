#pragma once
//! The experiment `platoon run`'s flags describe: the defaults, or the --config file, then the
//! --pmf file, then every field flag (the registry's implications first), each value's origin
//! recorded; and its validation, each error pointed at where its value came from.

#include <map>
#include <string>

#include "cli/run_flags.h"
#include "model/scenario.h"

namespace platoon::cli {

//! Where each field's value came from, when not from the config: field path -> origin.
using Origins = std::map<std::string, std::string>;

//! The experiment the flags describe: the config (or the defaults), the --pmf file, then every
//! field flag given.
Experiment build_experiment(const RunFlags& f, std::string& where, std::string& config_text,
                            Origins& origins, std::string& pmf_text);

//! resolve_burst_spelling() (the channel in seconds to its per-message form, once every flag is
//! in) and validate(), with each error pointed at where its value came from: a flag, a file's line.
void validate_with_origins(Experiment& e, const std::string& where, const std::string& config_text,
                           const Origins& origins, const std::string& pmf_text);

}  // namespace platoon::cli
