// A short still record (an IMU's initial interval: 40 s at 100 Hz) of white
// noise and a flicker floor: its last octaves lie above the white line, as
// a floor's or a rate random walk's would. Their slope, which tells the two
// apart, needs more octaves than the record has: no rise term (K, R) may
// take a value there, and each term the curve does not show has its bound.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "calib/rng.h"
#include "estimators/allan_analysis.h"
#include "estimators/noise_fit.h"
#include "independent_noise.h"

namespace gyrocal {
namespace {

AllanAnalysis Analyse(std::vector<double> x, double fs) {
  AllanAnalysisOptions o;
  o.source = "still interval";
  o.threads = 1;
  const size_t n = x.size();
  x.push_back(0.0);  // the room at x[n] that AnalyseAllan(double*, n) writes the phase's last point to
  return AnalyseAllan(x.data(), n, 1.0 / fs, o);
}

// N 0.3 deg/sqrt(h) (180 deg/h a sample at 100 Hz) and B 10 deg/h: the
// floor 6.6 deg/h meets the white line near 8 s, the record's last octave.
std::vector<double> ShortStill_deg_h(uint64_t seed) {
  const double fs = 100;
  const size_t n = 4000;
  const std::vector<double> flicker = testing::FlickerNoise_deg_h(10.0, n, fs, seed + 1000);
  Rng rng(seed);
  std::vector<double> x(n);
  for (size_t i = 0; i < n; ++i) x[i] = 0.3 * 60 * std::sqrt(fs) * rng.Normal() + flicker[i];
  return x;
}

TEST(ShortRecordNoise, ARiseThatAFloorFitsAlikeIsNoTermsValue) {
  int rises = 0, ambiguous = 0;
  for (uint64_t seed = 1; seed <= 40; ++seed) {
    const AllanAnalysis a = Analyse(ShortStill_deg_h(seed), 100);
    const bool rise = !a.fit.terms[kK_deg_h_rt_h].undetermined || !a.fit.terms[kR_deg_h2].undetermined;
    rises += rise;
    if (a.fit.alternative.find("too few octaves") != std::string::npos) {
      ++ambiguous;
      const std::array<Estimate, kNoiseSize> t = NoiseTermsWithBounds(a.fit);
      EXPECT_TRUE(t[kK_deg_h_rt_h].upper_bound_k2) << seed;
      EXPECT_TRUE(t[kB_deg_h].upper_bound_k2) << seed;
    }
  }
  // Of these 40 seeds, a rise took a value in 4 before a floor alike was
  // asked for (a 5% test on a shape it cannot tell); seed 12's last octaves
  // rise as only K fits (chi2 8.1 against 24 for N alone).
  EXPECT_LE(rises, 1);
  EXPECT_GE(ambiguous, 2);
}

}  // namespace
}  // namespace gyrocal
