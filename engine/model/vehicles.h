#pragma once
//! Per-vehicle parameters beyond D_i (docs/MODEL.md): each follower's actuator lag and whether it
//! is connected (sends and receives V2V messages). Defaults: every follower has the lag tau and
//! is connected (the paper). The leader is always connected.

#include <vector>

namespace platoon {

//! How follower i's lag tau_i is set.
enum class LagModel {
  fixed,   //!< tau_i = the scenario's tau
  uniform  //!< tau_i drawn i.i.d. per (sample, vehicle), uniform in [tau_min, tau_max]
};
//! Which followers are connected.
enum class Connectivity {
  all,         //!< every follower
  list,        //!< the followers named in connected_list (1-based positions)
  penetration  //!< each follower independently with probability penetration, per (sample, vehicle)
};

struct VehicleSpec {
  LagModel lag = LagModel::fixed;
  double tau_min_s = 0;  //!< uniform: the smallest lag
  double tau_max_s = 0;  //!< uniform: the largest lag
  Connectivity connected = Connectivity::all;
  std::vector<int> connected_list;  //!< list: positions 1..N of the connected followers
  double penetration = 1;           //!< penetration: probability that a follower is connected

  //! True when some follower may be unconnected in some sample.
  bool mixed() const;
  //! Member-wise: validation compares a spec with its defaults.
  bool operator==(const VehicleSpec&) const = default;
};

const char* connectivity_name(Connectivity c);

}  // namespace platoon
