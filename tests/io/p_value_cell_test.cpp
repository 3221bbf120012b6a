// A p-value's cell: the shortest round-trip number while the double holds it, rebuilt from its
// log below that (never "0" for a p that is only tiny), "0" for an exact 0, "" for no test.

#include "io/p_value_cell.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <string>

using namespace platoon;

TEST_CASE("p-value cells never print a tiny p as 0", "[io][p_value]") {
  CHECK(p_value_cell({0.0505, std::log(0.0505)}) == "0.0505");
  CHECK(p_value_cell({1, 0}) == "1");
  // 1e-320 is below a normal double (its value underflows to a subnormal): printed from the log.
  const PValue tiny = p_value_from_log(-320 * std::log(10.0));
  CHECK(tiny.value < 1.1e-320);
  CHECK(p_value_cell(tiny) == "1e-320");
  CHECK(p_value_cell(p_value_from_log(-1000 * std::log(10.0))) == "1e-1000");
  CHECK(p_value_cell(p_value_from_log(std::log(3.41526) - 4213 * std::log(10.0))) ==
        "3.41526e-4213");
  // A mantissa that rounds up to 10 moves to the next power.
  CHECK(p_value_cell(p_value_from_log(std::log(9.9999999) - 400 * std::log(10.0))) == "1e-399");
  CHECK(p_value_cell({0, -INFINITY}) == "0");
  CHECK(p_value_cell({NAN, NAN}).empty());
  CHECK(std::stod(log10_p_cell(p_value_from_log(-1000 * std::log(10.0)))) == Approx(-1000));
  CHECK(log10_p_cell({0, -INFINITY}) == "-inf");
  CHECK(log10_p_cell({NAN, NAN}).empty());
}
