#include "apps/frontends/cli/progress.hpp"

#include <unistd.h>

#include <cstdio>

#include "algebra/exact_number.hpp"

namespace cuspidal {

ProgressMode progress_mode(const std::string& text, bool no_progress) {
  if (no_progress || text == "none") return ProgressMode::None;
  if (text == "auto") return ProgressMode::Auto;
  if (text == "bar") return ProgressMode::Bar;
  if (text == "lines") return ProgressMode::Lines;
  throw InputError("--progress", "expected auto, bar, lines or none, got '" + text + "'");
}

namespace {
ProgressMode resolve(ProgressMode m) {
  if (m != ProgressMode::Auto) return m;
  return ::isatty(STDERR_FILENO) ? ProgressMode::Bar : ProgressMode::Lines;
}
}  // namespace

ProgressBar::ProgressBar(ProgressMode mode) : mode_(resolve(mode)) {}

ProgressBar::~ProgressBar() {
  if (ticker_.joinable()) {
    {
      std::lock_guard<std::mutex> l(m_);
      ending_ = true;
    }
    wake_.notify_all();
    ticker_.join();
  }
  clear();
}

void ProgressBar::keep_alive() {
  if (mode_ == ProgressMode::None || ticker_.joinable()) return;
  ticker_ = std::thread([this] {
    std::unique_lock<std::mutex> l(m_);
    while (!wake_.wait_for(l, std::chrono::seconds(1), [this] { return ending_; })) {
      if (text_.empty()) continue;
      const auto now = std::chrono::steady_clock::now();
      const long s = long(std::chrono::duration<double>(now - since_).count());
      if (s < 2) continue;  // updates come often: nothing to add
      draw(fraction_, text_ + " (" + format_duration(double(s)) + ")", true);
    }
  });
}

void ProgressBar::update(double fraction, const std::string& text, bool force) {
  if (mode_ == ProgressMode::None) return;
  std::lock_guard<std::mutex> l(m_);
  if (text != text_) since_ = std::chrono::steady_clock::now();
  fraction_ = fraction;
  text_ = text;
  draw(fraction, text, force);
}

void ProgressBar::draw(double fraction, const std::string& text, bool force) {
  const auto now = std::chrono::steady_clock::now();
  if (mode_ == ProgressMode::Lines) {
    // A log line every 5 s, none for a run shorter than that (short commands stay quiet).
    const auto every = std::chrono::seconds(5);
    if (now - start_ < every || (drawn_ && now - last_ < every)) return;
    last_ = now;
    drawn_ = true;
    std::fprintf(stderr, "progress %3d%%  %s\n", int(100 * (fraction < 0 ? 0 : fraction > 1 ? 1 : fraction) + 0.5),
                 text.c_str());
    std::fflush(stderr);
    return;
  }
  if (!force && drawn_ && now - last_ < std::chrono::milliseconds(100)) return;
  last_ = now;
  const int width = 30;
  const int filled = fraction <= 0 ? 0 : fraction >= 1 ? width : int(fraction * width + 0.5);
  std::string bar(size_t(filled), '#');
  bar.resize(width, '.');
  std::fprintf(stderr, "\r\033[K[%s] %s", bar.c_str(), text.c_str());
  std::fflush(stderr);
  drawn_ = true;
}

void ProgressBar::clear() {
  std::lock_guard<std::mutex> l(m_);
  text_.clear();  // keep_alive's thread draws nothing until the next update
  if (mode_ != ProgressMode::Bar) return;
  if (drawn_) std::fprintf(stderr, "\r\033[K");
  drawn_ = false;
}

std::string format_duration(double s) {
  if (!(s >= 0) || s > 1e8) return "?";
  const long t = long(s + 0.5);
  char buf[32];
  if (t >= 3600) std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
  else std::snprintf(buf, sizeof buf, "%ld:%02ld", t / 60, t % 60);
  return buf;
}

}  // namespace cuspidal
