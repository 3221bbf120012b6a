#include "io/p_value_cell.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "io/csv_table.h"

namespace platoon {

std::string p_value_cell(const PValue& p) {
  if (std::isnan(p.value) || std::isnan(p.log)) return "";
  if (p.value >= std::numeric_limits<double>::min()) return CsvTable::number(p.value);
  if (std::isinf(p.log)) return "0";
  const double log10_p = p.log / std::log(10.0);
  double exponent = std::floor(log10_p);
  double mantissa = std::pow(10.0, log10_p - exponent);
  if (std::stod(fmt::format("{:.5f}", mantissa)) >= 10) {  // 9.999996 prints as 10.00000
    mantissa /= 10;
    exponent += 1;
  }
  return fmt::format("{:.6g}e{:.0f}", mantissa, exponent);
}

std::string log10_p_cell(const PValue& p) {
  if (std::isnan(p.log)) return "";
  if (std::isinf(p.log)) return "-inf";
  return CsvTable::number(p.log / std::log(10.0));
}

}  // namespace platoon
