#pragma once
//! JSON text in and out of files, with positions in errors: malformed input is reported as
//! `where:line:column: ...`, and a field can be traced back to the line that sets it.
//!
//! Every document the tool reads goes through read_text_file and parse_json_text, which bound it:
//! at most kMaxInputBytes, nested at most kMaxJsonDepth deep (checked before any tree is built, so
//! a hostile file cannot exhaust the stack), no NUL byte, no key twice in one object, valid UTF-8.

#include <atomic>
#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "model/validate.h"

namespace platoon {

//! Largest input document (a config, a pmf, a sweep file, a job file): 64 MiB.
inline constexpr std::size_t kMaxInputBytes = std::size_t{64} << 20;
//! Deepest nesting of objects and lists in a document.
inline constexpr int kMaxJsonDepth = 64;

//! What parse_json_text accepts.
struct JsonLimits {
  std::size_t max_bytes = kMaxInputBytes;
  int max_depth = kMaxJsonDepth;
};

//! The whole content of a regular file, or of standard input for "-". Throws ValidationError
//! naming the path when it cannot be opened, is a folder, a FIFO or a device, or holds more than
//! `max_bytes`. Standard input is read so that a set `cancel` flag (SIGINT) is seen within 0.1 s
//! even while nothing arrives: it then throws Cancelled (kernel/simulate.h), which the command
//! turns into exit status 130.
std::string read_text_file(const std::string& path, std::size_t max_bytes = kMaxInputBytes,
                           const std::atomic<bool>* cancel = nullptr);

//! Parses JSON within `limits`; throws ValidationError "<where>:<line>:<column>: ..." on malformed
//! text, a NUL byte, invalid UTF-8, a key repeated in one object (naming it and its first line),
//! nesting deeper than limits.max_depth, or more than limits.max_bytes.
nlohmann::json parse_json_text(const std::string& text, const std::string& where,
                               const JsonLimits& limits = {});

//! Line (from 1) and column (from 1) of a byte offset in a text.
std::pair<int, int> line_and_column(const std::string& text, std::size_t offset);

//! The line (from 1) where the last component of a dotted field path ("pmf.sigma" -> "sigma",
//! "D0[2]" -> "D0") appears as a key in the text, or 0 when it does not (a default, a flag).
int line_of_field(const std::string& text, const std::string& field);

//! One step of a path into a JSON document: a key of an object, or an index into an array.
struct JsonPathStep {
  std::string key;        //!< when !is_index
  std::size_t index = 0;  //!< when is_index
  bool is_index = false;
};

//! The line (from 1) where the value at `path` starts in `text` (a document parse_json_text
//! accepted), or 0 when there is none. One pass, stopping at the value.
int line_of_json_path(const std::string& text, const std::vector<JsonPathStep>& path);

//! A FieldError re-pointed at the line of `text` that sets its field, when there is one:
//! "<where>:<line>: <detail>". Other errors come back unchanged.
FieldError with_line(const FieldError& e, const std::string& text);

}  // namespace platoon
