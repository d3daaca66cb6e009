// Interruption by a signal, for every command that writes a results folder.
//
// The handler only records which signal arrived (async-signal-safe: one atomic store). It is
// installed for every signal whose default action ends the process and that a program can catch:
// SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGPIPE (the reader of the output went away, e.g. `| head`),
// SIGALRM, SIGUSR1, SIGUSR2, SIGXCPU, SIGXFSZ, SIGVTALRM; a signal the process inherited as
// ignored (nohup's SIGHUP, a test's SIGXFSZ) stays ignored. Long computations poll
// throw_if_interrupted() at their progress points (time steps, lab cases, fit starts, tests), and
// AtomicDirectory::commit() calls it before publishing, so an interrupted command never leaves a
// directory that looks complete: the exception unwinds, the temporary directory is removed (or
// kept as DIR.partial where the command offers --keep-partial) and the command line exits with
// 128 + the signal number (130 for SIGINT, 141 for SIGPIPE, 143 for SIGTERM). What no handler can
// catch (SIGKILL, a crash) leaves a temporary behind; the next AtomicDirectory for the same target
// removes it (io/atomic_dir.hpp).
#pragma once

#include <stdexcept>
#include <string>

namespace trackdyn::io {

/// A signal arrived; what() names the signal.
class Interrupted : public std::runtime_error {
 public:
  explicit Interrupted(int signal);
  [[nodiscard]] int signal() const { return signal_; }

 private:
  int signal_;
};

/// Install the recording handler for the signals above (idempotent).
void install_interrupt_handlers();
/// The signal received so far (0: none). Thread safe.
[[nodiscard]] int interrupt_signal();
/// Record `signal` as if it had arrived (the handler; also for tests).
void request_interrupt(int signal) noexcept;
/// Throws Interrupted when a signal has arrived.
void throw_if_interrupted();
/// "SIGPIPE", ... ("signal N" for others).
[[nodiscard]] std::string signal_name(int signal);

}  // namespace trackdyn::io
