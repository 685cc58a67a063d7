// Cooperative interruption: a signal handler records SIGINT/SIGTERM in one process-wide atomic flag,
// long loops (branch-and-bound waves, the paver, the simulator, the tuner, child processes) poll it
// and give up by throwing Interrupted, and the command line turns that into exit 128 + signal number
// (130 for SIGINT, 143 for SIGTERM) without writing partial output.
// The flag is lock-free and async-signal-safe to set. Sections that must not be cut short (renaming a
// finished output set into place) block these signals with SignalBlock.
#pragma once

#include <csignal>

namespace sliver {

// Deliberately not a std::exception: the commands' `catch (const std::exception&)` error paths must
// not turn an interruption into an error message; it unwinds to the command line.
class Interrupted {
 public:
  explicit Interrupted(int signal_number) : signal_(signal_number) {}
  int signal_number() const { return signal_; }

 private:
  int signal_;
};

// Installs handlers for SIGINT and SIGTERM that set the flag and arm a one-second alarm whose handler
// ends the process with _exit(128 + signal): code that does not poll still stops within a second.
void install_interrupt_handlers();
// The signal that arrived (0 when none).
int interrupt_signal();
inline bool interrupted() { return interrupt_signal() != 0; }
// Throws Interrupted when a signal arrived.
void throw_if_interrupted();
// For tests and for code that raises an interruption itself (0 clears it).
void set_interrupt_signal(int signal_number);

// A section that must not be cut short: blocks SIGINT, SIGTERM and SIGALRM on the calling thread
// (delivered when it ends) and, since a signal may land on another thread, makes the one-second
// fallback wait until the section is over.
class SignalBlock {
 public:
  SignalBlock();
  ~SignalBlock();
  SignalBlock(const SignalBlock&) = delete;
  SignalBlock& operator=(const SignalBlock&) = delete;

 private:
  sigset_t saved_;
};

}  // namespace sliver
