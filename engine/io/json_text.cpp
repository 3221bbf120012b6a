#include "io/json_text.h"

#include <fmt/format.h>
#include <poll.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <map>
#include <vector>

#include "io/json_fields.h"
#include "kernel/simulate.h"

namespace platoon {

namespace {

std::string size_phrase(std::size_t bytes) {
  if (bytes % (std::size_t{1} << 20) == 0) return fmt::format("{} MiB", bytes >> 20);
  return fmt::format("{} bytes", bytes);
}

std::string read_stdin(std::size_t max_bytes, const std::atomic<bool>* cancel) {
  std::string s;
  char buf[1 << 16];
  for (;;) {
    if (cancel && cancel->load()) throw Cancelled();
    pollfd p{STDIN_FILENO, POLLIN, 0};
    const int ready = poll(&p, 1, 100);  // wake up every 0.1 s to look at the cancel flag
    if (ready < 0) {
      if (errno == EINTR) continue;
      throw ValidationError(fmt::format("<stdin>: cannot read: {}", std::strerror(errno)));
    }
    if (ready == 0) continue;
    const ssize_t n = ::read(STDIN_FILENO, buf, sizeof buf);
    if (n < 0) {
      if (errno == EINTR || errno == EAGAIN) continue;
      throw ValidationError(fmt::format("<stdin>: cannot read: {}", std::strerror(errno)));
    }
    if (n == 0) break;
    s.append(buf, static_cast<std::size_t>(n));
    if (s.size() > max_bytes)
      throw ValidationError(fmt::format("<stdin>: more than {}: an input may hold at most {}",
                                        size_phrase(max_bytes), size_phrase(max_bytes)));
  }
  if (cancel && cancel->load()) throw Cancelled();
  return s;
}

}  // namespace

std::string read_text_file(const std::string& path, std::size_t max_bytes,
                           const std::atomic<bool>* cancel) {
  if (path == "-") return read_stdin(max_bytes, cancel);
  const std::string shown = text_excerpt(path);  // a path as long as PATH_MAX is echoed cut
  struct stat st {};
  if (path.empty()) throw ValidationError("\"\": cannot open for reading: an empty file name");
  if (stat(path.c_str(), &st) != 0)
    throw ValidationError(
        fmt::format("{}: cannot open for reading: {}", shown, std::strerror(errno)));
  if (S_ISDIR(st.st_mode))
    throw ValidationError(fmt::format("{}: is a folder, not a file: expected a JSON file", shown));
  if (!S_ISREG(st.st_mode))
    throw ValidationError(fmt::format(
        "{}: is not a regular file (a FIFO, a device or a socket): expected a JSON file, or - "
        "for standard input",
        shown));
  if (static_cast<std::uint64_t>(st.st_size) > max_bytes)
    throw ValidationError(fmt::format("{}: is {} bytes: an input may hold at most {}", shown,
                                      st.st_size, size_phrase(max_bytes)));
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw ValidationError(
        fmt::format("{}: cannot open for reading: {}", shown, std::strerror(errno)));
  // The size seen plus one byte, growing (up to max_bytes + 1) only while the file grows: a buffer
  // of max_bytes at once zero-fills 64 MiB, a quarter of a second for every sweep file and config.
  std::string s;
  std::size_t got = 0;
  std::size_t room = std::min<std::size_t>(max_bytes, static_cast<std::size_t>(st.st_size)) + 1;
  for (;;) {
    s.resize(room);
    in.read(s.data() + got, static_cast<std::streamsize>(room - got));
    if (in.bad())
      throw ValidationError(fmt::format("{}: cannot read: {}", shown, std::strerror(errno)));
    got += static_cast<std::size_t>(in.gcount());
    if (got < room || room > max_bytes) break;
    room = std::min(max_bytes + 1, 2 * room);
  }
  s.resize(got);
  if (s.size() > max_bytes)  // it grew while we read it
    throw ValidationError(fmt::format("{}: more than {}: an input may hold at most that", shown,
                                      size_phrase(max_bytes)));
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

namespace {

[[noreturn]] void text_fail(const std::string& text, const std::string& where, std::size_t at,
                            const std::string& what) {
  const auto [line, col] = line_and_column(text, at);
  throw ValidationError(fmt::format("{}:{}:{}: {}", where, line, col, what));
}

//! What nlohmann's DOM parser does not check, checked without building anything: NUL bytes,
//! nesting depth (before recursion could exhaust the stack) and keys repeated in one object.
//! Syntax errors are left to the parser, which reports them with their position.
void prescan(const std::string& text, const std::string& where, const JsonLimits& limits) {
  if (const auto nul = text.find('\0'); nul != std::string::npos)
    text_fail(text, where, nul, "malformed JSON: a NUL byte (JSON text may not contain one)");
  struct Frame {
    bool object;
    bool expect_key;
    std::map<std::string, std::size_t> keys;  //!< key -> offset of its first occurrence
  };
  std::vector<Frame> stack;
  const std::size_t n = text.size();
  for (std::size_t i = 0; i < n; ++i) {
    const char c = text[i];
    if (c == '"') {
      std::size_t j = i + 1;
      while (j < n && text[j] != '"') j += text[j] == '\\' ? 2 : 1;
      if (j >= n) return;  // unterminated: the parser says where
      if (!stack.empty() && stack.back().object && stack.back().expect_key) {
        std::string key;
        try {
          key = nlohmann::json::parse(text.substr(i, j - i + 1)).get<std::string>();
        } catch (const nlohmann::json::exception&) {
          return;  // a malformed string: the parser says where
        }
        const auto [it, fresh] = stack.back().keys.emplace(key, i);
        if (!fresh)
          text_fail(text, where, i,
                    fmt::format("malformed JSON: duplicate key \"{}\" (first at line {}): each key "
                                "may appear once in an object",
                                key, line_and_column(text, it->second).first));
        stack.back().expect_key = false;
      }
      i = j;
    } else if (c == '{' || c == '[') {
      if (stack.size() >= static_cast<std::size_t>(limits.max_depth))
        text_fail(text, where, i,
                  fmt::format("malformed JSON: nested deeper than {} levels of objects and lists",
                              limits.max_depth));
      stack.push_back({c == '{', c == '{', {}});
    } else if (c == '}' || c == ']') {
      if (stack.empty()) return;
      stack.pop_back();
    } else if (c == ',') {
      if (!stack.empty() && stack.back().object) stack.back().expect_key = true;
    }
  }
}

}  // namespace

nlohmann::json parse_json_text(const std::string& text, const std::string& where,
                               const JsonLimits& limits) {
  if (text.size() > limits.max_bytes)
    throw ValidationError(fmt::format("{}: {} bytes: a JSON input may hold at most {}", where,
                                      text.size(), size_phrase(limits.max_bytes)));
  prescan(text, where, limits);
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

namespace {

//! Walks a JSON text that parsed, without building it, to find where a path's value starts.
class PathLocator {
 public:
  PathLocator(const std::string& t, const std::vector<JsonPathStep>& path) : t_(t), path_(path) {}

  //! The offset of the value at the path, or npos.
  std::size_t find() { return value_at(0); }

 private:
  void skip_space() {
    while (i_ < t_.size() && std::isspace(static_cast<unsigned char>(t_[i_]))) ++i_;
  }
  std::string read_string() {  // at '"'; the raw text between the quotes
    std::string out;
    for (++i_; i_ < t_.size() && t_[i_] != '"'; ++i_) {
      if (t_[i_] == '\\' && i_ + 1 < t_.size()) out += t_[i_++];
      out += t_[i_];
    }
    ++i_;
    return out;
  }
  void skip_value() {
    skip_space();
    if (i_ >= t_.size()) return;
    if (t_[i_] == '"') {
      read_string();
      return;
    }
    if (t_[i_] != '{' && t_[i_] != '[') {
      while (i_ < t_.size() && t_[i_] != ',' && t_[i_] != '}' && t_[i_] != ']' &&
             !std::isspace(static_cast<unsigned char>(t_[i_])))
        ++i_;
      return;
    }
    int depth = 0;
    while (i_ < t_.size()) {
      const char c = t_[i_];
      if (c == '"') {
        read_string();
        continue;
      }
      if (c == '{' || c == '[') ++depth;
      if (c == '}' || c == ']') --depth;
      ++i_;
      if (depth == 0) return;
    }
  }
  std::size_t value_at(std::size_t depth) {
    skip_space();
    if (depth == path_.size()) return i_;
    if (i_ >= t_.size()) return std::string::npos;
    const JsonPathStep& step = path_[depth];
    if (t_[i_] == '{' && !step.is_index) {
      ++i_;
      for (;;) {
        skip_space();
        if (i_ >= t_.size() || t_[i_] == '}') return std::string::npos;
        if (t_[i_] == ',') {
          ++i_;
          continue;
        }
        const std::string key = read_string();
        skip_space();
        ++i_;  // ':'
        if (key == step.key) return value_at(depth + 1);
        skip_value();
      }
    }
    if (t_[i_] == '[' && step.is_index) {
      ++i_;
      for (std::size_t k = 0;; ++k) {
        skip_space();
        if (i_ >= t_.size() || t_[i_] == ']') return std::string::npos;
        if (k == step.index) return value_at(depth + 1);
        skip_value();
        skip_space();
        if (i_ < t_.size() && t_[i_] == ',') ++i_;
      }
    }
    return std::string::npos;
  }

  const std::string& t_;
  const std::vector<JsonPathStep>& path_;
  std::size_t i_ = 0;
};

}  // namespace

int line_of_json_path(const std::string& text, const std::vector<JsonPathStep>& path) {
  const std::size_t at = PathLocator(text, path).find();
  return at == std::string::npos || at >= text.size() ? 0 : line_and_column(text, at).first;
}

FieldError with_line(const FieldError& e, const std::string& text) {
  const int line = line_of_field(text, e.field());
  if (line == 0) return e;
  return FieldError(e.field(), fmt::format("{}:{}", e.where(), line), e.detail());
}

}  // namespace platoon
