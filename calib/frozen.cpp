#include "calib/frozen.h"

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

}  // namespace gyrocal
