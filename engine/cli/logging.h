#pragma once
//! The one named logger of the command ("platoon"), on stderr, and the rule that a run prints each
//! warning once: a warning of the same class as one printed before (the same text once numbers,
//! ids and key=value settings are set aside, paths kept: "job 3 (r=2): gains ... outside the
//! region" and "job 7 (r=3): gains ... outside the region" are one class) is counted, not printed,
//! and the end of the run says how many were held back: `<the first one> (and 27 more like it)`.

#include <cstddef>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace spdlog::sinks {
class sink;
}  // namespace spdlog::sinks

namespace platoon::cli {

inline constexpr const char* kLoggerName = "platoon";
//! Creates the logger (stderr, colour on a terminal) at the given level; its warnings are
//! deduplicated (WarningDeduplicator) and the held-back counts are logged when the process exits
//! (or earlier by log_repeated_warnings()).
void setup_logging(const std::string& level);
//! The same with the lines written to `sink` instead of stderr (the Python package hands them to
//! the interpreter's logging); the first call creates the logger, a later one sets the level.
void setup_logging(const std::string& level, std::shared_ptr<spdlog::sinks::sink> sink);

//! Logs, once, a line per warning class that was held back (`... (and N more like it)`), then
//! forgets them. Called at exit; callable earlier (the end of a command).
void log_repeated_warnings();

//! Which warnings to print: the first of each class. Thread-safe.
class WarningDeduplicator {
 public:
  //! The class of a message: numbers (-1.5e3, 0.92, 468/42), 16-digit hex ids and the values of
  //! key=value settings replaced by '#'; a path (a word with a '/' and a letter) is kept whole, so
  //! that a warning about each of several files is printed for each.
  static std::string message_class(const std::string& message);
  //! True for the first message of its class (print it); false for a later one (counted).
  bool admit(const std::string& message);
  //! One line per class with messages held back, in the order the classes first came:
  //! `<first message> (and N more like it)`; then forgets the counts.
  std::vector<std::string> take_repeats();

 private:
  struct Seen {
    std::string first;
    std::size_t order = 0, repeats = 0;
  };
  std::mutex m_;
  std::map<std::string, Seen> seen_;  //!< class -> its first message and the repeats
};

}  // namespace platoon::cli
