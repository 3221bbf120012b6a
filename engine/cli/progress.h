#pragma once
//! Progress of a long run on stderr: a bar (items done, rate, time left) redrawn in place when
//! stderr is a terminal, a plain log line every few seconds otherwise. Thread-safe: add() may be
//! called from worker threads (RunControl::on_samples_done). Generic: samples of a run, jobs of a
//! sweep.
//!
//! The line says only what it knows. The count shown never passes the total (a total found too
//! small grows to the count). Under a precision target the total is not known in advance: a sweep
//! learns each round's work as it goes (TotalKind::at_least: "1.2k/2.7k+ samples ... at least 5s
//! left", no percentage), a run knows only its cap (TotalKind::at_most: "1.2k/100k max samples ...
//! at most 5m30s left"); an exact total gives the percentage and "5s left".

#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>

namespace platoon::cli {

//! What the total of a Progress is.
enum class TotalKind {
  exact,     //!< the work to do
  at_least,  //!< the work known so far; more may be added (add_total)
  at_most,   //!< a cap: the work may end before it
};

//! Where every Progress reports instead of drawing, when one is set: a process that shows progress
//! itself (the Python package hands it to a callback). report() is called from whichever thread
//! adds work, one call at a time per Progress.
struct ProgressSink {
  virtual ~ProgressSink() = default;
  //! `label`'s work: `done` of `total` `unit` (what the total is: `kind`); `finished` once, last.
  virtual void report(const std::string& label, const std::string& unit, std::int64_t done,
                      std::int64_t total, TotalKind kind, bool finished) = 0;
};

//! Makes the Progress objects made from now on report to `sink` (nullptr: draw on stderr, the
//! default); the sink must outlive them.
void set_progress_sink(ProgressSink* sink);

class Progress {
 public:
  //! `label` prefixes every line ("run", "sweep"); `unit` names the items ("samples", "jobs").
  //! `interactive` defaults to isatty(stderr).
  Progress(std::string label, std::int64_t total, std::string unit = "samples");
  Progress(std::string label, std::int64_t total, std::string unit, bool interactive,
           std::chrono::milliseconds log_interval = std::chrono::seconds(5));
  ~Progress();  //!< calls finish()
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  //! Records `items` more done; redraws at most every 100 ms (terminal) or `log_interval` (log).
  void add(std::int64_t items);
  //! `items` more to do than the total said (work found on the way: a precision target's rounds).
  void add_total(std::int64_t items);
  //! What the total is (exact unless told otherwise).
  void set_total_kind(TotalKind kind);
  //! Clears the bar (terminal) or logs the final line (log); idempotent.
  void finish();
  std::int64_t done() const;

  //! "1.2k", "3.4M": short counts for the bar.
  static std::string short_count(double x);
  //! "42s", "3m05s", "2h10m".
  static std::string short_duration(double seconds);
  //! The line shown for a state (public for tests): label, bar or percent, counts, rate, time left.
  std::string render(std::int64_t done, double elapsed_s, bool with_bar) const;

 private:
  void draw_locked(bool final_line);

  std::string label_, unit_;
  std::int64_t total_;
  TotalKind kind_ = TotalKind::exact;
  bool interactive_;
  std::chrono::milliseconds log_interval_;
  std::chrono::steady_clock::time_point start_, last_draw_;
  std::int64_t done_ = 0;
  bool finished_ = false;
  bool drawn_ = false;
  ProgressSink* sink_ = nullptr;  //!< the sink set when this was made, if any
  mutable std::mutex mutex_;
};

}  // namespace platoon::cli
