// Allan deviation against published values (NIST SP 1065 NBS14) and closed
// forms; noise-term recovery from simulated runs, with no invented terms.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "calib/noise.h"
#include "calib/rng.h"
#include "estimators/allan.h"
#include "estimators/allan_analysis.h"
#include "calib/error.h"
#include "calib/spec.h"
#include "estimators/noise_fit.h"
#include "io/number.h"
#include "io/rate_series.h"
#include "test_helpers.h"

namespace gyrocal {
namespace {

// The NBS14 1000-point set (NIST SP 1065): n(0) = 1234567890,
// n(i+1) = 16807 n(i) mod (2^31 - 1), x(i) = n(i) / (2^31 - 1), as
// fractional frequency at tau0 = 1 s.
std::vector<double> Nbs14() {
  std::vector<double> y;
  int64_t n = 1234567890;
  for (int i = 0; i < 1000; ++i) {
    y.push_back(static_cast<double>(n) / 2147483647.0);
    n = (16807 * n) % 2147483647;
  }
  return y;
}

TEST(Allan, Nbs14PublishedAdevAndOadev) {
  const auto y = Nbs14();
  // NIST SP 1065, table 31 (Riley): ADEV and OADEV at tau = 1, 10, 100 s.
  const double adev[] = {2.922319e-01, 9.965736e-02, 3.897804e-02};
  const double oadev[] = {2.922319e-01, 9.159953e-02, 3.241343e-02};
  const int64_t ms[] = {1, 10, 100};
  const auto phase = PhaseFromRate(y, 1.0);
  const auto o = OverlappingAvarFromPhase(phase, 1.0, {1, 10, 100}, 2);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(std::sqrt(NonOverlappingAvar(y, 1.0, ms[i]).avar) / adev[i], 1.0, 1e-6) << ms[i];
    EXPECT_NEAR(std::sqrt(o[i].avar) / oadev[i], 1.0, 1e-6) << ms[i];
  }
  EXPECT_EQ(o[1].clusters, 1001 - 20);  // N + 1 - 2m terms in the overlapping sum
}

TEST(Allan, BlockedPassesMatchTheDefinitionAtEveryFactor) {
  // The passes run the factors together in blocks of i: factors whose
  // sums end inside a block, past several blocks, on a multiple of 4 or
  // not, and one too long for any term, against the definition summed in
  // long double, and with any number of threads the same bits.
  Rng rng(11);
  std::vector<double> y(10007);
  for (auto& v : y) v = 3.0 + rng.Normal();
  const auto x = PhaseFromRate(y, 0.5);
  const std::vector<int64_t> ms = {1, 3, 4, 7, 2048, 2049, 4999, 5003, 5004};
  const auto one = OverlappingAvarFromPhase(x, 0.5, ms, 1);
  const auto three = OverlappingAvarFromPhase(x, 0.5, ms, 3);
  for (size_t k = 0; k < ms.size(); ++k) {
    const int64_t m = ms[k], terms = static_cast<int64_t>(x.size()) - 2 * m;
    EXPECT_EQ(one[k].avar, three[k].avar) << m;
    if (terms < 1) {
      EXPECT_EQ(one[k].clusters, 0) << m;
      continue;
    }
    long double sum = 0;
    for (int64_t i = 0; i < terms; ++i) {
      const long double d = (long double)x[i + 2 * m] - 2.0L * x[i + m] + x[i];
      sum += d * d;
    }
    const double tau = m * 0.5;
    EXPECT_EQ(one[k].clusters, terms) << m;
    EXPECT_NEAR(one[k].avar / static_cast<double>(sum / (2.0L * tau * tau * terms)), 1.0, 1e-12) << m;
  }
}

TEST(Allan, FactorsInOctavesTakenTogetherGiveEachOnesOwnSum) {
  // Factors in octaves go through the passes up to four at a time. Runs of
  // one to seven octaves, out of order, ending inside and past blocks, one
  // with only a few terms: each the same bits as a pass of its own, on any
  // number of threads, and the definition in long double.
  Rng rng(12);
  std::vector<double> y(10007);
  for (auto& v : y) v = -2.0 + 0.01 * rng.Normal();
  const auto x = PhaseFromRate(y, 0.01);
  const std::vector<int64_t> ms = {12, 1, 2, 4, 8, 16, 32, 64, 3, 6, 625, 1250, 2500, 5000, 5003, 24};
  const auto one = OverlappingAvarFromPhase(x, 0.01, ms, 1);
  const auto two = OverlappingAvarFromPhase(x, 0.01, ms, 2);
  for (size_t k = 0; k < ms.size(); ++k) {
    const int64_t m = ms[k], terms = static_cast<int64_t>(x.size()) - 2 * m;
    EXPECT_EQ(one[k].avar, two[k].avar) << m;
    EXPECT_EQ(one[k].avar, OverlappingAvarFromPhase(x, 0.01, {m}, 1)[0].avar) << m;
    if (terms < 1) continue;
    long double sum = 0;
    for (int64_t i = 0; i < terms; ++i) {
      const long double d = (long double)x[i + 2 * m] - 2.0L * x[i + m] + x[i];
      sum += d * d;
    }
    const double tau = m * 0.01;
    EXPECT_NEAR(one[k].avar / static_cast<double>(sum / (2.0L * tau * tau * terms)), 1.0, 1e-12) << m;
  }
}

TEST(Allan, ANonFiniteSampleIsNamedNotAnalysed) {
  // From memory (a file's reader refuses them first): a NaN, or an
  // infinity that a clip would otherwise take for a spike.
  Rng rng(13);
  std::vector<double> y(20000);
  for (auto& v : y) v = rng.Normal();
  for (double bad : {std::nan(""), -HUGE_VAL}) {
    y[777] = bad;
    for (bool clip : {false, true}) {
      AllanAnalysisOptions o;
      o.source = "gyro.csv";
      if (clip) o.clip_outliers_k = 5.0;
      try {
        AnalyseAllan(SeriesView(y.data(), y.size()), 0.1, o);
        ADD_FAILURE() << "no error for " << bad << (clip ? " with clip" : "");
      } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("sample 777 (t = 77.7 s) is not a finite number"), std::string::npos)
            << e.what();
      }
    }
  }
}

TEST(Allan, WhiteNoiseConfidenceIntervalsCoverTheTruth) {
  // 68% intervals from the Greenhall-Riley edf: over 200 seeds about 68% of
  // them must hold the true ADEV (binomial sd 3.3%).
  const double sigma = 2.0, tau0 = 0.1;
  const std::vector<int64_t> ms = {1, 8, 64, 512};
  std::vector<int> hits(ms.size(), 0);
  const int seeds = 200;
  for (int s = 0; s < seeds; ++s) {
    Rng rng(500 + s);
    std::vector<double> y(20000);
    for (auto& v : y) v = sigma * rng.Normal();
    const auto a = AllanDeviation(PhaseFromRate(y, tau0), tau0, ms, 1);
    for (size_t i = 0; i < ms.size(); ++i) {
      const double truth = sigma / std::sqrt(double(ms[i]));
      hits[i] += a[i].adev_lo <= truth && truth <= a[i].adev_hi;
      if (s == 0) {
        EXPECT_EQ(a[i].alpha, 0) << "white FM identified at m = " << ms[i];
      }
    }
  }
  for (size_t i = 0; i < ms.size(); ++i) EXPECT_NEAR(hits[i] / double(seeds), 0.683, 0.1) << "m=" << ms[i];
}

// A static log with a few dropped samples (five isolated, one run of five
// and one of ten): they are bridged by linear interpolation, and the Allan
// deviation stays inside the gap-free analysis' 68% interval at every tau.
// A gap of eleven stays an error.
TEST(Allan, AFewDroppedSamplesAreBridged) {
  testing::TempDir dir;
  Rng rng(77);
  const int n = 40000;
  std::vector<double> y(n);
  for (auto& v : y) v = 36.0 + 6.0 * rng.Normal();  // white, deg/h
  auto csv = [&](const std::vector<int>& drop) {
    std::string text = "time_s,rate_deg_h\n";
    size_t d = 0;
    for (int i = 0; i < n; ++i) {
      if (d < drop.size() && drop[d] == i) {
        ++d;
        continue;
      }
      text += FormatDouble(0.01 * i) + "," + FormatDouble(y[i]) + "\n";
    }
    return text;
  };
  std::vector<int> drops = {500, 4100, 9001, 17777, 30000};
  for (int k = 0; k < 5; ++k) drops.push_back(22000 + k);
  for (int k = 0; k < 10; ++k) drops.push_back(35000 + k);
  std::sort(drops.begin(), drops.end());
  const std::string whole = dir.Write("whole.csv", csv({}));
  const std::string gappy = dir.Write("gappy.csv", csv(drops));
  RateSeries a = ReadRateSeries(whole, std::nullopt, std::nullopt);
  RateSeries b = ReadRateSeries(gappy, std::nullopt, std::nullopt);
  EXPECT_EQ(a.bridged_samples, 0);
  EXPECT_EQ(b.bridged_samples, static_cast<int64_t>(drops.size()));
  ASSERT_EQ(b.size(), a.size());
  EXPECT_DOUBLE_EQ(b.tau0_s, 0.01);
  const auto ms = AveragingFactors(TauSpacing::kOctave, n, 0.01, {}, 0, nullptr);
  const auto ra = AllanDeviation(a.RatesToPhase(), 0.01, ms, 1);
  const auto rb = AllanDeviation(b.RatesToPhase(), 0.01, ms, 1);
  ASSERT_EQ(ra.size(), rb.size());
  for (size_t i = 0; i < ra.size(); ++i)
    EXPECT_TRUE(ra[i].adev_lo <= rb[i].adev && rb[i].adev <= ra[i].adev_hi) << "tau " << ra[i].tau_s;
  drops.clear();
  for (int k = 0; k < 11; ++k) drops.push_back(20000 + k);
  const std::string too_long = dir.Write("long.csv", csv(drops));
  testing::ExpectError([&] { ReadRateSeries(too_long, std::nullopt, std::nullopt); }, too_long, 20002,  // the row after the gap
                       "uneven sampling");
}

// One gyro of a triad's log (allan --gyro): the file's errors are found by
// reading it again, with the same gyro's column (read without it, a triad's
// log has no output column, and every bad row or drop was reported as "name
// the gyro", which the user had done).
TEST(Allan, ATriadsGyroColumnKeepsItsOwnErrors) {
  testing::TempDir dir;
  const auto csv = [](int bad_row, int dropped_row, double late_s) {
    std::string text = "time_s,rate_x_deg_s,rate_y_deg_s,rate_z_deg_s\n";
    for (int i = 0; i < 2000; ++i) {
      if (i == dropped_row) continue;
      const double t = 0.01 * i + (i == 1000 ? late_s : 0.0);
      text += FormatDouble(t) + "," + (i == bad_row ? std::string("x") : FormatDouble(0.001 * (i % 7))) + ",0.5,-0.5\n";
    }
    return text;
  };
  const std::string text = dir.Write("text.csv", csv(99, -1, 0));
  testing::ExpectError([&] { ReadRateSeries(text, std::nullopt, std::nullopt, int64_t{1} << 40, std::nullopt, "x"); },
                       text, 101, "column 'rate_x_deg_s': 'x' is not a number");
  const std::string late = dir.Write("late.csv", csv(-1, -1, 0.008));
  testing::ExpectError([&] { ReadRateSeries(late, std::nullopt, std::nullopt, int64_t{1} << 40, std::nullopt, "y"); },
                       late, 1002, "uneven sampling");
  // One dropped sample is bridged, from the same gyro's column.
  const std::string drop = dir.Write("drop.csv", csv(-1, 500, 0));
  const RateSeries z = ReadRateSeries(drop, std::nullopt, std::nullopt, int64_t{1} << 40, std::nullopt, "z");
  EXPECT_EQ(z.bridged_samples, 1);
  ASSERT_EQ(z.size(), 2000u);
  EXPECT_EQ(z.rate()[500], -0.5);
}

TEST(Allan, GreenhallEdfKnownCases) {
  // The simple forms of NIST SP 1065 table 5 (Howe) agree where they hold:
  // white FM edf = (3(N-1)/(2m) - 2(N-2)/N) * 4m^2/(4m^2 + 5), and random
  // walk FM edf = (N-2)/(m (N-3)^2) ((N-1)^2 - 3m(N-1) + 4m^2).
  const int64_t N = 100001;
  for (int64_t m : {64, 256, 1024}) {
    const double white = (3.0 * (N - 1) / (2.0 * m) - 2.0 * (N - 2) / N) * (4.0 * m * m) / (4.0 * m * m + 5.0);
    EXPECT_NEAR(GreenhallEdf(0, m, N) / white, 1.0, 0.03) << m;
    const double n = N, walk = (n - 2) / (m * (n - 3) * (n - 3)) * ((n - 1) * (n - 1) - 3.0 * m * (n - 1) + 4.0 * m * m);
    EXPECT_NEAR(GreenhallEdf(-2, m, N) / walk, 1.0, 0.1) << m;
  }
  EXPECT_NEAR(GreenhallEdf(0, 4, N) / (3.0 * (N - 1) / 8.0 * 64.0 / 69.0), 1.0, 0.15);  // small m: near
  // Random walk FM has fewer degrees of freedom than white FM.
  EXPECT_LT(GreenhallEdf(-2, 256, N), 0.7 * GreenhallEdf(0, 256, N));
}

// The upper bound at coverage factor k against the chi-square table: with
// 10 degrees of freedom the 2.5% point is 3.24697 (Abramowitz and Stegun,
// Table 26.8), so at k = 1.959964 (one-sided 97.5%) the bound is
// sqrt(10 / 3.24697) times the estimate; at k = 1 it is the analysis's own
// 68% upper end.
TEST(Allan, UpperBoundAtCoverageKFromTheChiSquareTable) {
  AdevPoint p;
  p.adev = 2.0;
  p.edf = 10;
  EXPECT_NEAR(AdevUpperAtK(p, 1.959964), 2.0 * std::sqrt(10 / 3.24697), 2e-5);
  p.edf = 0;
  EXPECT_EQ(AdevUpperAtK(p, 2.0), 0.0);  // no edf, no bound
  Rng rng(11);
  std::vector<double> y(20000);
  for (auto& v : y) v = rng.Normal();
  for (const AdevPoint& q : AllanDeviation(PhaseFromRate(y, 0.01), 0.01, {1, 4, 16, 64}, 1)) {
    EXPECT_NEAR(AdevUpperAtK(q, 1.0), q.adev_hi, 1e-9 * q.adev_hi) << q.tau_s;
    EXPECT_GT(AdevUpperAtK(q, 2.0), q.adev_hi) << q.tau_s;
  }
}

TEST(Allan, NoiseTypeIdentification) {
  Rng rng(42);
  std::vector<double> white(100000), walk(100000);
  double w = 0;
  for (size_t i = 0; i < white.size(); ++i) {
    white[i] = rng.Normal();
    w += rng.Normal();
    walk[i] = w;
  }
  int alpha = 99;
  ASSERT_TRUE(IdentifyNoise(PhaseFromRate(white, 1.0), 1.0, 4, &alpha));
  EXPECT_EQ(alpha, 0);
  ASSERT_TRUE(IdentifyNoise(PhaseFromRate(walk, 1.0), 1.0, 4, &alpha));
  EXPECT_EQ(alpha, -2);
  // White phase: the rate is a first difference of white noise.
  std::vector<double> wpm(100000);
  double prev = rng.Normal();
  for (auto& v : wpm) {
    const double x = rng.Normal();
    v = x - prev;
    prev = x;
  }
  ASSERT_TRUE(IdentifyNoise(PhaseFromRate(wpm, 1.0), 1.0, 1, &alpha));
  EXPECT_EQ(alpha, 2);
  EXPECT_FALSE(IdentifyNoise(PhaseFromRate(white, 1.0), 1.0, 5000, &alpha));  // 20 blocks
}

TEST(Allan, DenseFactorsTakeTheNoiseTypeOfTheOctaveBelow) {
  // White PM (a differenced white phase) over white FM: the type changes
  // from 2 to 0 within the first decades. With every m, the type is
  // identified at the octaves and each m between takes the one below it.
  Rng rng(5);
  std::vector<double> y(200000);
  double prev = 0;
  for (auto& v : y) {
    const double x = rng.Normal();
    v = rng.Normal() + 3.0 * (x - prev);
    prev = x;
  }
  const auto phase = PhaseFromRate(y, 1.0);
  std::vector<int64_t> dense, octaves;
  for (int64_t m = 1; m <= 300; ++m) dense.push_back(m);
  for (int64_t m = 1; m <= 300; m *= 2) octaves.push_back(m);
  const auto a = AllanDeviation(phase, 1.0, dense, 2);
  const auto o = AllanDeviation(phase, 1.0, octaves, 2);
  ASSERT_EQ(a.size(), dense.size());
  EXPECT_EQ(o.front().alpha, 2);
  EXPECT_EQ(o.back().alpha, 0);
  for (const auto& p : a) {
    size_t k = 0;
    while (k + 1 < o.size() && o[k + 1].m <= p.m) ++k;
    EXPECT_EQ(p.alpha, o[k].alpha) << "m = " << p.m;
  }
}

TEST(Allan, AveragingFactors) {
  bool capped = false;
  EXPECT_EQ(AveragingFactors(TauSpacing::kOctave, 20, 1.0, {}, 0, nullptr), (std::vector<int64_t>{1, 2, 4, 8}));
  EXPECT_EQ(AveragingFactors(TauSpacing::kDecade, 300, 1.0, {}, 0, nullptr),
            (std::vector<int64_t>{1, 2, 5, 10, 20, 50, 100}));
  EXPECT_EQ(AveragingFactors(TauSpacing::kAll, 1000000, 1.0, {}, 50, &capped).size(), 50u);
  EXPECT_TRUE(capped);
  EXPECT_EQ(AveragingFactors(TauSpacing::kList, 1000, 0.1, {0.1, 2.0, 2.04}, 0, nullptr),
            (std::vector<int64_t>{1, 20, 20}));
}

// Simulates a static run with the given terms and fits the noise terms.
NoiseFitResult Recover(const NoiseTerms& t, double fs, int64_t n, uint64_t seed) {
  RandomDrift d(t, fs, 1.0, n / fs / 2, seed);
  std::vector<double> y(n);
  for (auto& v : y) v = 15.0 + d.Next_deg_h();  // with a bias: removed by the phase's mean
  if (t[kQ_arcsec] > 0) {
    AngleQuantizer q(std::sqrt(12.0) * t[kQ_arcsec]);
    for (auto& v : y) v = q.Counts(v / 3600.0 / fs) * q.step_deg() * fs * 3600.0;
  }
  const auto ms = AveragingFactors(TauSpacing::kOctave, n, 1 / fs, {}, 0, nullptr);
  return FitNoiseTerms(AllanDeviation(PhaseFromRate(y, 1 / fs), 1 / fs, ms, 2), 1.0);
}

TEST(NoiseFit, DenseTausClaimNoMoreThanOctaves) {
  // Every m up to 2000 (as --taus all gives) holds no more information
  // than the octaves among them: the same N with the same sigma, not one
  // sqrt(100) times smaller.
  const double fs = 100.0;
  const int64_t n = 400000;
  RandomDrift d(NoiseTerms{0, 0.5, 0, 0, 0, 0, 0}, fs, 1.0, n / fs / 2, 77);
  std::vector<double> y(n);
  for (auto& v : y) v = d.Next_deg_h();
  const auto phase = PhaseFromRate(y, 1 / fs);
  bool capped = false;
  std::vector<int64_t> octaves;  // m = 1, 2, 4, ..., 1024: the octaves of the dense set
  for (int64_t m = 1; m <= 2000; m *= 2) octaves.push_back(m);
  const auto octave = FitNoiseTerms(AllanDeviation(phase, 1 / fs, octaves, 2), 1.0);
  const auto all = FitNoiseTerms(
      AllanDeviation(phase, 1 / fs, AveragingFactors(TauSpacing::kAll, n, 1 / fs, {}, 2000, &capped), 2), 1.0);
  ASSERT_TRUE(!octave.terms[kN_deg_rt_h].undetermined);
  ASSERT_TRUE(!all.terms[kN_deg_rt_h].undetermined);
  EXPECT_EQ(all.points, 11);
  EXPECT_NEAR(*all.terms[kN_deg_rt_h].sigma / *octave.terms[kN_deg_rt_h].sigma, 1.0, 1e-9);
  // A list in any order is the same list.
  std::vector<int64_t> shuffled(octaves.rbegin(), octaves.rend());
  std::swap(shuffled[2], shuffled[7]);
  const auto mixed = FitNoiseTerms(AllanDeviation(phase, 1 / fs, shuffled, 2), 1.0);
  EXPECT_EQ(mixed.points, 11);
  EXPECT_EQ(mixed.terms[kN_deg_rt_h].value, octave.terms[kN_deg_rt_h].value);
  EXPECT_EQ(*mixed.terms[kN_deg_rt_h].sigma, *octave.terms[kN_deg_rt_h].sigma);
  EXPECT_NEAR(all.terms[kN_deg_rt_h].value, 0.5, 3 * *all.terms[kN_deg_rt_h].sigma);
}

void ExpectOnly(const NoiseFitResult& f, std::initializer_list<int> present) {
  for (int k = 0; k < kNoiseSize; ++k) {
    const bool want = std::find(present.begin(), present.end(), k) != present.end();
    EXPECT_EQ(!f.terms[k].undetermined, want) << kNoise[k].key;
  }
}

void ExpectWithin(const Estimate& e, double truth, double n_sigma, const char* what) {
  ASSERT_FALSE(e.undetermined) << what;
  ASSERT_TRUE(e.sigma.has_value()) << what;
  EXPECT_GT(*e.sigma, 0) << what;
  EXPECT_NEAR(e.value, truth, n_sigma * *e.sigma) << what << " value " << e.value << " sigma " << *e.sigma;
  ASSERT_TRUE(e.tau_range_s.has_value()) << what;
  EXPECT_LE((*e.tau_range_s)[0], (*e.tau_range_s)[1]) << what;
}

TEST(NoiseFit, WhiteNoiseGivesNAndInventsNothing) {
  NoiseTerms t;
  t[kN_deg_rt_h] = 0.6;
  for (uint64_t seed : {1, 2, 3, 4, 5}) {
    const NoiseFitResult f = Recover(t, 10, 400000, seed);
    ExpectOnly(f, {kN_deg_rt_h});
    ExpectWithin(f.terms[kN_deg_rt_h], 0.6, 4, "N");
    ASSERT_TRUE(f.N_slope_deg_rt_h);  // the -1/2 line read at 1 h
    EXPECT_NEAR(*f.N_slope_deg_rt_h, 0.6, 0.05);
    EXPECT_FALSE(f.K_slope_deg_h_rt_h);
    // No B, but a bound on it: the lowest point's upper bound / 0.664, above
    // the floor read-out (the point itself / 0.664), within 3x of it.
    ASSERT_TRUE(f.B_upper_bound_deg_h);
    EXPECT_GT(*f.B_upper_bound_deg_h, f.B_floor_deg_h);
    EXPECT_LT(*f.B_upper_bound_deg_h, 3 * f.B_floor_deg_h);
    Spec s;
    ApplyNoiseFit(f, "test", &s);
    ASSERT_TRUE(s.noise[kB_deg_h].undetermined);
    EXPECT_EQ(s.noise[kB_deg_h].upper_bound, f.B_upper_bound_deg_h);
  }
}

TEST(NoiseFit, SigmaOfNMatchesTheScatterOverSeeds) {
  // 30 seeds: the RMS of (N - truth) / sigma must be near 1 (a sigma off by
  // 2x would give 0.5 or 2).
  NoiseTerms t;
  t[kN_deg_rt_h] = 0.6;
  double z2 = 0;
  const int seeds = 30;
  for (int s = 0; s < seeds; ++s) {
    const NoiseFitResult f = Recover(t, 10, 200000, 100 + s);
    ASSERT_TRUE(!f.terms[kN_deg_rt_h].undetermined);
    z2 += std::pow((f.terms[kN_deg_rt_h].value - 0.6) / *f.terms[kN_deg_rt_h].sigma, 2) / seeds;
  }
  EXPECT_GT(std::sqrt(z2), 0.6);
  EXPECT_LT(std::sqrt(z2), 1.4);
}

TEST(NoiseFit, QuantizationAndWhite) {
  NoiseTerms t;
  t[kN_deg_rt_h] = 0.6;
  t[kQ_arcsec] = 5.0;  // 3 Q^2 / tau0^2 is 37% of the variance at tau0
  const NoiseFitResult f = Recover(t, 10, 200000, 7);
  ExpectOnly(f, {kQ_arcsec, kN_deg_rt_h});
  ExpectWithin(f.terms[kQ_arcsec], 5.0, 4, "Q");
  ExpectWithin(f.terms[kN_deg_rt_h], 0.6, 4, "N");
}

TEST(NoiseFit, BiasInstabilityAndWhite) {
  NoiseTerms t;
  t[kN_deg_rt_h] = 0.6;
  t[kB_deg_h] = 1.0;
  const NoiseFitResult f = Recover(t, 10, 1000000, 8);
  ExpectOnly(f, {kN_deg_rt_h, kB_deg_h});
  ExpectWithin(f.terms[kB_deg_h], 1.0, 4, "B");
  EXPECT_NEAR(f.B_floor_deg_h, 1.0, 0.25);  // flat minimum / 0.664
}

TEST(NoiseFit, RateRandomWalkAndWhite) {
  NoiseTerms t;
  t[kN_deg_rt_h] = 0.3;
  t[kK_deg_h_rt_h] = 3.0;
  const NoiseFitResult f = Recover(t, 10, 2000000, 9);
  ExpectOnly(f, {kN_deg_rt_h, kK_deg_h_rt_h});
  ExpectWithin(f.terms[kK_deg_h_rt_h], 3.0, 4, "K");
  ASSERT_TRUE(f.K_slope_deg_h_rt_h);  // the +1/2 line read at 3 h
  EXPECT_NEAR(*f.K_slope_deg_h_rt_h, 3.0, 1.0);
}

TEST(NoiseFit, RateRampAndWhite) {
  NoiseTerms t;
  t[kN_deg_rt_h] = 0.6;
  t[kR_deg_h2] = 2.0;
  const NoiseFitResult f = Recover(t, 10, 1000000, 10);
  ExpectOnly(f, {kN_deg_rt_h, kR_deg_h2});
  ExpectWithin(f.terms[kR_deg_h2], 2.0, 4, "R");
}

TEST(NoiseFit, GaussMarkovHumpTableICorrelationTime) {
  NoiseTerms t;
  t[kN_deg_rt_h] = 0.6;
  t[kMarkovSigma_deg_h] = 2.0;
  t[kMarkovTau_s] = 1000.0;
  const NoiseFitResult f = Recover(t, 10, 1000000, 11);
  ExpectOnly(f, {kN_deg_rt_h, kMarkovSigma_deg_h, kMarkovTau_s});
  ExpectWithin(f.terms[kMarkovSigma_deg_h], 2.0, 4, "sigma_M");
  ExpectWithin(f.terms[kMarkovTau_s], 1000.0, 4, "T_c");
}

}  // namespace
}  // namespace gyrocal
