#pragma once
//! SIGINT / SIGTERM turn into a cancel flag that running work polls, so a run stops cleanly.

#include <atomic>

namespace platoon::cli {

//! Installs the handlers (idempotent). The first signal sets the flag; a second one exits at once.
void install_interrupt_handlers();
//! The flag to hand to RunControl::cancel.
const std::atomic<bool>& interrupt_flag();
//! Exit status for an interrupted run: 128 + signal (130 for SIGINT, 143 for SIGTERM).
int interrupted_exit_status();
//! For a process that owns its signals itself (the Python package: the interpreter's handler sees
//! Ctrl-C): sets the flag as the first signal would, without exiting on a second one.
void request_interrupt(int signal);
//! Clears the flag before the next command of such a process.
void clear_interrupt();

}  // namespace platoon::cli
