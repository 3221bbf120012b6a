#include "io/column_dictionary.h"

namespace platoon {

nlohmann::json column_dictionary_json(const std::string& table_file,
                                      const std::string& provenance_file,
                                      const std::vector<ColumnDoc>& columns,
                                      const std::vector<std::string>& dropped) {
  nlohmann::json cols = nlohmann::json::array();
  for (const ColumnDoc& c : columns)
    cols.push_back({{"name", c.name}, {"unit", c.unit}, {"description", c.description}});
  return {{"table", table_file},        {"provenance", provenance_file},
          {"units", kDictionaryUnits},  {"empty_columns", kEmptyColumnRule},
          {"dropped_columns", dropped}, {"columns", cols}};
}

}  // namespace platoon
