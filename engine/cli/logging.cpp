#include "cli/logging.h"

#include <fmt/format.h>
#include <spdlog/sinks/base_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <memory>

namespace platoon::cli {

namespace {

bool is_hex(char c) {
  return std::isdigit(static_cast<unsigned char>(c)) || (c >= 'a' && c <= 'f');
}

bool is_word(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.';
}

//! A warning longer than this is cut in the held-back line (the first one was printed whole).
constexpr std::size_t kRepeatEcho = 200;

//! The command's deduplicator: the sink consults it, log_repeated_warnings() empties it.
WarningDeduplicator& command_dedup() {
  static WarningDeduplicator d;
  return d;
}

//! Set while log_repeated_warnings() writes its lines.
thread_local bool bypass_dedup = false;

//! Forwards to the stderr sink every message but a warning of a class already printed.
class DedupSink final : public spdlog::sinks::base_sink<std::mutex> {
 public:
  explicit DedupSink(spdlog::sink_ptr inner) : inner_(std::move(inner)) {}

 protected:
  void sink_it_(const spdlog::details::log_msg& msg) override {
    if (msg.level == spdlog::level::warn && !bypass_dedup &&
        !command_dedup().admit(std::string(msg.payload.data(), msg.payload.size())))
      return;
    inner_->log(msg);
  }
  void flush_() override { inner_->flush(); }
  void set_pattern_(const std::string& pattern) override { inner_->set_pattern(pattern); }
  void set_formatter_(std::unique_ptr<spdlog::formatter> f) override {
    inner_->set_formatter(std::move(f));
  }

 private:
  spdlog::sink_ptr inner_;
};

}  // namespace

std::string WarningDeduplicator::message_class(const std::string& m) {
  std::string out;
  out.reserve(m.size());
  std::size_t i = 0;
  const auto starts_number = [&](std::size_t k) {
    if (k >= m.size()) return false;
    if (std::isdigit(static_cast<unsigned char>(m[k]))) return true;
    return (m[k] == '-' || m[k] == '+' || m[k] == '.') && k + 1 < m.size() &&
           std::isdigit(static_cast<unsigned char>(m[k + 1])) && (k == 0 || !is_word(m[k - 1]));
  };
  while (i < m.size()) {
    // A path (a word with a '/' and a letter) is kept whole: a damaged block per file is news.
    if (i == 0 || m[i - 1] == ' ') {
      const std::size_t end = std::min(m.find(' ', i), m.size());
      const auto first = m.begin() + static_cast<std::ptrdiff_t>(i);
      const auto last = m.begin() + static_cast<std::ptrdiff_t>(end);
      if (std::find(first, last, '/') != last && std::any_of(first, last, [](char c) {
            return std::isalpha(static_cast<unsigned char>(c));
          })) {
        out.append(first, last);
        i = end;
        continue;
      }
    }
    // A 16-digit hex id (a job id) as a word of its own.
    if ((i == 0 || !is_word(m[i - 1])) && i + 16 <= m.size() &&
        std::all_of(m.begin() + static_cast<std::ptrdiff_t>(i),
                    m.begin() + static_cast<std::ptrdiff_t>(i + 16), is_hex) &&
        (i + 16 == m.size() || !is_word(m[i + 16]))) {
      out += '#';
      i += 16;
      continue;
    }
    // The value of a key=value setting (a job's label: "r=2 integrator=exact").
    if (m[i] == '=' && i > 0 && is_word(m[i - 1]) && i + 1 < m.size() && m[i + 1] != ' ' &&
        m[i + 1] != '=') {
      out += "=#";
      ++i;
      while (i < m.size() && m[i] != ' ' && m[i] != ',' && m[i] != ';' && m[i] != ')') ++i;
      continue;
    }
    if (starts_number(i) && (i == 0 || !std::isalpha(static_cast<unsigned char>(m[i - 1])))) {
      out += '#';
      if (!std::isdigit(static_cast<unsigned char>(m[i]))) ++i;
      while (i < m.size() && (std::isdigit(static_cast<unsigned char>(m[i])) || m[i] == '.')) ++i;
      if (i + 1 < m.size() && (m[i] == 'e' || m[i] == 'E') &&
          (std::isdigit(static_cast<unsigned char>(m[i + 1])) || m[i + 1] == '-' ||
           m[i + 1] == '+')) {
        i += 2;
        while (i < m.size() && std::isdigit(static_cast<unsigned char>(m[i]))) ++i;
      }
      continue;
    }
    out += m[i++];
  }
  return out;
}

bool WarningDeduplicator::admit(const std::string& message) {
  const std::string key = message_class(message);
  std::lock_guard lock(m_);
  auto [it, fresh] = seen_.try_emplace(key);
  if (fresh) {
    it->second.first = message;
    it->second.order = seen_.size();
    return true;
  }
  ++it->second.repeats;
  return false;
}

std::vector<std::string> WarningDeduplicator::take_repeats() {
  std::vector<const Seen*> repeated;
  std::lock_guard lock(m_);
  for (const auto& [key, s] : seen_)
    if (s.repeats > 0) repeated.push_back(&s);
  std::sort(repeated.begin(), repeated.end(),
            [](const Seen* a, const Seen* b) { return a->order < b->order; });
  std::vector<std::string> out;
  for (const Seen* s : repeated) {
    const std::string first =
        s->first.size() > kRepeatEcho ? s->first.substr(0, kRepeatEcho) + "..." : s->first;
    out.push_back(fmt::format("{} (and {} more like it)", first, s->repeats));
  }
  seen_.clear();
  return out;
}

void log_repeated_warnings() {
  const std::vector<std::string> lines = command_dedup().take_repeats();
  auto logger = spdlog::get(kLoggerName);
  if (lines.empty() || !logger) return;
  // Each line names a class printed once already: written past the deduplicator.
  bypass_dedup = true;
  for (const auto& line : lines) logger->warn("{}", line);
  bypass_dedup = false;
  logger->flush();
}

void setup_logging(const std::string& level) {
  setup_logging(level, nullptr);
}

void setup_logging(const std::string& level, std::shared_ptr<spdlog::sinks::sink> inner) {
  auto logger = spdlog::get(kLoggerName);
  if (!logger) {
    if (!inner) inner = std::make_shared<spdlog::sinks::stderr_color_sink_mt>();
    auto sink = std::make_shared<DedupSink>(std::move(inner));
    logger = std::make_shared<spdlog::logger>(kLoggerName, sink);
    spdlog::register_logger(logger);
    // Registered after the logger and the deduplicator exist, so that it runs before either is
    // destroyed (statics and atexit handlers end in the reverse order of their start).
    command_dedup();
    std::atexit([] { log_repeated_warnings(); });
  }
  logger->set_pattern("[%H:%M:%S] [%^%l%$] %v");
  logger->set_level(spdlog::level::from_str(level));
  spdlog::set_default_logger(logger);
}

}  // namespace platoon::cli
