#pragma once
//! A small tidy-CSV writer (RFC 4180 quoting, one header line, "\n" line ends) and the table of an
//! experiment: one row per D0, every parameter and every metric a column, readable by pandas or R.

#include <string>
#include <vector>

#include "model/scenario.h"
#include "stats/tally.h"

namespace platoon {

class CsvTable {
 public:
  explicit CsvTable(std::vector<std::string> columns) : columns_(std::move(columns)) {}
  //! Adds a row; throws std::invalid_argument unless it has one cell per column.
  void add_row(std::vector<std::string> cells);
  const std::vector<std::string>& columns() const { return columns_; }
  const std::vector<std::vector<std::string>>& rows() const { return rows_; }
  //! The whole table as CSV text, header first.
  std::string to_string() const;

  //! A cell quoted when it holds a comma, a quote or a line break.
  static std::string quote(const std::string& cell);
  //! A number in the shortest text that reads back to the same double ("nan"/"inf" as NA).
  static std::string number(double x);

 private:
  std::vector<std::string> columns_;
  std::vector<std::vector<std::string>> rows_;
};

//! Column names of experiment_table, in order: D0, the metrics (p_collision, p_collision_se, _lo,
//! _hi, expected_collisions..., severity..., severity_given_collision..., colliding_samples,
//! hoeffding_epsilon), then one column per field of the registry (io/field_registry.h), in its
//! order: coordination, r, d, followers, tau, tau0, ka, kv, kp, hw, v0, T, h, pmf_shape, pmf_lower,
//! pmf_upper, pmf_count, pmf_mean, pmf_sigma, pmf_values, pmf_probabilities, integrator,
//! followers_stop_at_rest, leader_lag, semantics, seed, samples, comms_beacon, comms_latency,
//! comms_loss, comms_loss_p, comms_p_gb, comms_p_bg, comms_e_good, comms_e_bad, comms_mean_loss,
//! comms_on_loss, comms_max_age, comms_compensation, sensors_gap_noise, sensors_rel_speed_noise,
//! vehicles_tau, vehicles_tau_min, vehicles_tau_max, vehicles_connected, vehicles_connected_list,
//! vehicles_penetration, precision. Cells a pmf shape does not use are empty (NA); list values are
//! ';'-separated.
std::vector<std::string> experiment_table_columns();

//! One row per D0 of the experiment; tallies[j] belongs to e.D0_mps2[j].
CsvTable experiment_table(const Experiment& e, const std::vector<Tally>& tallies);

}  // namespace platoon
