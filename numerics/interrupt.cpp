#include "numerics/interrupt.hpp"

#include <atomic>
#include <csignal>
#include <string>

#include <pthread.h>
#include <unistd.h>

namespace sliver {

namespace {

std::atomic<int> g_signal{0};
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler needs a lock-free flag");

extern "C" void record_signal(int signal_number) {
  g_signal.store(signal_number, std::memory_order_relaxed);
  // Code that does not poll the flag must still stop: a second later the alarm ends the process.
  ::alarm(1);
}

// Set while a SignalBlock lives: the alarm may land on another thread (TBB workers do not block it),
// so the handler itself postpones the exit until the critical section is over.
std::atomic<int> g_critical{0};

extern "C" void give_up(int) {
  if (g_critical.load() > 0) {
    ::alarm(1);
    return;
  }
  ::_exit(128 + g_signal.load(std::memory_order_relaxed));
}

}  // namespace

void install_interrupt_handlers() {
  struct sigaction action {};
  action.sa_handler = record_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;  // no SA_RESTART: a blocking wait returns early and the loop sees the flag
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  struct sigaction alarm_action {};
  alarm_action.sa_handler = give_up;
  sigemptyset(&alarm_action.sa_mask);
  sigaction(SIGALRM, &alarm_action, nullptr);
}

int interrupt_signal() { return g_signal.load(std::memory_order_relaxed); }

void throw_if_interrupted() {
  if (const int s = interrupt_signal()) throw Interrupted(s);
}

SignalBlock::SignalBlock() {
  sigset_t block;
  sigemptyset(&block);
  sigaddset(&block, SIGINT);
  sigaddset(&block, SIGTERM);
  sigaddset(&block, SIGALRM);
  pthread_sigmask(SIG_BLOCK, &block, &saved_);
  g_critical.fetch_add(1);
}

SignalBlock::~SignalBlock() {
  g_critical.fetch_sub(1);
  pthread_sigmask(SIG_SETMASK, &saved_, nullptr);
}

void set_interrupt_signal(int signal_number) { g_signal.store(signal_number, std::memory_order_relaxed); }

}  // namespace sliver
