//! `platoon._platoon`, the extension module of the Python package (python/platoon/): it runs a
//! `platoon` command line in this process, through the code the binary runs (cli/command_line.h),
//! and hands the interpreter what a terminal would show: the command's standard output as text,
//! its log lines (to Python's logging, logger "platoon"), its progress (to a callback), Ctrl-C
//! (KeyboardInterrupt) and its errors (InputError for bad input, exit status 2 in the binary).
//!
//! The command runs on a thread of its own with the GIL released; the calling thread wakes every
//! 50 ms to look for a signal (PyErr_CheckSignals: the interpreter's SIGINT handler only sets a
//! flag) and to pass the progress and the log on. A signal sets the command's cancel flag, which
//! every phase polls (the step loop, the block pool, the figure scripts), so the command stops
//! within a second and KeyboardInterrupt is raised once it has.

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <spdlog/sinks/base_sink.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <exception>
#include <iostream>
#include <mutex>
#include <new>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "cli/command_line.h"
#include "cli/interrupt.h"
#include "cli/logging.h"
#include "cli/progress.h"
#include "core/version.h"
#include "io/experiment_json.h"
#include "io/field_registry.h"
#include "io/json_fields.h"
#include "kernel/simulate.h"
#include "model/validation_error.h"
#include "sweep/output/aggregator.h"

namespace py = pybind11;

namespace platoon::python {

namespace {

//! A log line waiting for the calling thread: spdlog's level and the message.
struct LogLine {
  int level;
  std::string text;
};

//! The command's log lines, kept until the calling thread passes them to Python's logging (the
//! command's threads may not touch the interpreter).
class QueueSink final : public spdlog::sinks::base_sink<std::mutex> {
 public:
  std::vector<LogLine> take() {
    std::lock_guard lock(queue_mutex_);
    return std::exchange(lines_, {});
  }

 protected:
  void sink_it_(const spdlog::details::log_msg& msg) override {
    std::lock_guard lock(queue_mutex_);
    lines_.push_back(
        {static_cast<int>(msg.level), std::string(msg.payload.data(), msg.payload.size())});
  }
  void flush_() override {}

 private:
  std::mutex queue_mutex_;
  std::vector<LogLine> lines_;
};

std::shared_ptr<QueueSink>& queue_sink() {
  static auto sink = std::make_shared<QueueSink>();
  return sink;
}

//! Python's logging level for an spdlog level.
int python_level(int spdlog_level) {
  switch (static_cast<spdlog::level::level_enum>(spdlog_level)) {
    case spdlog::level::trace:
    case spdlog::level::debug:
      return 10;
    case spdlog::level::info:
      return 20;
    case spdlog::level::warn:
      return 30;
    case spdlog::level::err:
      return 40;
    default:
      return 50;
  }
}

//! The latest state of each Progress of the command, read by the calling thread.
class LatestProgress final : public cli::ProgressSink {
 public:
  struct State {
    std::string label, unit;
    std::int64_t done = 0, total = 0;
    cli::TotalKind kind = cli::TotalKind::exact;
    bool finished = false;
    std::uint64_t version = 0;  //!< counts the reports
  };
  void report(const std::string& label, const std::string& unit, std::int64_t done,
              std::int64_t total, cli::TotalKind kind, bool finished) override {
    std::lock_guard lock(mutex_);
    state_ = {label, unit, done, total, kind, finished, state_.version + 1};
  }
  State get() const {
    std::lock_guard lock(mutex_);
    return state_;
  }

 private:
  mutable std::mutex mutex_;
  State state_;
};

const char* kind_name(cli::TotalKind k) {
  switch (k) {
    case cli::TotalKind::at_least:
      return "at_least";
    case cli::TotalKind::at_most:
      return "at_most";
    case cli::TotalKind::exact:
      break;
  }
  return "exact";
}

py::object g_input_error;  //!< platoon.InputError, set by the package at import

//! Passes the queued log lines to logging.getLogger("platoon").
void forward_log(const py::object& logger) {
  for (const LogLine& line : queue_sink()->take())
    logger.attr("log")(python_level(line.level), line.text);
}

//! One command at a time: the cancel flag, the progress sink and standard output are the
//! process's (a second thread's call waits, the GIL released).
std::mutex& command_mutex() {
  static std::mutex m;
  return m;
}

//! Runs `args` (a `platoon` command line without the program name) in this process; returns
//! (exit status, standard output). See the file comment.
py::tuple command(const std::vector<std::string>& args, const py::object& progress) {
  std::unique_lock<std::mutex> one_at_a_time(command_mutex(), std::defer_lock);
  {
    py::gil_scoped_release release;
    one_at_a_time.lock();
  }
  cli::ParsedCommand cmd = cli::parse_command_line(args);
  if (cmd.early_status == 0) return py::make_tuple(0, cmd.early_text);
  if (cmd.early_status > 0) {
    PyErr_SetString(g_input_error.ptr(), cmd.early_text.c_str());
    throw py::error_already_set();
  }
  cli::setup_logging(cmd.log_level, queue_sink());
  cli::clear_interrupt();
  const py::object logger = py::module_::import("logging").attr("getLogger")("platoon");

  LatestProgress latest;
  cli::set_progress_sink(&latest);
  std::ostringstream out;
  std::streambuf* const old_out = std::cout.rdbuf(out.rdbuf());
  std::mutex m;
  std::condition_variable cv;
  bool done = false;
  int status = 1;
  std::exception_ptr failure;
  std::thread worker([&] {
    try {
      status = cmd.action();
    } catch (...) {
      failure = std::current_exception();
    }
    cli::log_repeated_warnings();
    std::lock_guard lock(m);
    done = true;
    cv.notify_all();
  });

  // What Python raised meanwhile (Ctrl-C, or the progress callback), to raise again at the end.
  PyObject *py_type = nullptr, *py_value = nullptr, *py_trace = nullptr;
  std::uint64_t shown = 0;
  {
    py::gil_scoped_release release;
    std::unique_lock lock(m);
    while (!done) {
      cv.wait_for(lock, std::chrono::milliseconds(50));
      const bool finished = done;
      lock.unlock();
      {
        py::gil_scoped_acquire acquire;
        if (!py_type && PyErr_CheckSignals() != 0) {
          PyErr_Fetch(&py_type, &py_value, &py_trace);
          cli::request_interrupt(SIGINT);
        }
        try {
          forward_log(logger);
          const LatestProgress::State s = latest.get();
          if (!progress.is_none() && s.version != shown && !py_type) {
            shown = s.version;
            progress(s.label, s.done, s.total, kind_name(s.kind), s.unit, s.finished || finished);
          }
        } catch (py::error_already_set& e) {
          if (!py_type) {
            e.restore();
            PyErr_Fetch(&py_type, &py_value, &py_trace);
            cli::request_interrupt(SIGINT);
          }
        }
      }
      lock.lock();
    }
  }
  worker.join();
  std::cout.rdbuf(old_out);
  cli::set_progress_sink(nullptr);
  forward_log(logger);
  if (py_type) {  // Ctrl-C or the callback's error: the command has stopped (Cancelled, mostly)
    PyErr_Restore(py_type, py_value, py_trace);
    throw py::error_already_set();
  }
  if (failure) {
    try {
      std::rethrow_exception(failure);
    } catch (const ValidationError& e) {
      PyErr_SetString(g_input_error.ptr(), e.what());
      throw py::error_already_set();
    } catch (const Cancelled&) {
      PyErr_SetNone(PyExc_KeyboardInterrupt);  // a signal reached the command's own handler
      throw py::error_already_set();
    } catch (const std::bad_alloc&) {
      PyErr_SetString(PyExc_MemoryError,
                      "out of memory: lower followers, threads, or the number of jobs, D0 values "
                      "or samples");
      throw py::error_already_set();
    } catch (const std::exception& e) {
      PyErr_SetString(PyExc_RuntimeError, e.what());
      throw py::error_already_set();
    }
  }
  return py::make_tuple(status, out.str());
}

const char* field_kind_name(FieldKind k) {
  switch (k) {
    case FieldKind::number:
      return "number";
    case FieldKind::integer:
      return "integer";
    case FieldKind::unsigned_integer:
      return "unsigned_integer";
    case FieldKind::boolean:
      return "boolean";
    case FieldKind::choice:
      return "choice";
    case FieldKind::number_list:
      return "number_list";
    case FieldKind::integer_list:
      return "integer_list";
  }
  return "number";
}

//! The registry (io/field_registry.h) as JSON text: one object per field, in column order, with
//! its default (null where the default experiment does not have it); the second spellings.
std::string registry_json() {
  const Experiment defaults;
  nlohmann::json fields = nlohmann::json::array();
  for (const FieldSpec& f : experiment_fields()) {
    nlohmann::json j = {{"key", f.key},
                        {"flag", f.flag},
                        {"column", f.column},
                        {"kind", field_kind_name(f.kind)},
                        {"unit", f.unit},
                        {"help", f.help},
                        {"choices", f.choices},
                        {"list_size", f.list_size},
                        {"also_sets", f.also_sets},
                        {"present_mode", f.present_mode},
                        {"blank_at_default", f.blank_at_default},
                        {"allowed", f.allowed_phrase()}};
    j["default"] = f.get && f.is_present(defaults) ? f.get(defaults) : nlohmann::json(nullptr);
    fields.push_back(std::move(j));
  }
  nlohmann::json spellings = nlohmann::json::array();
  for (const FieldSpelling& s : field_spellings())
    spellings.push_back({{"key", s.key}, {"flag", s.flag}, {"canonical", s.canonical}});
  return nlohmann::json({{"fields", fields},
                         {"spellings", spellings},
                         {"defaults", experiment_to_json(defaults)}})
      .dump();
}

}  // namespace

}  // namespace platoon::python

PYBIND11_MODULE(_platoon, m) {
  using namespace platoon;
  m.doc() = "platoon's engine in this process (the package `platoon` wraps it)";
  m.def("command", &python::command, py::arg("args"), py::arg("progress") = py::none(),
        "Runs a platoon command line (without the program name) in this process; returns "
        "(exit status, standard output)");
  m.def("registry_json", &python::registry_json, "The field registry as JSON text");
  m.def("command_flags", &cli::subcommand_flags, py::arg("subcommand"),
        "The long flags of a subcommand, without their dashes");
  m.def("nearest", &nearest_key, py::arg("name"), py::arg("candidates"),
        "The candidate nearest to name (the rule of the binary's suggestions)");
  m.def(
      "column_doc",
      [](const std::string& column, bool target) {
        const ColumnDoc d = sweep_column_doc(column, target);
        return py::make_tuple(d.unit, d.description);
      },
      py::arg("column"), py::arg("target") = false,
      "(unit, description) of a table column, as the data dictionary writes it");
  m.def("set_input_error", [](py::object type) { python::g_input_error = std::move(type); });
  m.attr("version") = tool_version();
  m.attr("git_commit") = git_commit();
  m.attr("model_version") = kModelVersion;
  m.attr("schema_version") = kSchemaVersion;
  // The interpreter may end with the error type still held: let it go before Python does.
  py::module_::import("atexit").attr("register")(
      py::cpp_function([] { python::g_input_error = py::object(); }));
}
