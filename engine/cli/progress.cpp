#include "cli/progress.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>

#include "cli/logging.h"

namespace platoon::cli {

namespace {

std::atomic<ProgressSink*> g_sink{nullptr};

}  // namespace

void set_progress_sink(ProgressSink* sink) {
  g_sink.store(sink);
}

Progress::Progress(std::string label, std::int64_t total, std::string unit)
    : Progress(std::move(label), total, std::move(unit), isatty(STDERR_FILENO) == 1) {}

Progress::Progress(std::string label, std::int64_t total, std::string unit, bool interactive,
                   std::chrono::milliseconds log_interval)
    : label_(std::move(label)),
      unit_(std::move(unit)),
      total_(total),
      interactive_(interactive),
      log_interval_(log_interval),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_),
      sink_(g_sink.load()) {}

Progress::~Progress() {
  try {
    finish();
  } catch (...) {
  }
}

std::int64_t Progress::done() const {
  std::lock_guard lock(mutex_);
  return done_;
}

std::string Progress::short_count(double x) {
  const char* suffix[] = {"", "k", "M", "G", "T", "P"};
  int k = 0;
  while (std::abs(x) >= 1000 && k < 5) x /= 1000, ++k;
  if (k == 0) return fmt::format("{:.0f}", x);
  const int decimals = x < 10 ? 2 : x < 100 ? 1 : 0;
  return fmt::format("{:.{}f}{}", x, decimals, suffix[k]);
}

std::string Progress::short_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const auto s = static_cast<std::int64_t>(std::llround(seconds));
  if (s < 60) return fmt::format("{}s", s);
  if (s < 3600) return fmt::format("{}m{:02}s", s / 60, s % 60);
  return fmt::format("{}h{:02}m", s / 3600, (s % 3600) / 60);
}

std::string Progress::render(std::int64_t done, double elapsed_s, bool with_bar) const {
  const std::int64_t total = std::max(total_, done);  // never "468/42"
  const double frac =
      total > 0 ? std::min(1.0, static_cast<double>(done) / static_cast<double>(total)) : 1.0;
  const double rate = elapsed_s > 0 ? static_cast<double>(done) / elapsed_s : 0.0;
  const double left_s = rate > 0 ? static_cast<double>(total - done) / rate : NAN;
  std::string bar;
  if (with_bar) {
    constexpr int width = 28;
    const int full = static_cast<int>(frac * width);
    bar = fmt::format("[{:#<{}}{:.<{}}] ", "", full, "", width - full);
  }
  std::string percent, total_text = short_count(static_cast<double>(total)), left;
  switch (kind_) {
    case TotalKind::exact:
      percent = fmt::format("{:5.1f}%  ", 100 * frac);
      left = done >= total ? "0s left" : short_duration(left_s) + " left";
      break;
    case TotalKind::at_least:  // the known work; what follows it is not known yet
      total_text += "+";
      left = done >= total || !std::isfinite(left_s)
                 ? "time left unknown (more may follow)"
                 : "at least " + short_duration(left_s) + " left";
      break;
    case TotalKind::at_most:  // a cap: the work may end well before it
      total_text += " max";
      left = done >= total ? "0s left" : "at most " + short_duration(left_s) + " left";
      break;
  }
  return fmt::format("{}: {}{}{}/{} {}  {}/s  {}", label_, bar, percent,
                     short_count(static_cast<double>(done)), total_text, unit_, short_count(rate),
                     left);
}

void Progress::draw_locked(bool final_line) {
  if (sink_) {
    sink_->report(label_, unit_, done_, std::max(total_, done_), kind_, final_line);
    return;
  }
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (interactive_) {
    if (final_line) {
      if (drawn_) std::fputs("\r\033[K", stderr);  // leave the terminal clean for the table
    } else {
      std::fprintf(stderr, "\r\033[K%s", render(done_, elapsed, true).c_str());
      drawn_ = true;
    }
    std::fflush(stderr);
  } else if (auto log = spdlog::get(kLoggerName)) {
    if (final_line && kind_ == TotalKind::exact)
      log->info(
          "{}: {} of {} {} done in {} ({}/s)", label_, short_count(static_cast<double>(done_)),
          short_count(static_cast<double>(std::max(total_, done_))), unit_, short_duration(elapsed),
          short_count(elapsed > 0 ? static_cast<double>(done_) / elapsed : 0.0));
    else if (final_line)  // the total was a bound: the count done is the fact
      log->info("{}: {} {} done in {} ({}/s)", label_, short_count(static_cast<double>(done_)),
                unit_, short_duration(elapsed),
                short_count(elapsed > 0 ? static_cast<double>(done_) / elapsed : 0.0));
    else
      log->info("{}", render(done_, elapsed, false));
  }
}

void Progress::add(std::int64_t items) {
  std::lock_guard lock(mutex_);
  if (finished_) return;
  done_ += items;
  if (sink_) {  // the sink decides how often to show it
    draw_locked(false);
    return;
  }
  const auto now = std::chrono::steady_clock::now();
  const auto interval = interactive_ ? std::chrono::milliseconds(100) : log_interval_;
  if (now - last_draw_ >= interval) {
    last_draw_ = now;
    draw_locked(false);
  }
}

void Progress::add_total(std::int64_t items) {
  std::lock_guard lock(mutex_);
  total_ += items;
  if (sink_ && !finished_) draw_locked(false);
}

void Progress::set_total_kind(TotalKind kind) {
  std::lock_guard lock(mutex_);
  kind_ = kind;
}

void Progress::finish() {
  std::lock_guard lock(mutex_);
  if (finished_) return;
  finished_ = true;
  draw_locked(true);
}

}  // namespace platoon::cli
