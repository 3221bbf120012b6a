#pragma once
//! JSON text in and out of files, with positions in errors: malformed input is reported as
//! `where:line:column: ...`, and a field can be traced back to the line that sets it.

#include <nlohmann/json.hpp>
#include <string>

#include "model/validate.h"

namespace platoon {

//! The whole content of a file, or of standard input for "-"; throws ValidationError naming the
//! path.
std::string read_text_file(const std::string& path);

//! Parses JSON; throws ValidationError "<where>:<line>:<column>: malformed JSON: ..." on bad text.
nlohmann::json parse_json_text(const std::string& text, const std::string& where);

//! Line (from 1) and column (from 1) of a byte offset in a text.
std::pair<int, int> line_and_column(const std::string& text, std::size_t offset);

//! The line (from 1) where the last component of a dotted field path ("pmf.sigma" -> "sigma",
//! "D0[2]" -> "D0") appears as a key in the text, or 0 when it does not (a default, a flag).
int line_of_field(const std::string& text, const std::string& field);

//! A FieldError re-pointed at the line of `text` that sets its field, when there is one:
//! "<where>:<line>: <detail>". Other errors come back unchanged.
FieldError with_line(const FieldError& e, const std::string& text);

}  // namespace platoon
