// frozen.h: the one check for a frozen stream, for a log that holds
// several channels in one row (an IMU's six; a triad's gyros, read a column
// at a time, are not judged yet).
//
// A logger or driver that repeats its last sample (a dropped frame filled,
// a stalled bus) holds every channel at once while time goes on; a sensor's
// noise moves at least one of three or six channels from one sample to the
// next, still or turning. A run counts when every channel repeats its
// previous sample exactly for kFrozenMinSamples samples or more in a row, in
// a log that does not repeat in more than kFrozenMostShare of its rows (a
// log simulated without noise, or quantized coarser than its noise, repeats
// wherever it is still, and nothing tells a freeze there). One channel
// alone is never judged: a quantized gyro whose noise is under its step
// repeats its value at rest.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace gyrocal {

inline constexpr int64_t kFrozenMinSamples = 20;
inline constexpr double kFrozenMostShare = 0.25;

// Samples [first, last] repeat sample first - 1 in every channel.
struct FrozenRun {
  int64_t first = 0, last = 0;
  int64_t samples() const { return last - first + 1; }
};

// The frozen runs of channels of equal length (at least two channels).
std::vector<FrozenRun> FrozenRuns(const std::vector<const std::vector<double>*>& channels);

// "2.00 s (200 samples) from 107.50 s": a run as a message names it.
std::string FrozenRunText(const FrozenRun& run, const std::vector<double>& t_s);

}  // namespace gyrocal
