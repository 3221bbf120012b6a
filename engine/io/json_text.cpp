#include "io/json_text.h"

#include <fmt/format.h>

#include <cctype>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>

namespace platoon {

std::string read_text_file(const std::string& path) {
  if (path == "-") {
    std::ostringstream ss;
    ss << std::cin.rdbuf();
    return ss.str();
  }
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw ValidationError(
        fmt::format("{}: cannot open for reading: {}", path, std::strerror(errno)));
  std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad())
    throw ValidationError(fmt::format("{}: cannot read: {}", path, std::strerror(errno)));
  return s;
}

std::pair<int, int> line_and_column(const std::string& text, std::size_t offset) {
  int line = 1, col = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return {line, col};
}

nlohmann::json parse_json_text(const std::string& text, const std::string& where) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // e.byte is the 1-based position of the character that broke the parse.
    const std::size_t at = e.byte > 0 ? e.byte - 1 : 0;
    const auto [line, col] = line_and_column(text, at);
    std::string what = e.what();
    // nlohmann's message reads "[json.exception.parse_error.101] parse error at line 1, column 2:
    // ...".
    const auto colon = what.find(": ");
    if (colon != std::string::npos) what = what.substr(colon + 2);
    throw ValidationError(fmt::format("{}:{}:{}: malformed JSON: {}", where, line, col, what));
  } catch (const nlohmann::json::exception& e) {
    // e.g. a number too large for a double ("1e999").
    throw ValidationError(fmt::format("{}: malformed JSON: {}", where, e.what()));
  }
}

int line_of_field(const std::string& text, const std::string& field) {
  std::string key = field;
  const auto dot = key.rfind('.');
  if (dot != std::string::npos) key = key.substr(dot + 1);
  const auto bracket = key.find('[');
  if (bracket != std::string::npos) key = key.substr(0, bracket);
  if (key.empty()) return 0;
  const std::string quoted = "\"" + key + "\"";
  for (std::size_t pos = text.find(quoted); pos != std::string::npos;
       pos = text.find(quoted, pos + 1)) {
    std::size_t after = pos + quoted.size();
    while (after < text.size() && std::isspace(static_cast<unsigned char>(text[after]))) ++after;
    if (after < text.size() && text[after] == ':') return line_and_column(text, pos).first;
  }
  return 0;
}

FieldError with_line(const FieldError& e, const std::string& text) {
  const int line = line_of_field(text, e.field());
  if (line == 0) return e;
  return FieldError(e.field(), fmt::format("{}:{}", e.where(), line), e.detail());
}

}  // namespace platoon
