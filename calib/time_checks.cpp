#include "calib/time_checks.h"

#include <algorithm>
#include <cmath>

#include "calib/error.h"

namespace gyrocal {

namespace {

struct TimeUnit {
  const char* name;
  const char* word;
  double per_s;
};
constexpr TimeUnit kTimeUnits[] = {
    {"s", "seconds", 1.0}, {"ms", "milliseconds", 1e3}, {"us", "microseconds", 1e6}, {"ns", "nanoseconds", 1e9}};

const TimeUnit* UnitOf(double per_s) {
  for (const TimeUnit& u : kTimeUnits)
    if (std::abs(per_s / u.per_s - 1.0) < 1e-9) return &u;
  return nullptr;
}

// The unit whose step would be the plan's interval, if any but the header's.
const TimeUnit* Likely(double median_step_s, double sample_rate_hz, double per_s) {
  if (!(median_step_s > 0) || !(sample_rate_hz > 0) || !std::isfinite(median_step_s)) return nullptr;
  const double ratio = median_step_s * sample_rate_hz;  // 1 when the header's unit is right
  for (const TimeUnit& u : kTimeUnits) {
    const double factor = u.per_s / per_s;  // how much larger the values are, read in that unit
    if (std::abs(factor - 1.0) < 1e-9) continue;
    if (ratio > 0.5 * factor && ratio < 2.0 * factor) return &u;
  }
  return nullptr;
}

}  // namespace

std::string LikelyTimeUnit(double median_step_s, double sample_rate_hz, double per_s) {
  const TimeUnit* u = Likely(median_step_s, sample_rate_hz, per_s);
  return u ? u->name : "";
}

TimeUnitCheck::TimeUnitCheck(std::string path, std::string column, double sample_rate_hz, double per_s, Fix fix)
    : path_(std::move(path)), column_(std::move(column)), rate_hz_(sample_rate_hz), per_s_(per_s), fix_(std::move(fix)) {}

void TimeUnitCheck::Add(double t_s, int64_t line) {
  if (done_) return;
  if (have_prev_) steps_.push_back(t_s - prev_);
  have_prev_ = true;
  prev_ = t_s;
  line_ = line;
  if (static_cast<int>(steps_.size()) >= kTimeUnitSteps) Check();
}

void TimeUnitCheck::Finish() {
  if (!done_) Check();
}

void TimeUnitCheck::Check() {
  done_ = true;
  if (steps_.empty()) return;
  std::vector<double> s = steps_;
  std::nth_element(s.begin(), s.begin() + s.size() / 2, s.end());
  const double median = s[s.size() / 2];
  const TimeUnit* u = Likely(median, rate_hz_, per_s_);
  if (!u) return;
  const TimeUnit* header = UnitOf(per_s_);
  const std::string step = MessageNumber(median * per_s_);
  const std::string unit_said = header ? header->name : "s";
  throw Error(path_, static_cast<int>(line_),
              column_ + " rises by " + step + " per sample where the plan's " + MessageNumber(rate_hz_) +
                  " Hz gives " + MessageNumber(per_s_ / rate_hz_) + " " + unit_said + ": the column holds " + u->word +
                  " (" + u->name + "), not " + (header ? header->word : "its header's unit") +
                  (fix_ ? ": " + fix_(u->name) : std::string()));
}

namespace {

// The digits of text[at, at + n) as a number, or -1.
int Digits(const std::string& text, size_t at, size_t n) {
  if (at + n > text.size()) return -1;
  int v = 0;
  for (size_t i = at; i < at + n; ++i) {
    if (text[i] < '0' || text[i] > '9') return -1;
    v = 10 * v + (text[i] - '0');
  }
  return v;
}

bool IsClock(const std::string& text, size_t at, bool seconds) {
  const int h = Digits(text, at, 2), m = Digits(text, at + 3, 2);
  if (h < 0 || h > 23 || m < 0 || m > 59 || text[at + 2] != ':') return false;
  if (!seconds) return true;
  const int s = Digits(text, at + 6, 2);
  return s >= 0 && s <= 60 && text[at + 5] == ':';  // 60: a leap second
}

}  // namespace

bool IsIsoDate(const std::string& text) {
  const int y = Digits(text, 0, 4), mo = Digits(text, 5, 2), d = Digits(text, 8, 2);
  if (y < 0 || mo < 1 || mo > 12 || d < 1 || text[4] != '-' || text[7] != '-') return false;
  const bool leap = (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
  const int days[] = {31, leap ? 29 : 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  if (d > days[mo - 1]) return false;
  if (text.size() == 10) return true;
  if (text[10] != 'T') return false;
  const bool seconds = text.size() > 16 && text[16] == ':';
  if (!IsClock(text, 11, seconds)) return false;
  const size_t zone = seconds ? 19 : 16;
  if (text.size() == zone) return true;
  if (text.size() == zone + 1) return text[zone] == 'Z';
  return text.size() == zone + 6 && (text[zone] == '+' || text[zone] == '-') && IsClock(text, zone + 1, false);
}

void CheckNotMillisecondsWithoutRate(const std::string& path, int64_t line, double step_s, double t_first_s,
                                     double t_last_s) {
  const auto whole = [](double x) { return std::abs(x - std::round(x)) < 1e-9 * std::max(1.0, std::abs(x)); };
  // No seconds clock reads past 1e10 before the year 2286: Unix time in ms,
  // us or ns (1.8e12, 1.8e15, 1.8e18), whatever its step.
  const bool past_seconds = std::abs(t_first_s) > kPastAnySecondsClock;
  // Whole-number stamps that rise by 2 or more a sample (a mean, so that a
  // logger's jitter of a count does not hide them).
  const bool whole_steps = step_s >= 2 && whole(t_first_s) && whole(t_last_s);
  if (!past_seconds && !whole_steps) return;
  std::string readings, names;
  for (const TimeUnit& u : kTimeUnits) {
    const double hz = u.per_s / step_s;
    if (u.per_s == 1.0 || hz < 0.1 || hz > 4e4) continue;  // no gyro's rate read so (MEMS go to 32 kHz)
    readings += std::string(readings.empty() ? "" : " or ") + u.word + " (a " + MessageNumber(hz) + " Hz gyro)";
    names += std::string(names.empty() ? "" : " or ") + u.name;
  }
  if (readings.empty()) return;
  const std::string what = past_seconds ? "starts at " + MessageNumber(t_first_s) + ", past any clock in seconds"
                                        : "rises by " + MessageNumber(step_s) + " per sample, in whole numbers";
  throw Error(path, static_cast<int>(line),
              "time_s " + what + ": " + readings + " under a time_s header? Read it so with --time-unit " + names +
                  "; if it does hold seconds (a sample every " + MessageNumber(step_s) +
                  " s), say so with --time-unit s");
}

}  // namespace gyrocal
