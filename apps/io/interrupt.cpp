// Interrupt handling on a dedicated thread (see io/interrupt.hpp).
#include "io/interrupt.hpp"

#include "io/atomic_output.hpp"

#include <csignal>
#include <cstdio>
#include <cstring>
#include <pthread.h>
#include <stdexcept>
#include <thread>
#include <unistd.h>

namespace io {

namespace {

std::atomic<bool> g_stop{false};
std::atomic<bool> g_abort_at_once{false};
std::atomic<int> g_signal{0};

void say(const char* text) {
  // stderr may be shared with a progress line; one write keeps the line whole.
  const ssize_t ignored = ::write(STDERR_FILENO, text, std::strlen(text));
  (void)ignored;
}

[[noreturn]] void abort_now(int sig) {
  say("\naborted: outputs discarded\n");
  discard_uncommitted_outputs();
  std::_Exit(128 + sig);
}

void receive(sigset_t set) {
  for (;;) {
    int sig = 0;
    if (sigwait(&set, &sig) != 0) continue;
    if (g_stop.load() || g_abort_at_once.load()) abort_now(sig);
    g_signal = sig;
    g_stop = true;
    say(sig == SIGINT ? "\ninterrupted: stopping the search, writing the best result so far (Ctrl-C again aborts)\n"
                      : "\nterminated: stopping the search, writing the best result so far (a second signal aborts)\n");
  }
}

}  // namespace

const std::atomic<bool>& handle_interrupts() {
  static const bool installed = [] {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    if (pthread_sigmask(SIG_BLOCK, &set, nullptr) != 0) throw std::runtime_error("cannot block SIGINT/SIGTERM");
    std::thread(receive, set).detach();
    return true;
  }();
  (void)installed;
  return g_stop;
}

void abort_on_interrupt() {
  g_abort_at_once = true;
}

int interrupt_signal() { return g_signal.load(); }

}  // namespace io
