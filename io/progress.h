// progress.h: a progress line on stderr when stderr is a terminal; silent in
// pipes, files and CI.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace gyrocal {

class Progress {
 public:
  Progress(std::string label, int64_t total);
  ~Progress();
  // Cheap to call often: redraws at most ten times a second.
  void Update(int64_t done) {
    if (enabled_ && (done - last_done_) >= step_) Draw(done);
  }
  void Finish();

 private:
  void Draw(int64_t done);
  std::string label_;
  int64_t total_;
  int64_t step_;
  int64_t last_done_ = 0;
  bool enabled_;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace gyrocal
