#pragma once
// A condensed progress line for long work (`fzm run` of a long scenario,
// `fzm log export`, benchmarks): one line on standard error, rewritten in
// place, only when standard error is a terminal. In a log, a pipe or under
// --json (the caller passes enabled = false) it writes nothing at all, so
// logs and machine-read output stay as they were.
//
//   fzm::app::ProgressLine progress("export", /*enabled=*/!json);
//   for (...) progress.update(done, total, "fzm/mobile/state");
//   progress.clear();  // before printing the result (the destructor also clears)
//
// The line reads "LABEL  42%  1234/2938  0m12s  ETA 0m16s  DETAIL", cut to
// the terminal's width; with total 0 (unknown) "LABEL  1234  0m12s  DETAIL".
// update() redraws at most every `interval` (100 ms by default), so it may
// be called per item. Thread-safe: update() and clear() may be called from
// any thread (a DDS listener's, say); a mutex orders them.
//
// Header-only, no DDS: a benchmark or a command includes it without
// linking anything more.

#include <sys/ioctl.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <string>
#include <string_view>
#include <utility>

namespace fzm::app {

// Whether progress should be drawn on `fd`: a terminal that is not "dumb".
inline bool progress_terminal(int fd = STDERR_FILENO) {
  if (::isatty(fd) == 0) return false;
  const char* term = std::getenv("TERM");
  return term == nullptr || std::string_view(term) != "dumb";
}

// "1m05s" (or "1h02m05s").
inline std::string progress_duration(double seconds) {
  if (!(seconds >= 0)) seconds = 0;
  const auto s = static_cast<long long>(seconds + 0.5);
  char buf[32];
  if (s >= 3600)
    std::snprintf(buf, sizeof buf, "%lldh%02lldm%02llds", s / 3600, s / 60 % 60, s % 60);
  else
    std::snprintf(buf, sizeof buf, "%lldm%02llds", s / 60, s % 60);
  return buf;
}

// The line itself, without the terminal: what update() draws (for tests).
inline std::string progress_text(std::string_view label, std::uint64_t done, std::uint64_t total,
                                 double elapsed_s, std::string_view detail, std::size_t width) {
  std::string line(label);
  char buf[96];
  if (total > 0) {
    const double f = static_cast<double>(done > total ? total : done) / static_cast<double>(total);
    std::snprintf(buf, sizeof buf, "  %3d%%  %llu/%llu", static_cast<int>(f * 100.0),
                  static_cast<unsigned long long>(done), static_cast<unsigned long long>(total));
    line += buf;
    line += "  " + progress_duration(elapsed_s);
    if (done > 0 && done < total && elapsed_s >= 1.0)
      line += "  ETA " + progress_duration(elapsed_s * (1.0 - f) / f);
  } else {
    std::snprintf(buf, sizeof buf, "  %llu", static_cast<unsigned long long>(done));
    line += buf;
    line += "  " + progress_duration(elapsed_s);
  }
  if (!detail.empty()) {
    line += "  ";
    line += detail;
  }
  if (width > 1 && line.size() > width - 1) line.resize(width - 1);  // never wrap: \r must reach its start
  return line;
}

class ProgressLine {
 public:
  using Clock = std::chrono::steady_clock;

  // Draws on standard error only if `enabled` and it is a terminal.
  explicit ProgressLine(std::string label, bool enabled = true,
                        std::chrono::milliseconds interval = std::chrono::milliseconds(100))
      : label_(std::move(label)), active_(enabled && progress_terminal()), interval_(interval) {}
  ~ProgressLine() { clear(); }
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  // Whether anything is ever drawn.
  bool active() const { return active_; }

  // `done` of `total` (0: unknown) items, and a short word on what is being done.
  void update(std::uint64_t done, std::uint64_t total, std::string_view detail = {}) {
    if (!active_) return;
    std::lock_guard lock(mutex_);
    const auto now = Clock::now();
    if (shown_ && now - last_ < interval_ && !(total > 0 && done >= total)) return;
    last_ = now;
    const auto text = progress_text(label_, done, total, std::chrono::duration<double>(now - start_).count(),
                                    detail, width());
    std::fprintf(stderr, "\r\033[K%s", text.c_str());
    std::fflush(stderr);
    shown_ = true;
  }

  // Erases the line (the cursor back at its start), so what follows prints
  // as if it had never been there. Idempotent.
  void clear() {
    if (!active_) return;
    std::lock_guard lock(mutex_);
    if (!shown_) return;
    std::fputs("\r\033[K", stderr);
    std::fflush(stderr);
    shown_ = false;
  }

 private:
  static std::size_t width() {
    winsize w{};
    if (::ioctl(STDERR_FILENO, TIOCGWINSZ, &w) == 0 && w.ws_col > 0) return w.ws_col;
    return 80;
  }

  const std::string label_;
  const bool active_;
  const std::chrono::milliseconds interval_;
  const Clock::time_point start_ = Clock::now();
  std::mutex mutex_;
  Clock::time_point last_{};  // guarded by mutex_
  bool shown_ = false;        // guarded by mutex_
};

}  // namespace fzm::app
