#include "io/csv_table.h"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "stats/metrics.h"

namespace platoon {

void CsvTable::add_row(std::vector<std::string> cells) {
  if (cells.size() != columns_.size())
    throw std::invalid_argument(
        fmt::format("CsvTable: row of {} cells for {} columns", cells.size(), columns_.size()));
  rows_.push_back(std::move(cells));
}

std::string CsvTable::quote(const std::string& cell) {
  if (cell.find_first_of(",\"\r\n") == std::string::npos) return cell;
  std::string q = "\"";
  for (char c : cell) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + "\"";
}

std::string CsvTable::number(double x) {
  if (!std::isfinite(x)) return "NA";
  return fmt::format("{}", x);  // shortest round-trip form
}

std::string CsvTable::to_string() const {
  std::string out;
  const auto line = [&](const std::vector<std::string>& cells) {
    for (std::size_t i = 0; i < cells.size(); ++i) out += (i ? "," : "") + quote(cells[i]);
    out += '\n';
  };
  line(columns_);
  for (const auto& r : rows_) line(r);
  return out;
}

std::vector<std::string> experiment_table_columns() {
  std::vector<std::string> c = {"D0"};
  for (const char* m :
       {"p_collision", "expected_collisions", "severity", "severity_given_collision"})
    for (const char* suffix : {"", "_se", "_lo", "_hi"}) c.push_back(std::string(m) + suffix);
  for (const char* p : {"colliding_samples",
                        "hoeffding_epsilon",
                        "coordination",
                        "r",
                        "d",
                        "followers",
                        "tau",
                        "tau0",
                        "ka",
                        "kv",
                        "kp",
                        "hw",
                        "v0",
                        "T",
                        "h",
                        "pmf_shape",
                        "pmf_lower",
                        "pmf_upper",
                        "pmf_count",
                        "pmf_mean",
                        "pmf_sigma",
                        "pmf_values",
                        "pmf_probabilities",
                        "integrator",
                        "followers_stop_at_rest",
                        "leader_lag",
                        "semantics",
                        "seed",
                        "samples"})
    c.push_back(p);
  return c;
}

CsvTable experiment_table(const Experiment& e, const std::vector<Tally>& tallies) {
  if (tallies.size() != e.D0_mps2.size())
    throw std::invalid_argument(fmt::format("experiment_table: {} tallies for {} D0 values",
                                            tallies.size(), e.D0_mps2.size()));
  const Scenario& s = e.scenario;
  const PmfSpec& p = s.decel;
  const auto num = CsvTable::number;
  const auto list = [](const std::vector<double>& v) {
    std::string t;
    for (double x : v) t += (t.empty() ? "" : ";") + CsvTable::number(x);
    return t;
  };
  const bool grid = p.shape != PmfSpec::Shape::table;
  const bool normal = p.shape == PmfSpec::Shape::normal;
  CsvTable table(experiment_table_columns());
  for (std::size_t j = 0; j < tallies.size(); ++j) {
    const Metrics m = summarize(tallies[j]);
    std::vector<std::string> row = {num(e.D0_mps2[j])};
    for (const Estimate* est :
         {&m.p_collision, &m.expected_collisions, &m.severity, &m.severity_given_collision})
      for (double x : {est->mean, est->se, est->lo, est->hi}) row.push_back(num(x));
    row.push_back(std::to_string(m.colliding_samples));
    row.push_back(num(m.hoeffding_epsilon));
    row.push_back(coordination_name(s.coordination));
    row.push_back(std::to_string(s.r));
    row.push_back(num(s.d_m));
    row.push_back(std::to_string(s.followers));
    for (double x : {s.tau_s, s.tau0_s, s.ka, s.kv, s.kp, s.hw_s, s.v0_mps, s.T_s, s.h_s})
      row.push_back(num(x));
    row.push_back(shape_name(p.shape));
    row.push_back(grid ? num(p.lower_mps2) : "");
    row.push_back(grid ? num(p.upper_mps2) : "");
    row.push_back(grid ? std::to_string(p.count) : "");
    row.push_back(normal ? num(p.mean_mps2) : "");
    row.push_back(normal ? num(p.sigma_mps2) : "");
    row.push_back(grid ? "" : list(p.values_mps2));
    row.push_back(grid ? "" : list(p.probabilities));
    row.push_back(integrator_name(s.options.integrator));
    row.push_back(s.options.followers_stop_at_rest ? "true" : "false");
    row.push_back(s.options.leader_lag ? "true" : "false");
    row.push_back(semantics_name(s.options));
    row.push_back(std::to_string(e.seed));
    row.push_back(std::to_string(e.samples));
    table.add_row(std::move(row));
  }
  return table;
}

}  // namespace platoon
