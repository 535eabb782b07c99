// Robust outlier detection and clipping (calib/outliers.h), on hand-made
// series: the block's robust line by hand, spikes on a plateau, a ramp and a
// slow drift, and a stream scanned block by block as the whole series is.
#include "calib/outliers.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "calib/bin_accumulator.h"
#include "calib/plan.h"
#include "calib/rng.h"

namespace gyrocal {
namespace {

// One block of ten by hand. Halves {3,1,4,9,5} and {2,6,8,7,100}: medians 4
// and 7 at centres 2 and 7, so the line is 4 + 0.6 (i - 2). The absolute
// deviations from it are 0.2 2.4 0 4.4 0.2 3.8 0.4 1 0.6 91.8, whose upper
// median is 1: scale 1.4826. Only the 100 lies beyond 10 scales (91.8 >
// 14.826), and it clips to the line there, 8.2.
TEST(Outliers, RobustLineAndScaleByHand) {
  std::vector<double> x = {3, 1, 4, 9, 5, 2, 6, 8, 7, 100};
  const OutlierScan s = ScanOutlierBlock(x.data(), x.size(), 10, false);
  EXPECT_DOUBLE_EQ(s.robust_sigma, 1.4826);
  EXPECT_EQ(s.count, 1);
  ASSERT_EQ(s.first.size(), 1u);
  EXPECT_EQ(s.first[0], 9);
  EXPECT_NEAR(s.largest_sigmas, 91.8 / 1.4826, 1e-9);
  EXPECT_EQ(x[9], 100);  // not clipped unless asked
  const OutlierScan c = ScanOutlierBlock(x.data(), x.size(), 10, true);
  EXPECT_EQ(c.clipped, 1);
  EXPECT_NEAR(x[9], 8.2, 1e-12);
  EXPECT_EQ(x[0], 3);  // the others untouched
}

// A quantized block of 200 (every sample in the statistics: halves of 100,
// 200 deviations), so the medians are taken by the bracketed selection
// among heavy ties. Each half holds 30 zeros, 40 ones and 30 twos, shuffled:
// both medians are 1, the line is flat at 1, the deviations are 80 zeros and
// 120 ones (the spike's among them), their upper median 1: scale 1.4826.
// The spike of 100 (deviation 99) is the one sample beyond 10 scales.
TEST(Outliers, MediansAmongTiesAreExact) {
  std::vector<double> x;
  for (int half = 0; half < 2; ++half) {
    std::vector<double> h;
    for (int i = 0; i < 100; ++i) h.push_back(i < 30 ? 0.0 : i < 70 ? 1.0 : 2.0);
    for (size_t i = 0; i < h.size(); ++i) std::swap(h[i], h[(i * 37 + 11) % h.size()]);  // a fixed shuffle
    x.insert(x.end(), h.begin(), h.end());
  }
  const size_t spike = std::find(x.begin() + 100, x.end(), 2.0) - x.begin();
  x[spike] = 100;
  const OutlierScan s = ScanOutlierBlock(x.data(), x.size(), 10, false);
  EXPECT_DOUBLE_EQ(s.robust_sigma, 1.4826);
  EXPECT_EQ(s.count, 1);
  ASSERT_EQ(s.first.size(), 1u);
  EXPECT_EQ(s.first[0], static_cast<int64_t>(spike));
  EXPECT_NEAR(s.largest_sigmas, 99 / 1.4826, 1e-9);
}

// White noise of sigma 0.5 with 25 spikes of 50 sigma among 2e6 samples,
// on a plateau, a steep ramp (the rate moves by 2e4 sigma over the series),
// and a slow sine drift of 400 sigma: every spike found, no normal sample
// (10 sigma has probability 1.5e-23), and the scale is the noise's within
// 8% (one block's 512-sample estimate). A scale about one median of the
// whole series would take the ramp for scatter and find nothing.
TEST(Outliers, SpikesOnAPlateauARampAndADrift) {
  for (int shape = 0; shape < 3; ++shape) {
    Rng rng(7 + shape);
    std::vector<double> x(2000000);
    for (size_t i = 0; i < x.size(); ++i) {
      const double t = static_cast<double>(i) / x.size();
      const double signal = shape == 0 ? 3.0 : shape == 1 ? 1e4 * t : 200 * std::sin(6.283 * 3 * t);
      x[i] = signal + 0.5 * rng.Normal();
    }
    for (int k = 0; k < 25; ++k) x[1000 + 79999 * k] += (k % 2 ? -25.0 : 25.0);
    const OutlierScan s = ScanOutliers(x.data(), x.size(), 10, false);
    EXPECT_NEAR(s.robust_sigma, 0.5, 0.04) << shape;
    EXPECT_EQ(s.count, 25) << shape;
    EXPECT_EQ(s.first, (std::vector<int64_t>{1000, 80999, 160998, 240997, 320996})) << shape;
    // Blocks shared among threads give the same scan.
    const OutlierScan two = ScanOutliers(x.data(), x.size(), 10, false, 5, 2);
    EXPECT_EQ(two.count, s.count);
    EXPECT_EQ(two.first, s.first);
    EXPECT_EQ(two.robust_sigma, s.robust_sigma);
    EXPECT_EQ(ScanOutliers(x.data(), x.size(), 10, true, 5, 2).clipped, 25) << shape;
    // Clipped to the line: a second scan finds none.
    EXPECT_EQ(ScanOutliers(x.data(), x.size(), 10, false).count, 0) << shape;
  }
}

// A burst of ten spikes in 0.5 s (every fifth sample, a slip ring's): each
// one found, none of its neighbours.
TEST(Outliers, ABurstIsCountedSampleBySample) {
  Rng rng(3);
  std::vector<double> x(30000);
  for (double& v : x) v = 0.8 + 1.8 * rng.Normal();
  for (int k = 0; k < 10; ++k) x[12000 + 5 * k] += (k % 2 ? -1 : 1) * 2e4;
  const OutlierScan s = ScanOutliers(x.data(), x.size(), 10, false);
  EXPECT_EQ(s.count, 10);
  EXPECT_EQ(s.first, (std::vector<int64_t>{12000, 12005, 12010, 12015, 12020}));
}

// A quantized log whose samples mostly share one level has no robust
// scale: nothing is called an outlier.
TEST(Outliers, NoScaleNoOutliers) {
  std::vector<double> x(1000, 2.0);
  x[10] = 50;
  const OutlierScan s = ScanOutliers(x.data(), x.size(), 10, true);
  EXPECT_EQ(s.robust_sigma, 0);
  EXPECT_EQ(s.count, 0);
  EXPECT_EQ(x[10], 50);
}

// The fit's stations are scanned as their samples stream in; the blocks
// are those of the whole series, so the stream finds and clips exactly what
// a scan of the station's samples at once does (the last block takes up to
// twice a block: 3.5 blocks here).
TEST(Outliers, AStreamedStationIsScannedAsTheWholeSeries) {
  Plan plan;
  plan.sample_rate_hz = 100;
  plan.settle_s = 0;
  Station st;
  st.id = "s";
  st.duration_s = 3.5 * kOutlierBlockSamples / plan.sample_rate_hz;
  plan.Append(st);
  Rng rng(5);
  std::vector<double> y(static_cast<size_t>(plan.stations[0].num_samples));
  for (size_t i = 0; i < y.size(); ++i) y[i] = 0.002 * i + rng.Normal() + (i % 3001 == 7 ? 40.0 : 0.0);
  ObservationOptions options;
  options.clip_outliers_k = 8;
  BinAccumulator acc(plan, options);
  for (size_t i = 0; i < y.size(); ++i) acc.Add(0, i / plan.sample_rate_hz, y[i], 25.0);
  const std::vector<Bin> bins = acc.Finish();
  std::vector<double> whole = y;
  const OutlierScan s = ScanOutliers(whole.data(), whole.size(), 8, true);
  const StationFaults f = acc.Faults()[0];
  EXPECT_EQ(f.outliers, s.count);
  EXPECT_EQ(f.clipped, s.clipped);
  EXPECT_GE(s.count, 4);
  ASSERT_EQ(bins.size(), 1u);
  double mean = 0;
  for (double v : whole) mean += v / static_cast<double>(whole.size());
  EXPECT_NEAR(bins[0].mean_output_deg_h, mean, 1e-9);
}

// The whole-series scan skips a clean block's median (NoneBeyond); its
// verdicts must be those of every block scanned with its scale, sample by
// sample, for spikes placed at and about the threshold.
TEST(Outliers, TheWholeSeriesScanGivesEachBlocksOwnVerdict) {
  Rng rng(11);
  const size_t n = 40 * kOutlierBlockSamples + 123;
  std::vector<double> y(n);
  for (size_t i = 0; i < n; ++i) y[i] = 3.0 + 1e-4 * static_cast<double>(i) + rng.Normal();
  for (size_t i = 500; i < n; i += 2711) y[i] += (i % 2 ? 1 : -1) * (8.0 + 5.0 * rng.Uniform());  // 8..13: about k = 10
  for (bool clip : {false, true}) {
    std::vector<double> whole = y, blocks = y;
    const OutlierScan s = ScanOutliers(whole.data(), n, 10, clip, 1000, 2);
    OutlierScan by_block;
    for (size_t b = 0; b < n; b += kOutlierBlockSamples) {
      const size_t len = FullBlockReady(n - b) ? kOutlierBlockSamples : n - b;
      by_block.Merge(ScanOutlierBlock(blocks.data() + b, len, 10, clip, static_cast<int64_t>(b), 1000), 1000);
      if (len != kOutlierBlockSamples) break;
    }
    EXPECT_GT(s.count, 10);
    EXPECT_LT(s.count, static_cast<int64_t>(n / 2711));  // some spikes stay inside
    EXPECT_EQ(s.count, by_block.count);
    EXPECT_EQ(s.first, by_block.first);
    EXPECT_EQ(s.clipped, by_block.clipped);
    EXPECT_EQ(s.largest_sigmas, by_block.largest_sigmas);
    EXPECT_EQ(s.robust_sigma, by_block.robust_sigma);  // the first block's
    EXPECT_EQ(whole, blocks);
  }
}

}  // namespace
}  // namespace gyrocal
