#pragma once
//! A sound early exit: a proof that a sample's remaining steps change none of its metrics.
//!
//! In the paper's semantics collisions can come late (a slow reversal into a frozen vehicle at
//! 49.9 s), so stopping at a fixed time or when the platoon "looks settled" would change results.
//! This proves it instead. With the leader at rest and no command saturated, the unfrozen
//! followers of a CACC platoon (r = 1) obey a linear map: with e_i = x_i - (x_h - s d) the position
//! of the s-th follower behind a vehicle h at rest (the leader, or a frozen vehicle) relative to
//! its standstill place, z = (e, v, a) of the followers up to the next frozen one evolves as
//! z_{k+1} = A z_k (model/vehicle_dynamics.h's scheme, ubar = u). A is block lower bidiagonal
//! with the same blocks for every follower (each listens to the one ahead only), so the segment
//! behind any vehicle at rest obeys the first rows of the N-follower map, and powers of A are
//! block Toeplitz: one row per quantity, for follower N, holds every coefficient.
//!
//! For a quantity q_k = c^T z_k (a gap minus d, a command, a position) and every future step
//! m = 0..K, q_{k+m} = c^T A^m z_k >= sum_j (z_j >= 0 ? z_j min_m (c^T A^m)_j : z_j max_m (...)_j),
//! a one-sided, term-by-term bound with the min and max over m taken once per job. A lane is
//! certified when every gap behind a moving follower stays above 0, every command stays inside
//! (-D_i, D_i) (so the map stays linear) and the last moving follower of a segment cannot reverse
//! into a frozen vehicle behind it, each with a margin for the floating-point rounding of the
//! simulation (certifies()). Then no collision and no saturation can happen in the remaining steps
//! of the horizon: CS, RV and CT are final, and the lane may stop with identical metrics.
//!
//! Applies to coordination cacc with r = 1 (every follower then has one term), either integrator,
//! with or without leader_lag; not to followers_stop_at_rest (its stop logic is not linear), nor
//! to r >= 2, where the bound certifies almost nothing (measured: 0% of the paper's r = 2, 3 lanes
//! by 50 s: the termwise bound is loose for their slow, large common-mode transients).

#include <cstddef>
#include <vector>

#include "model/scenario.h"

namespace platoon {

class HorizonBound {
 public:
  //! The bound of a scenario (empty, applies() false, where it does not apply).
  static HorizonBound make(const Scenario& s);

  //! True when the scenario is one the proof covers.
  bool applies() const { return followers_ > 0; }

  //! True when the lane's remaining steps provably bring no collision and no saturated command.
  //! x, v, a, D, cs: per-vehicle values of one lane (vehicles 0..N, cs[l] for the pair (l, l-1)),
  //! each read at [i * stride]. Only meaningful when applies().
  //! scratch: room for it (reused, so that repeated calls do not allocate).
  bool certifies(const double* x, const double* v, const double* a, const double* D,
                 const double* cs, std::ptrdiff_t stride, std::vector<double>& scratch) const;

 private:
  static HorizonBound compute(const Scenario& s);

  int followers_ = 0;
  double d_m_ = 0;
  //! Over m = 0..K, of follower N's gap - d, position e_N and command rows of A^m, for the
  //! components [x, v, a] x followers 1..N (index 3 (N - lag) + component... see .cpp).
  std::vector<double> gap_lo_, gap_hi_, pos_lo_, pos_hi_, cmd_abs_;
  //! sum over m of the 1-norms of those rows: how far per-step rounding can move each quantity.
  double gap_sensitivity_ = 0, pos_sensitivity_ = 0, cmd_sensitivity_ = 0;
  double pos_abs_max_ = 0;  //!< the largest |coefficient| of the position rows
};

}  // namespace platoon
