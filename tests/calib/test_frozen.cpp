// The frozen-stream check (calib/frozen.h) on hand-made channels: a run
// found exactly, one sample short of the least run not, a log without noise
// and one channel alone never judged.
#include <gtest/gtest.h>

#include <vector>

#include "calib/frozen.h"

namespace gyrocal {
namespace {

// n samples of a channel that changes every sample (k, shifted by `base`).
std::vector<double> Moving(int n, double base) {
  std::vector<double> v;
  for (int k = 0; k < n; ++k) v.push_back(base + k % 7 - 0.5 * (k % 3));
  return v;
}

// Samples from..to (inclusive) set to sample from - 1, in every channel.
void Freeze(std::vector<std::vector<double>>* channels, int from, int to) {
  for (auto& c : *channels)
    for (int k = from; k <= to; ++k) c[k] = c[from - 1];
}

TEST(Frozen, ARunOfRepeatsInEveryChannelIsFoundWhereItIs) {
  std::vector<std::vector<double>> ch = {Moving(1000, 0), Moving(1000, 3), Moving(1000, -2)};
  Freeze(&ch, 500, 524);  // 25 repeats
  Freeze(&ch, 800, 800 + kFrozenMinSamples - 2);  // one short of the least run
  const std::vector<FrozenRun> runs = FrozenRuns({&ch[0], &ch[1], &ch[2]});
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].first, 500);
  EXPECT_EQ(runs[0].last, 524);
  EXPECT_EQ(runs[0].samples(), 25);
  std::vector<double> t;
  for (int k = 0; k < 1000; ++k) t.push_back(0.01 * k);
  EXPECT_EQ(FrozenRunText(runs[0], t), "0.25 s (25 samples) from 4.99 s");
}

TEST(Frozen, ARunInOneChannelOnlyIsNoFreeze) {
  std::vector<std::vector<double>> ch = {Moving(1000, 0), Moving(1000, 3)};
  for (int k = 300; k < 400; ++k) ch[0][k] = ch[0][299];  // a quantized gyro at rest
  EXPECT_TRUE(FrozenRuns({&ch[0], &ch[1]}).empty());
  EXPECT_TRUE(FrozenRuns({&ch[0]}).empty());  // one channel is never judged
}

TEST(Frozen, ALogWithoutNoiseIsNotJudged) {
  // Still (repeating) for 300 of 1000 samples, as a log simulated without
  // noise is wherever it is still: nothing tells a freeze there.
  std::vector<std::vector<double>> ch = {Moving(1000, 0), Moving(1000, 3)};
  Freeze(&ch, 100, 399);
  EXPECT_TRUE(FrozenRuns({&ch[0], &ch[1]}).empty());
  std::vector<std::vector<double>> few = {Moving(1000, 0), Moving(1000, 3)};
  Freeze(&few, 100, 349);  // a quarter: still judged
  EXPECT_EQ(FrozenRuns({&few[0], &few[1]}).size(), 1u);
}


// The streamed check, a column at a time (a triad's gyros): each column's
// runs by station, a station that repeats everywhere left out, and a freeze
// only where every column's runs overlap by the least run.
TEST(Frozen, StreamedColumnsMeetWhereEveryOneRepeats) {
  const auto scan = [](int freeze_from, int freeze_to, bool quantized_station_1) {
    RepeatScan s;
    for (int k = 0; k < 400; ++k) {
      const int station = k < 200 ? 0 : 1;
      double v = k % 7 - 0.5 * (k % 3);
      if (k >= freeze_from && k <= freeze_to) v = (freeze_from - 1) % 7 - 0.5 * ((freeze_from - 1) % 3);
      if (quantized_station_1 && station == 1) v = (k / 40) % 2;  // repeats 39 of every 40
      s.Add(station, 0.01 * k, v);
    }
    return s.Finish();
  };
  const std::vector<RepeatSpan> a = scan(50, 89, false), b = scan(60, 99, false);
  ASSERT_EQ(a.size(), 1u);
  EXPECT_EQ(a[0].station, 0);
  EXPECT_NEAR(a[0].t0_s, 0.49, 1e-12);
  EXPECT_NEAR(a[0].t1_s, 0.89, 1e-12);
  const std::vector<RepeatSpan> both = FrozenSpans({a, b}, 0.01);  // 60..89: 30 repeats in common
  ASSERT_EQ(both.size(), 1u);
  EXPECT_NEAR(both[0].t0_s, 0.59, 1e-12);
  EXPECT_NEAR(both[0].t1_s, 0.89, 1e-12);
  const std::vector<RepeatSpan> c = scan(80, 119, false);  // meets a on 80..89 only: 10
  EXPECT_TRUE(FrozenSpans({a, c}, 0.01).empty());
  EXPECT_TRUE(FrozenSpans({a}, 0.01).empty());  // one column is never judged
  const std::vector<RepeatSpan> q = scan(250, 299, true);  // station 1 repeats in most samples
  for (const RepeatSpan& r : q) EXPECT_NE(r.station, 1);
}

}  // namespace
}  // namespace gyrocal
