#pragma once
//! The data dictionary written beside a CSV table (<stem>.columns.json): every column's name, unit
//! and one-line meaning, the file that holds the table's provenance, and the columns left out
//! because they were empty in every row.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "io/csv_table.h"

namespace platoon {

//! What the unit strings of a dictionary mean, written into every dictionary.
inline constexpr const char* kDictionaryUnits =
    "SI units; \"1\": dimensionless (a count, a probability, a gain); \"\": text (a name, an id, "
    "true/false)";

//! The rule by which columns are left out of a table, written into every dictionary.
inline constexpr const char* kEmptyColumnRule =
    "a column whose cell is empty in every row of this table is left out (listed under "
    "\"dropped_columns\"); an empty cell in a column that is kept means the value does not apply "
    "to that row; NA is a number that is not finite";

//! {"table", "provenance", "units", "empty_columns", "dropped_columns", "columns": [{"name",
//! "unit", "description"}, ...]}, the columns in the table's order.
nlohmann::json column_dictionary_json(const std::string& table_file,
                                      const std::string& provenance_file,
                                      const std::vector<ColumnDoc>& columns,
                                      const std::vector<std::string>& dropped);

}  // namespace platoon
