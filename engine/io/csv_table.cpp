#include "io/csv_table.h"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "io/field_registry.h"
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
  c.push_back("colliding_samples");
  c.push_back("hoeffding_epsilon");
  for (const auto& f : experiment_fields())
    if (!f.column.empty()) c.push_back(f.column);
  return c;
}

CsvTable experiment_table(const Experiment& e, const std::vector<Tally>& tallies) {
  if (tallies.size() != e.D0_mps2.size())
    throw std::invalid_argument(fmt::format("experiment_table: {} tallies for {} D0 values",
                                            tallies.size(), e.D0_mps2.size()));
  // The parameter cells are the same on every row.
  std::vector<std::string> parameters;
  for (const auto& f : experiment_fields())
    if (!f.column.empty()) parameters.push_back(field_csv_cell(f, e));
  const auto num = CsvTable::number;
  CsvTable table(experiment_table_columns());
  for (std::size_t j = 0; j < tallies.size(); ++j) {
    const Metrics m = summarize(tallies[j]);
    std::vector<std::string> row = {num(e.D0_mps2[j])};
    for (const Estimate* est :
         {&m.p_collision, &m.expected_collisions, &m.severity, &m.severity_given_collision})
      for (double x : {est->mean, est->se, est->lo, est->hi}) row.push_back(num(x));
    row.push_back(std::to_string(m.colliding_samples));
    row.push_back(num(m.hoeffding_epsilon));
    row.insert(row.end(), parameters.begin(), parameters.end());
    table.add_row(std::move(row));
  }
  return table;
}

}  // namespace platoon
