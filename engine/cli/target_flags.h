#pragma once
//! The targets of `platoon run`: --halfwidth (a precision target) or --at-most / --at-least (a
//! threshold target), with their companions --precision-metric, --max-samples and
//! --target-confidence; a companion without its target, two targets, or a target beside
//! --samples is refused, naming the flag.

#include <optional>

#include "cli/run_flags.h"
#include "sweep/spec/precision_spec.h"
#include "sweep/spec/threshold_spec.h"

namespace platoon::cli {

//! The precision target of --halfwidth and its companions, or nullopt without --halfwidth (the
//! companions alone are refused, naming the flag).
std::optional<PrecisionSpec> precision_flags(const RunFlags& f);

//! The threshold target of --at-most / --at-least and its companions, or nullopt without either.
std::optional<ThresholdSpec> threshold_flags(const RunFlags& f);

}  // namespace platoon::cli
