#include "apps/cli/interrupt.hpp"

#include <stdexcept>

namespace cuspidal {
namespace {

std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free, "a signal handler needs a lock-free flag");
bool g_active = false;  // one guard at a time: there is one flag

extern "C" void on_stop_signal(int) { g_stop.store(true); }

}  // namespace

InterruptGuard::InterruptGuard(std::initializer_list<int> signals) {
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
  for (const auto& [s, old] : previous_) sigaction(s, &old, nullptr);
  g_active = false;
}

const std::atomic<bool>* InterruptGuard::stop_flag() const { return &g_stop; }

}  // namespace cuspidal
