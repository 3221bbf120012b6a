#include "io/csv_table.h"

#include <catch2/catch.hpp>
#include <sstream>

using namespace platoon;

namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  std::string c;
  while (std::getline(ss, c, ',')) cells.push_back(c);
  if (!line.empty() && line.back() == ',') cells.push_back("");
  return cells;
}

}  // namespace

TEST_CASE("csv: quoting and numbers", "[io]") {
  CHECK(CsvTable::quote("plain") == "plain");
  CHECK(CsvTable::quote("a,b") == "\"a,b\"");
  CHECK(CsvTable::quote("say \"hi\"") == "\"say \"\"hi\"\"\"");
  CHECK(CsvTable::number(0.1) == "0.1");
  CHECK(CsvTable::number(6.0) == "6");
  CHECK(std::stod(CsvTable::number(1.0 / 3)) == 1.0 / 3);
  CHECK(CsvTable::number(std::nan("")) == "NA");
  CsvTable t({"a", "b"});
  t.add_row({"1", "x,y"});
  CHECK(t.to_string() == "a,b\n1,\"x,y\"\n");
  CHECK_THROWS(t.add_row({"1"}));
}

TEST_CASE("csv: the experiment's table has one row per D0 and the agreed columns", "[io]") {
  Experiment e;
  e.D0_mps2 = {4.75, 7.25};
  e.samples = 4;
  std::vector<Tally> tallies(2, Tally(e.scenario.followers));
  tallies[0].add_sample(1, 10);
  tallies[0].add_sample(0, 0);
  tallies[1].add_sample(2, 5);
  tallies[1].add_sample(2, 7);
  const std::string text = experiment_table(e, tallies).to_string();
  std::stringstream ss(text);
  std::string header, row1, row2, extra;
  std::getline(ss, header);
  std::getline(ss, row1);
  std::getline(ss, row2);
  CHECK_FALSE(std::getline(ss, extra));
  const auto cols = split(header);
  CHECK(cols == experiment_table_columns());
  for (const char* name : {"D0",
                           "p_collision",
                           "p_collision_se",
                           "p_collision_lo",
                           "p_collision_hi",
                           "expected_collisions",
                           "expected_collisions_se",
                           "severity",
                           "severity_hi",
                           "severity_given_collision",
                           "severity_given_collision_lo",
                           "r",
                           "d",
                           "followers",
                           "tau",
                           "coordination",
                           "integrator",
                           "semantics",
                           "seed",
                           "samples",
                           "hw",
                           "v0",
                           "T",
                           "h"})
    CHECK(std::find(cols.begin(), cols.end(), name) != cols.end());
  const auto cells = split(row1);
  REQUIRE(cells.size() == cols.size());
  const auto at = [&](const std::vector<std::string>& row, const char* name) {
    return row[std::find(cols.begin(), cols.end(), name) - cols.begin()];
  };
  CHECK(at(cells, "D0") == "4.75");
  CHECK(at(cells, "p_collision") == "0.5");
  CHECK(at(cells, "expected_collisions") == "0.5");
  CHECK(at(cells, "severity") == "5");
  CHECK(at(cells, "severity_given_collision") == "10");
  CHECK(at(cells, "coordination") == "cacc");
  CHECK(at(cells, "semantics") == "paper");
  CHECK(at(cells, "followers") == "10");
  CHECK(at(cells, "pmf_values") == "");
  const auto cells2 = split(row2);
  CHECK(at(cells2, "D0") == "7.25");
  CHECK(at(cells2, "p_collision") == "1");
  CHECK(at(cells2, "severity") == "6");
}
