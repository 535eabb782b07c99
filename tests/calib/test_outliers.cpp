// Robust outlier detection and clipping, on hand-made series.
#include "calib/outliers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "calib/rng.h"

namespace gyrocal {
namespace {

// The median and MAD of a short series by hand: 1..9 has median 5 and
// absolute deviations 0,1,1,2,2,3,3,4,4, median 2, so sigma = 2.9652.
TEST(Outliers, MedianAndMadByHand) {
  std::vector<double> x = {3, 1, 4, 9, 5, 2, 6, 8, 7, 100};
  const OutlierScan s = FindOutliers(x.data(), x.size() - 1, 10);
  EXPECT_EQ(s.median, 5);
  EXPECT_DOUBLE_EQ(s.robust_sigma, 1.4826 * 2);
  EXPECT_EQ(s.count, 0);
  // With the 100 in: median of ten is the upper middle (6), deviations
  // 3,5,2,3,1,4,0,2,1,94 -> median 3, sigma 4.4478; 100 - 6 = 94 > 10 sigma.
  const OutlierScan t = FindOutliers(x.data(), x.size(), 10);
  EXPECT_EQ(t.median, 6);
  EXPECT_DOUBLE_EQ(t.robust_sigma, 1.4826 * 3);
  EXPECT_EQ(t.count, 1);
  ASSERT_EQ(t.first.size(), 1u);
  EXPECT_EQ(t.first[0], 9);
  EXPECT_EQ(ClipOutliers(t, x.data(), x.size()), 1);
  EXPECT_DOUBLE_EQ(x[9], 6 + 10 * 1.4826 * 3);
  EXPECT_EQ(x[0], 3);  // the others untouched
}

// White noise with 25 spikes of 50 sigma among 2e6 samples: all found (and
// no normal sample: 10 sigma has probability 1.5e-23), the first five kept
// in order; the scale is right to 1% from the 1e6-sample stride.
TEST(Outliers, SpikesInWhiteNoise) {
  Rng rng(7);
  std::vector<double> x(2000000);
  for (double& v : x) v = 3.0 + 0.5 * rng.Normal();
  for (int k = 0; k < 25; ++k) x[1000 + 79999 * k] += (k % 2 ? -25.0 : 25.0);
  const OutlierScan s = FindOutliers(x.data(), x.size(), 10);
  EXPECT_NEAR(s.median, 3.0, 0.005);
  EXPECT_NEAR(s.robust_sigma, 0.5, 0.005);
  EXPECT_EQ(s.count, 25);
  EXPECT_EQ(s.first, (std::vector<int64_t>{1000, 80999, 160998, 240997, 320996}));
  EXPECT_EQ(ClipOutliers(s, x.data(), x.size()), 25);
  EXPECT_EQ(FindOutliers(x.data(), x.size(), 10).count, 0);
}

// A quantized log whose samples mostly share one level has no robust
// scale: nothing is called an outlier.
TEST(Outliers, NoScaleNoOutliers) {
  std::vector<double> x(1000, 2.0);
  x[10] = 50;
  const OutlierScan s = FindOutliers(x.data(), x.size(), 10);
  EXPECT_EQ(s.robust_sigma, 0);
  EXPECT_EQ(s.count, 0);
  EXPECT_EQ(ClipOutliers(s, x.data(), x.size()), 0);
}

}  // namespace
}  // namespace gyrocal
