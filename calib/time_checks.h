// time_checks.h: the one check that a time column is in the unit its header
// names, for every reader (the single-gyro CSV, the triad import and
// compensate, and the Allan analysis's rate series without a plan).
//
// Milliseconds under a `time_s` header rise by 1000 sample intervals a row
// (10 a row at 100 Hz): read as seconds, the data runs 1000x too long and
// a reader keeps a few rows of each station, or calls every step a gap. The
// median of the first steps is compared with the plan's interval: a ratio
// within a factor 2 of 1e3, 1e6 or 1e9 (or their inverses) is another unit
// of the s/ms/us/ns ladder; a median leaves a dropped sample or one gap out.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace gyrocal {

// Steps looked at (the first this many; fewer when the data is shorter).
inline constexpr int kTimeUnitSteps = 16;

// The unit ("s", "ms", "us", "ns") that a column whose header says per_s
// units a second (1 for time_s, 1e3 for time_ms, ...) most likely holds,
// given the median of its steps as read (in seconds, after dividing by
// per_s) and the plan's sample rate; empty when the step fits the header's
// unit (or no unit of the ladder explains it).
std::string LikelyTimeUnit(double median_step_s, double sample_rate_hz, double per_s = 1.0);

// Fed each row's time as read (in seconds: the column's value / per_s) with
// its line; once kTimeUnitSteps steps are in (or at Finish for shorter
// data) throws Error(path, line of the last step looked at) when their
// median says another unit: "time_s rises by 10 per sample where the
// plan's 100 Hz gives 0.01 s: the column holds milliseconds (ms), not
// seconds". fix (optional) gives what the message ends with, for the
// likely unit ("ms"): how the reader's user reads the column so.
class TimeUnitCheck {
 public:
  using Fix = std::function<std::string(const std::string& likely_unit)>;
  TimeUnitCheck(std::string path, std::string column, double sample_rate_hz, double per_s = 1.0, Fix fix = {});
  void Add(double t_s, int64_t line);
  void Finish();  // for data of fewer rows than kTimeUnitSteps + 1

 private:
  void Check();
  std::string path_, column_;
  double rate_hz_, per_s_;
  Fix fix_;
  bool done_ = false, have_prev_ = false;
  double prev_ = 0;
  int64_t line_ = 0;
  std::vector<double> steps_;
};

// The check where no plan gives the rate (an Allan analysis of a time_s
// column): whole-number times rising by 2 or more a sample (on average:
// a logger's jitter of a count does not hide them), or times past any
// seconds clock (beyond 1e10: Unix time in ms, us or ns), are a gyro's
// stamps in ms, us or ns, not a gyro sampled every 2 s or more (an Allan
// analysis of such a record has no short taus at all). Throws
// Error(path, line) naming each reading that gives a gyro's rate (0.1 Hz
// to 40 kHz) and --time-unit; step_s and the first and last times are as
// read, in seconds.
inline constexpr double kPastAnySecondsClock = 1e10;
void CheckNotMillisecondsWithoutRate(const std::string& path, int64_t line, double step_s, double t_first_s,
                                     double t_last_s);

// A test date as ISO 8601 writes it: "YYYY-MM-DD" (a real day: 2026-02-30
// is not one), optionally followed by "THH:MM" or "THH:MM:SS" and "Z" or an
// offset "+HH:MM". The fleet's drift rates rest on these dates.
bool IsIsoDate(const std::string& text);

}  // namespace gyrocal
