#pragma once
//! Runtime choices turned into template arguments, once per batch: the step body fixes its Plan
//! (controller, integrator, feed, options and number of terms; kernel/step_plan.inc) at compile
//! time, and one call here (run_batch, kernel/block_driver.inc) picks the instantiation:
//!
//!   dispatch(f, OneOf<Integrator, Integrator::paper, Integrator::exact>{i}, flag(b));
//!
//! calls f.template operator()<i, b>() with i and b as constants. A value that matches none of a
//! OneOf's alternatives takes the last one (a catch-all, e.g. "more than 3 terms").

#include "model/scenario.h"

namespace platoon {

//! A runtime value of T that the dispatch turns into one of Values (the last: any other value).
template <class T, T... Values>
struct OneOf {
  T value;
};

//! A flag as a OneOf.
inline OneOf<bool, false, true> flag(bool b) {
  return {b};
}

inline OneOf<Integrator, Integrator::paper, Integrator::exact> integrator_choice(Integrator i) {
  return {i};
}
inline OneOf<Coordination, Coordination::none, Coordination::cacc> coordination_choice(
    Coordination c) {
  return {c};
}
//! The law's terms as the step body unrolls them: 0 without coordination, else r = 1..3, or -1
//! for every other r (summed term by term).
template <class Config>
OneOf<int, 0, 1, 2, 3, -1> terms_choice(const Config& k) {
  if (k.coordination == Coordination::none) return {0};
  return {k.r >= 1 && k.r <= 3 ? k.r : -1};
}

template <auto... Chosen, class F>
void dispatch(F& f) {
  f.template operator()<Chosen...>();
}

template <auto... Chosen, class F, class T, T First, T... Others, class... Rest>
void dispatch(F& f, OneOf<T, First, Others...> choice, Rest... rest) {
  if constexpr (sizeof...(Others) == 0) {
    dispatch<Chosen..., First>(f, rest...);
  } else {
    if (choice.value == First)
      dispatch<Chosen..., First>(f, rest...);
    else
      dispatch<Chosen...>(f, OneOf<T, Others...>{choice.value}, rest...);
  }
}

}  // namespace platoon
