#pragma once
// A progress bar on stderr for jobs that run more than a few seconds, drawn only when
// stderr is a terminal (logs and pipes stay clean). Thread-safe: workers report the
// number of units done; redraws at most every 0.2 s and once at the end.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <mutex>
#include <string>

namespace biped::cli {

class ProgressBar {
 public:
  ProgressBar(std::string label, long total)
      : label_(std::move(label)), total_(total), tty_(::isatty(STDERR_FILENO) != 0),
        t0_(std::chrono::steady_clock::now()) {}
  ~ProgressBar() { finish(); }
  bool active() const { return tty_; }

  // `done` units of the total are finished (any thread); `total` >= 0 replaces the
  // total (for jobs that know it only once they run).
  void update(long done, long total = -1) {
    if (!tty_) return;
    std::lock_guard<std::mutex> lock(mu_);
    if (total >= 0) total_ = total;
    const auto now = std::chrono::steady_clock::now();
    if (done < total_ && drawn_ && now - last_ < std::chrono::milliseconds(200)) return;
    last_ = now;
    drawn_ = true;
    const double frac = total_ > 0 ? static_cast<double>(done) / static_cast<double>(total_) : 1.0;
    const double el = std::chrono::duration<double>(now - t0_).count();
    const int width = 30, fill = static_cast<int>(frac * width + 0.5);
    std::fprintf(stderr, "\r%s [%.*s%*s] %ld/%ld  %.0f s elapsed, ~%.0f s left ", label_.c_str(), fill,
                 "##############################", width - fill, "", done, total_, el,
                 frac > 0 ? el * (1 - frac) / frac : 0.0);
    std::fflush(stderr);
  }
  // Ends the line (the destructor does it too).
  void finish() {
    std::lock_guard<std::mutex> lock(mu_);
    if (tty_ && drawn_) std::fprintf(stderr, "\n");
    drawn_ = false;
    tty_ = false;
  }

 private:
  std::string label_;
  long total_;
  bool tty_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point t0_, last_;
  std::mutex mu_;
};

}  // namespace biped::cli
