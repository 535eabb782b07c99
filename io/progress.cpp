#include "io/progress.h"

#include "calib/progress_hook.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <cstdlib>

namespace gyrocal {

int64_t FileBytes(const std::string& path) {
  std::error_code size_error;
  const auto bytes = std::filesystem::file_size(path, size_error);
  return size_error ? 0 : static_cast<int64_t>(bytes);
}

Progress::Progress(std::string label, int64_t total)
    : label_(std::move(label)),
      total_(total > 0 ? total : 1),
      step_(total_ / 1000 > 0 ? total_ / 1000 : 1),
      drawn_(::isatty(STDERR_FILENO) && std::getenv("CI") == nullptr),
      hooked_(HasProgressHook()),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

Progress::~Progress() { Finish(); }

void Progress::Draw(int64_t done) {
  last_done_ = done;
  if (hooked_) ReportProgress(label_, static_cast<double>(done) / static_cast<double>(total_));
  if (!drawn_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_draw_ < std::chrono::milliseconds(100)) return;
  last_draw_ = now;
  const double frac = static_cast<double>(done) / total_;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double eta = frac > 0 ? elapsed * (1 - frac) / frac : 0;
  std::fprintf(stderr, "\r%s %5.1f%%  %.0f s left   ", label_.c_str(), 100 * frac, eta);
  std::fflush(stderr);
}

void Progress::Finish() {
  if (!drawn_ || finished_) return;
  finished_ = true;
  if (last_draw_ != start_) std::fprintf(stderr, "\r%*s\r", static_cast<int>(label_.size() + 30), "");
}

}  // namespace gyrocal
