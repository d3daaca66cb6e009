#include "io/interrupt.hpp"

#include <atomic>
#include <csignal>
#include <cstring>
#include <string>
#include <utility>

namespace trackdyn::io {

namespace {

std::atomic<int> received{0};
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler needs a lock-free atomic");

extern "C" void record_signal(int signal) { request_interrupt(signal); }

// Every catchable signal whose default action ends the process (SIGPROF is left to profilers,
// SIGTRAP to debuggers).
constexpr std::pair<int, const char*> handled[] = {
    {SIGINT, "SIGINT"},   {SIGTERM, "SIGTERM"}, {SIGHUP, "SIGHUP"},      {SIGQUIT, "SIGQUIT"},
    {SIGPIPE, "SIGPIPE"}, {SIGALRM, "SIGALRM"}, {SIGUSR1, "SIGUSR1"},    {SIGUSR2, "SIGUSR2"},
    {SIGXCPU, "SIGXCPU"}, {SIGXFSZ, "SIGXFSZ"}, {SIGVTALRM, "SIGVTALRM"}};

}  // namespace

std::string signal_name(int signal) {
  for (const auto& [s, name] : handled)
    if (s == signal) return name;
  return "signal " + std::to_string(signal);
}

Interrupted::Interrupted(int signal)
    : std::runtime_error("interrupted by " + signal_name(signal) + ": no complete results were written"),
      signal_(signal) {}

void install_interrupt_handlers() {
  for (const auto& [s, name] : handled) {
    struct sigaction old {};
    if (::sigaction(s, nullptr, &old) != 0) continue;
    // SIGINT and SIGTERM are always ours (the seed behaviour); any other signal inherited as
    // ignored stays ignored (nohup, a parent that ignores SIGPIPE or SIGXFSZ on purpose).
    if (old.sa_handler == SIG_IGN && s != SIGINT && s != SIGTERM) continue;
    struct sigaction action {};
    action.sa_handler = record_signal;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESTART;
    ::sigaction(s, &action, nullptr);
  }
}

int interrupt_signal() { return received.load(); }

void request_interrupt(int signal) noexcept { received.store(signal); }

void throw_if_interrupted() {
  if (const int s = received.load(); s != 0) throw Interrupted(s);
}

}  // namespace trackdyn::io
