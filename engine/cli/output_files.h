#pragma once
//! The two result files `platoon run --out` names, checked before any work: PREFIX.json and
//! PREFIX.csv, or, inside an existing folder DIR, DIR/result.json and DIR/result.csv.

#include <string>

namespace platoon::cli {

//! What `--out DIR` writes inside an existing folder DIR.
inline constexpr const char* kResultStem = "result";

//! The two result files --out names: PREFIX.json and PREFIX.csv, or inside an existing folder.
struct OutputFiles {
  std::string json, csv;
};

//! Checks --out before any work: the folder accepts files, neither name is a folder, each name
//! fits the file system.
OutputFiles check_outputs(const std::string& out);

}  // namespace platoon::cli
