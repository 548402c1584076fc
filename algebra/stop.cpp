#include "algebra/stop.hpp"

namespace cuspidal {
namespace {
thread_local const StopToken* this_thread_token = nullptr;
}

StopToken::StopToken(const std::atomic<bool>* flag, double timeout_s) : flag_(flag) {
  if (timeout_s > 0)
    deadline_ = std::chrono::steady_clock::now() +
                std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(timeout_s));
}

StopToken::Why StopToken::why() const {
  if (flag_ && flag_->load(std::memory_order_relaxed)) return Why::Signal;
  if (deadline_ && std::chrono::steady_clock::now() >= *deadline_) return Why::Time;
  return Why::None;
}

Stopped::Stopped(StopToken::Why w) : std::runtime_error(stop_reason(w)), why(w) {}

const StopToken* current_stop_token() { return this_thread_token; }

StopScope::StopScope(const StopToken* token) : outer_(this_thread_token) { this_thread_token = token; }
StopScope::~StopScope() { this_thread_token = outer_; }

void stop_point() {
  if (this_thread_token) {
    const StopToken::Why w = this_thread_token->why();
    if (w != StopToken::Why::None) throw Stopped(w);
  }
}

bool stop_requested() { return this_thread_token && this_thread_token->requested(); }

std::string stop_reason(StopToken::Why why) {
  switch (why) {
    case StopToken::Why::Time: return "stopped by the time limit (--timeout)";
    case StopToken::Why::Signal: return "interrupted (SIGINT/SIGTERM)";
    default: return "not stopped";
  }
}

}  // namespace cuspidal
