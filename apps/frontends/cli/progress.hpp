// The one progress report of the command line, on stderr: on a terminal a bar redrawn at most
// ten times a second; elsewhere (a notebook, a subprocess, a Slurm log) a line every 5 s once a
// run has lasted 5 s. --progress auto|bar|lines|none. Thread-safe (the sweep reports from its
// workers).
#pragma once
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

namespace cuspidal {

enum class ProgressMode { Auto, Bar, Lines, None };
// The --progress flag ("auto", "bar", "lines", "none"); --no-progress means none. InputError
// naming --progress otherwise.
ProgressMode progress_mode(const std::string& text, bool no_progress);

class ProgressBar {
 public:
  // Auto: a bar on a terminal, lines otherwise.
  explicit ProgressBar(ProgressMode mode);
  // enabled: Auto, else None.
  explicit ProgressBar(bool enabled) : ProgressBar(enabled ? ProgressMode::Auto : ProgressMode::None) {}
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  bool enabled() const { return mode_ != ProgressMode::None; }
  // fraction in [0, 1]; text follows the bar. force: draw even if drawn an instant ago.
  void update(double fraction, const std::string& text, bool force = false);
  void clear();
  // A step that runs long without an update (a root isolation, say) still moves: a thread
  // draws the last text again with the seconds spent on it, every second (a bar) or with the
  // lines' 5 s. Until the bar ends.
  void keep_alive();

 private:
  void draw(double fraction, const std::string& text, bool force);  // m_ held

  const ProgressMode mode_;  // Bar, Lines or None (Auto resolved)
  std::mutex m_;
  const std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_{};
  bool drawn_ = false;
  // The last update, for keep_alive.
  double fraction_ = 0;
  std::string text_;
  std::chrono::steady_clock::time_point since_ = start_;
  std::thread ticker_;
  std::condition_variable wake_;
  bool ending_ = false;
};

// "1:05" or "2:03:04"; "?" when unknown (negative or absurd).
std::string format_duration(double seconds);

}  // namespace cuspidal
