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

}  // namespace gyrocal
