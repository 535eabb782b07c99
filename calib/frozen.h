// frozen.h: the one check for a frozen stream, for a log that holds
// several channels in one row (an IMU's six, in memory; a triad's three
// gyros, each streamed by its own pass, whose runs are then matched).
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

// A column's run of repeats at a station: from the repeated sample's time
// to the last repeat's (the caller's times: the reader's are from the
// station's start).
struct RepeatSpan {
  int station = -1;
  double t0_s = 0, t1_s = 0;
};

// The same check streamed over one column (a triad's gyro, read by its own
// pass): its runs of kFrozenMinSamples exact repeats or more, a station at a
// time, none of a station that repeats in more than kFrozenMostShare of its
// samples. A freeze is where every column's runs meet (FrozenSpans). The
// share is the column's here, where FrozenRuns takes the rows' (every
// channel at once): a pass sees its own column only. So a station where a
// quantized gyro repeats at rest in most samples is not judged; in memory
// the check keeps judging (the shipped IMU session's gyro counts repeat at
// rest in most samples, its six channels together in almost none).
class RepeatScan {
 public:
  void Add(int station, double t_s, double value);
  std::vector<RepeatSpan> Finish();

 private:
  struct StationCount {
    int64_t samples = 0, repeats = 0;
  };
  void CloseRun();
  std::vector<StationCount> counts_;
  std::vector<RepeatSpan> runs_;
  int station_ = -1;
  double value_ = 0, t_prev_s_ = 0, run_t0_s_ = 0;
  int64_t run_ = 0;
};

// The spans where the runs of every column (two or more) overlap by
// kFrozenMinSamples samples of dt_s or more.
std::vector<RepeatSpan> FrozenSpans(const std::vector<std::vector<RepeatSpan>>& columns, double dt_s);

}  // namespace gyrocal
