#pragma once
//! How a table writes a p-value (stats/p_value.h): never "0" for a p that is only too small for
//! a double.

#include <string>

#include "stats/p_value.h"

namespace platoon {

//! The cell of a p-value: CsvTable::number(p.value) while p.value is a normal double (at least
//! about 2.2e-308), else the value rebuilt from ln p in decimal, 6 significant digits, e.g.
//! "3.41526e-4213" (readable by Python's float() as 0 or a subnormal, by Decimal exactly); "0"
//! only for p exactly 0 (ln p = -inf); "" for NaN (no test).
std::string p_value_cell(const PValue& p);

//! log10 p as a cell (ln p / ln 10, shortest round-trip form; "-inf" for p = 0; "" for NaN).
std::string log10_p_cell(const PValue& p);

}  // namespace platoon
