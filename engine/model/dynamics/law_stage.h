#pragma once
//! The control law as a stage (docs/MODEL.md; the law itself is model/control_law.h, its lane code
//! kernel/lane_physics.h): coordination none (every follower brakes at once, Table I) or the
//! CACC / CACC+ law over r predecessors with the gains and the spacing policy. Its fields are the
//! paper's and keep their places in the registry (io/field_registry.cpp); what it has as a stage is
//! its Params, which key what depends on the law (the horizon bound's cache).

#include "model/channel/stage_field.h"

namespace platoon {

struct LawStage {
  struct Params {
    Coordination coordination = Coordination::cacc;
    int r = 1;
    double ka = 0, kv = 0, kp = 0, d_m = 0, hw_s = 0;
    bool coordinated() const { return coordination == Coordination::cacc; }
    bool operator==(const Params&) const = default;
  };
  static Params make(const Scenario& s) {
    return {s.coordination, s.coordination == Coordination::none ? 0 : s.r, s.ka, s.kv, s.kp,
            s.d_m, s.hw_s};
  }
};

}  // namespace platoon
