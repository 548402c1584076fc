#include "apps/frontends/cli/interrupt.hpp"

#include <iostream>
#include <stdexcept>

#include "apps/edges/files/files.hpp"

namespace cuspidal {
namespace {

std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free, "a signal handler needs a lock-free flag");
bool g_active = false;  // one guard at a time: there is one flag
thread_local const std::atomic<bool>* t_embedded = nullptr;  // EmbeddedStop's flag

extern "C" void on_stop_signal(int) { g_stop.store(true); }

// Async-signal-safe throughout: the table of temporary files, sigaction(2) and raise(3). The
// signal is blocked while its handler runs, so raise() leaves it pending: it is delivered, with
// its default action, the moment the handler returns.
extern "C" void on_ending_signal(int sig) {
  files::remove_temporary_files();
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  sigemptyset(&dfl.sa_mask);
  sigaction(sig, &dfl, nullptr);
  raise(sig);
}

}  // namespace

void end_with_temporaries_removed(std::initializer_list<int> signals) {
  struct sigaction sa {};
  sa.sa_handler = on_ending_signal;
  sigemptyset(&sa.sa_mask);
  for (int s : signals) sigaddset(&sa.sa_mask, s);  // one handler at a time
  sa.sa_flags = SA_RESTART;
  for (int s : signals) {
    struct sigaction old {};
    if (sigaction(s, nullptr, &old) != 0 || old.sa_handler == SIG_IGN) continue;
    sigaction(s, &sa, nullptr);
  }
}

InterruptGuard::InterruptGuard(std::initializer_list<int> signals) : flag_(&g_stop) {
  if (t_embedded) {
    // The embedding's flag; its signal handlers stay as they are.
    flag_ = t_embedded;
    embedded_ = true;
    return;
  }
  if (g_active) throw std::logic_error("InterruptGuard: already active");
  g_active = true;
  g_stop.store(false);
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;  // poll(2) still returns EINTR (it is never restarted)
  for (int s : signals) {
    struct sigaction old {};
    sigaction(s, &sa, &old);
    previous_.emplace_back(s, old);
  }
  // main() may have blocked them from its first instruction (block_stop_signals): one that
  // came meanwhile is delivered now, to the handler.
  sigset_t set;
  sigemptyset(&set);
  for (int s : signals) sigaddset(&set, s);
  pthread_sigmask(SIG_UNBLOCK, &set, nullptr);
}

void block_stop_signals(std::initializer_list<int> signals) {
  sigset_t set;
  sigemptyset(&set);
  for (int s : signals) sigaddset(&set, s);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
}

InterruptGuard::~InterruptGuard() {
  if (embedded_) return;
  for (const auto& [s, old] : previous_) sigaction(s, &old, nullptr);
  g_active = false;
}

EmbeddedStop::EmbeddedStop(const std::atomic<bool>* flag) : outer_(t_embedded) { t_embedded = flag; }
EmbeddedStop::~EmbeddedStop() { t_embedded = outer_; }

int stopped_status(const std::string& command, StopToken::Why why) {
  if (why == StopToken::Why::Signal) {
    std::cerr << "cuspidal " << command << ": interrupted; the output says what is undecided\n";
    return 130;
  }
  if (why == StopToken::Why::Time)
    std::cerr << "cuspidal " << command << ": stopped by --timeout; the output says what is undecided\n";
  return 0;
}

}  // namespace cuspidal
