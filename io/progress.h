// progress.h: a progress line on stderr when stderr is a terminal; silent in
// pipes, files and CI. Where a progress hook is installed (calib/
// progress_hook.h: the Python bindings), each step goes to it as well.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace gyrocal {

// A file's size in bytes, the total of a progress over its reading (0 when
// it cannot be told).
int64_t FileBytes(const std::string& path);

class Progress {
 public:
  Progress(std::string label, int64_t total);
  ~Progress();
  // Cheap to call often: redraws at most ten times a second.
  void Update(int64_t done) {
    if ((drawn_ || hooked_) && (done - last_done_) >= step_) Draw(done);
  }
  void Finish();

 private:
  void Draw(int64_t done);
  std::string label_;
  int64_t total_;
  int64_t step_;
  int64_t last_done_ = 0;
  bool drawn_;   // on a terminal's stderr
  bool hooked_;  // a progress hook is installed
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace gyrocal
