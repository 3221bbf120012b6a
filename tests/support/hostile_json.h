#pragma once
//! JSON documents that every reader of the tool must refuse cleanly (issue 9): nested far beyond
//! the depth bound, a key given twice, a NUL byte, invalid UTF-8. For tests of any command that
//! reads JSON (run --config, sweep FILE, merge --sweep): write one to a file and expect exit 2.

#include <cstddef>
#include <string>

namespace platoon::test {

//! [[[...]]] nested `depth` deep.
inline std::string deep_array_json(std::size_t depth) {
  return std::string(depth, '[') + std::string(depth, ']');
}

//! {"a": {"a": ... 1 ...}} nested `depth` deep.
inline std::string deep_object_json(std::size_t depth) {
  std::string s;
  for (std::size_t i = 0; i < depth; ++i) s += "{\"a\":";
  s += "1";
  s += std::string(depth, '}');
  return s;
}

//! An object whose key `key` appears twice (on lines 2 and 3).
inline std::string duplicate_key_json(const std::string& key = "r") {
  return "{\n  \"" + key + "\": 2,\n  \"" + key + "\": 3\n}";
}

//! A valid object followed by a NUL byte and more text.
inline std::string nul_byte_json() {
  return std::string("{\"r\": 2}\0{\"r\": 3}", 17);
}

//! A string holding a byte that is not UTF-8.
inline std::string invalid_utf8_json() {
  return "{\"name\": \"\xff\"}";
}

}  // namespace platoon::test
