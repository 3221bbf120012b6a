#include "cli/output_files.h"

#include <fmt/format.h>
#include <unistd.h>

#include <climits>
#include <filesystem>

#include "cli/flag_parse.h"
#include "io/atomic_file.h"
#include "io/json_fields.h"

namespace platoon::cli {

OutputFiles check_outputs(const std::string& out) {
  namespace fs = std::filesystem;
  if (out.empty())
    flag_error("out", out,
               "a path prefix such as results/run1 (PREFIX.json, PREFIX.csv) or a folder");
  std::error_code ec;
  OutputFiles files;
  if (fs::is_directory(out, ec)) {
    const fs::path dir(out);
    files = {(dir / (std::string(kResultStem) + ".json")).string(),
             (dir / (std::string(kResultStem) + ".csv")).string()};
  } else if (out.back() == '/') {
    flag_error("out", out,
               "the folder does not exist: give an existing folder, or a path prefix such as "
               "results/run1 (PREFIX.json, PREFIX.csv)");
  } else {
    files = {out + ".json", out + ".csv"};
  }
  const std::string parent = parent_directory(files.json);
  ensure_writable_directory(parent);
  long name_max = pathconf(parent.c_str(), _PC_NAME_MAX);
  if (name_max <= 0) name_max = 255;
  for (const std::string& file : {files.json, files.csv}) {
    const std::string name = fs::path(file).filename().string();
    if (static_cast<long>(name.size()) > name_max)
      flag_error("out", out,
                 fmt::format("the file name {} is {} bytes long: this file system allows {}",
                             text_excerpt(name), name.size(), name_max));
    if (file.size() >= PATH_MAX)
      flag_error("out", out,
                 fmt::format("the path is {} bytes long: at most {}", file.size(), PATH_MAX - 1));
    if (fs::is_directory(file, ec))
      flag_error("out", out,
                 fmt::format("{} is a folder: the result cannot be written there", file));
    if (fs::exists(file, ec) && !fs::is_regular_file(file, ec))
      flag_error(
          "out", out,
          fmt::format("{} exists and is not a regular file: the result cannot replace it", file));
  }
  return files;
}

}  // namespace platoon::cli
