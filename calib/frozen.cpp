#include "calib/frozen.h"

#include <algorithm>
#include <cstdio>

namespace gyrocal {

namespace {

// Whether every channel's sample k equals its sample k - 1.
bool Repeats(const std::vector<const std::vector<double>*>& channels, size_t k) {
  for (const std::vector<double>* c : channels)
    if ((*c)[k] != (*c)[k - 1]) return false;
  return true;
}

}  // namespace

std::vector<FrozenRun> FrozenRuns(const std::vector<const std::vector<double>*>& channels) {
  std::vector<FrozenRun> runs;
  if (channels.size() < 2 || channels.front()->size() < 2) return runs;
  const size_t n = channels.front()->size();
  size_t repeated = 0;
  int64_t start = -1;
  for (size_t k = 1; k <= n; ++k) {
    const bool repeats = k < n && Repeats(channels, k);
    repeated += repeats;
    if (repeats && start < 0) start = static_cast<int64_t>(k);
    if (repeats || start < 0) continue;
    if (static_cast<int64_t>(k) - start >= kFrozenMinSamples) runs.push_back({start, static_cast<int64_t>(k) - 1});
    start = -1;
  }
  if (static_cast<double>(repeated) > kFrozenMostShare * static_cast<double>(n)) return {};
  return runs;
}

std::string FrozenRunText(const FrozenRun& run, const std::vector<double>& t_s) {
  char text[160];
  const double from_s = t_s[run.first - 1], to_s = t_s[run.last];
  std::snprintf(text, sizeof text, "%.2f s (%lld samples) from %.2f s", to_s - from_s,
                static_cast<long long>(run.samples()), from_s);
  return text;
}

void RepeatScan::CloseRun() {
  if (run_ >= kFrozenMinSamples) runs_.push_back({station_, run_t0_s_, t_prev_s_});
  run_ = 0;
}

void RepeatScan::Add(int station, double t_s, double value) {
  if (station < 0) return;
  if (static_cast<size_t>(station) >= counts_.size()) counts_.resize(station + 1);
  StationCount& c = counts_[station];
  const bool repeats = station == station_ && c.samples > 0 && value == value_;
  ++c.samples;
  if (repeats) {
    ++c.repeats;
    if (run_ == 0) run_t0_s_ = t_prev_s_;
    ++run_;
  } else {
    CloseRun();
  }
  station_ = station, value_ = value, t_prev_s_ = t_s;
}

std::vector<RepeatSpan> RepeatScan::Finish() {
  CloseRun();
  std::vector<RepeatSpan> out;
  for (const RepeatSpan& r : runs_) {
    const StationCount& c = counts_[r.station];
    if (!(static_cast<double>(c.repeats) > kFrozenMostShare * static_cast<double>(c.samples))) out.push_back(r);
  }
  return out;
}

std::vector<RepeatSpan> FrozenSpans(const std::vector<std::vector<RepeatSpan>>& columns, double dt_s) {
  if (columns.size() < 2) return {};
  std::vector<RepeatSpan> common = columns.front();
  for (size_t c = 1; c < columns.size(); ++c) {
    std::vector<RepeatSpan> next;
    for (const RepeatSpan& a : common)
      for (const RepeatSpan& b : columns[c]) {
        const RepeatSpan both{a.station, std::max(a.t0_s, b.t0_s), std::min(a.t1_s, b.t1_s)};
        if (a.station == b.station && both.t1_s - both.t0_s >= (kFrozenMinSamples - 0.5) * dt_s) next.push_back(both);
      }
    common = std::move(next);
  }
  return common;
}

}  // namespace gyrocal
