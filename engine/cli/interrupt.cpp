#include "cli/interrupt.h"

#include <csignal>
#include <unistd.h>

namespace platoon::cli {

namespace {

std::atomic<bool> g_flag{false};
volatile std::sig_atomic_t g_signal = 0;

extern "C" void on_signal(int sig) {
  if (g_flag.load()) _exit(128 + sig);  // second signal: the user really wants out
  g_signal = sig;
  g_flag.store(true);
}

}  // namespace

void install_interrupt_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

const std::atomic<bool>& interrupt_flag() { return g_flag; }
int interrupted_exit_status() { return 128 + (g_signal ? static_cast<int>(g_signal) : SIGINT); }

void request_interrupt(int signal) {
  g_signal = signal;
  g_flag.store(true);
}

void clear_interrupt() {
  g_flag.store(false);
  g_signal = 0;
}

}  // namespace platoon::cli
