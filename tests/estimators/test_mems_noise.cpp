// Noise identification on a MEMS-like static log, made the way such a gyro
// makes it: white noise and flicker (B) inside the sensor, then its own
// moving-average low-pass at the output rate, then an output quantized to a
// rate step. The short taus shaped by the filter are found and left out; the
// terms that remain reproduce the curve there. (Which terms: the selection
// between B and a Gauss-Markov term plus a random walk on one realization's
// floor is not settled here yet.)
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <random>
#include <string>

#include <boost/math/distributions/chi_squared.hpp>

#include "calib/noise.h"
#include "calib/outliers.h"
#include "estimators/allan.h"
#include "estimators/allan_analysis.h"
#include "estimators/noise_fit.h"
#include "independent_noise.h"

namespace gyrocal {
namespace {

struct MemsLog {
  std::vector<double> rate_deg_h;
  double tau0_s = 0;
};

// N 2.4 deg/sqrt(h) and B 30 deg/h (they cross near 50 s: a floor from
// about 40 s to the end), a moving average over `filter` samples at 100 Hz,
// output steps of 0.01 deg/s.
MemsLog MakeMemsLog(int64_t n, int filter, uint64_t seed) {
  const double fs = 100;
  NoiseTerms white;
  white[kN_deg_rt_h] = 2.4;
  RandomDrift drift(white, fs, 1, 1, seed);
  const std::vector<double> flicker = testing::FlickerNoise_deg_h(30.0, n, fs, seed + 7);
  MemsLog log;
  log.tau0_s = 1 / fs;
  std::deque<double> window;
  double sum = 0;
  const double step_deg_h = 0.01 * 3600;
  for (int64_t i = 0; i < n; ++i) {
    const double x = 12.0 + drift.Next_deg_h() + flicker[static_cast<size_t>(i)];
    window.push_back(x);
    sum += x;
    if (static_cast<int>(window.size()) > filter) {
      sum -= window.front();
      window.pop_front();
    }
    log.rate_deg_h.push_back(step_deg_h * std::round(sum / window.size() / step_deg_h));
  }
  return log;
}

// N and B found, each within 3 sigma of the truth, and nothing else.
void ExpectOnlyNAndB(const NoiseFitResult& f) {
  for (int k = 0; k < kNoiseSize; ++k) EXPECT_EQ(!f.terms[k].undetermined, k == kN_deg_rt_h || k == kB_deg_h) << kNoise[k].key;
  if (f.terms[kN_deg_rt_h].undetermined || f.terms[kB_deg_h].undetermined) return;
  EXPECT_NEAR(f.terms[kN_deg_rt_h].value, 2.4, 3 * *f.terms[kN_deg_rt_h].sigma);
  EXPECT_NEAR(f.terms[kB_deg_h].value, 30, 3 * *f.terms[kB_deg_h].sigma);
}

NoiseFitResult Analyse(const MemsLog& log, std::vector<AdevPoint>* adev, const NoiseFitOptions& options = {}) {
  AllanAnalysisOptions o;
  o.fit = options;
  AllanAnalysis a = AnalyseAllan(Samples(log.rate_deg_h.begin(), log.rate_deg_h.end()), log.tau0_s, o);
  *adev = a.adev;
  return a.fit;
}

// The exact Allan deviation of the terms at octaves from 10 ms, with an edf
// halving every octave from edf0 (at least 1) and its 68% bounds.
std::vector<AdevPoint> ExactCurve(const NoiseTerms& t, int octaves, double edf0) {
  std::vector<AdevPoint> adev;
  for (int k = 0; k < octaves; ++k) {
    AdevPoint p;
    p.tau_s = 0.01 * std::pow(2.0, k);
    p.adev = std::sqrt(NoiseAvar_deg_h2(t, p.tau_s));
    p.edf = std::max(1.0, edf0 / std::pow(2.0, k));
    p.adev_lo = p.adev * (1 - std::sqrt(0.5 / p.edf));
    p.adev_hi = p.adev * (1 + std::sqrt(0.5 / p.edf));
    adev.push_back(p);
  }
  return adev;
}

TEST(MemsNoise, TheFilterRegionIsLeftOutAndTheTermsFitTheRest) {
  const MemsLog log = MakeMemsLog(1000000, 8, 21);
  std::vector<AdevPoint> adev;
  const NoiseFitResult f = Analyse(log, &adev);
  // The 8-sample average shapes the taus up to several times 0.08 s (its
  // mark fades as 1/tau: 2% at 0.64 s).
  EXPECT_GE(f.fitted_tau_range_s[0], 0.08) << f.excluded_why;
  EXPECT_LE(f.fitted_tau_range_s[0], 1.28) << f.excluded_why;
  EXPECT_FALSE(f.excluded_why.empty());
  ASSERT_FALSE(f.terms[kN_deg_rt_h].undetermined);
  EXPECT_NEAR(f.terms[kN_deg_rt_h].value, 2.4, 0.05 * 2.4);
  // Every power-law term has a bound (its Allan variance alone under every
  // point's 68% upper bound): at least the fitted N, and near B's floor.
  for (int k = 0; k < 5; ++k) ASSERT_TRUE(f.upper_bounds[k]) << kNoise[k].key;
  EXPECT_GE(*f.upper_bounds[kN_deg_rt_h], f.terms[kN_deg_rt_h].value);
  EXPECT_GT(*f.upper_bounds[kB_deg_h], 30.0 * 0.9);
  // The model meets the data inside the fitted range at least as well as the
  // truth does (this realization's flicker lies under the truth's floor from
  // 80 to 160 s and at twice it at the longest tau, edf 2.8: the truth misses
  // three taus, the fit that one).
  const NoiseModelCheck check = CheckNoiseModel(adev, 1.0, f);
  NoiseFitResult truth = f;
  for (Estimate& e : truth.terms) e.undetermined = true;
  truth.terms[kN_deg_rt_h].undetermined = truth.terms[kB_deg_h].undetermined = false;
  truth.terms[kN_deg_rt_h].value = 2.4;
  truth.terms[kB_deg_h].value = 30;
  const NoiseModelCheck truth_check = CheckNoiseModel(adev, 1.0, truth);
  EXPECT_LE(check.missed, truth_check.missed) << check.MissedText();
  EXPECT_LE(check.missed, 1) << check.MissedText();
  // The terms are the truth's, within their sigmas.
  ExpectOnlyNAndB(f);
  // Without the exclusion, the filtered octaves pull the fit: it misses.
  NoiseFitOptions all;
  all.detect_bandwidth = false;
  std::vector<AdevPoint> adev_all;
  const NoiseFitResult g = Analyse(log, &adev_all, all);
  EXPECT_EQ(g.fitted_tau_range_s[0], 0.01);
  EXPECT_GT(CheckNoiseModel(adev_all, 1.0, g).missed, 0);
}

TEST(MemsNoise, TauMinOverridesTheDetection) {
  const MemsLog log = MakeMemsLog(200000, 8, 22);
  NoiseFitOptions o;
  o.tau_min_s = 1.0;
  std::vector<AdevPoint> adev;
  const NoiseFitResult f = Analyse(log, &adev, o);
  EXPECT_NEAR(f.fitted_tau_range_s[0], 1.28, 0.01);  // the first octave from 1 s
  EXPECT_NE(f.excluded_why.find("--tau-min"), std::string::npos);
}

// A Gauss-Markov term whose correlation time lies below the second tau
// shapes only the first octaves: fitted, its T_c pins at the bound. That is
// not a term: on the exact curve of white noise plus such a process (T_c 8
// ms, taus from 10 ms) no Gauss-Markov term within two octaves of the
// shortest tau is reported.
TEST(MemsNoise, AGaussMarkovTermAtTheEdgeIsNotATerm) {
  NoiseTerms t;
  t[kN_deg_rt_h] = 0.3;
  t[kMarkovSigma_deg_h] = 150;
  t[kMarkovTau_s] = 0.008;
  const std::vector<AdevPoint> adev = ExactCurve(t, 15, 2e4);
  NoiseFitOptions o;
  o.detect_bandwidth = false;
  const NoiseFitResult f = FitNoiseTerms(adev, 1.0, o);
  // Without the rule the fit reports T_c = 0.02 s, pinned at its bound.
  // (With it, the selection may still give the shape to a term further in:
  // the term selection itself is not settled here yet.)
  EXPECT_TRUE(f.terms[kMarkovSigma_deg_h].undetermined || f.terms[kMarkovTau_s].value >= 4 * 0.01)
      << f.terms[kMarkovTau_s].value << " s, " << f.terms[kMarkovSigma_deg_h].value << " deg/h";
  ASSERT_FALSE(f.terms[kN_deg_rt_h].undetermined);
}

// The Annex C -1/2 read-out takes one contiguous run: two stray long-tau
// points whose slope between them happens to be -1/2 (at four times the
// white level) do not pull N, as they did when every such point counted.
TEST(MemsNoise, TheSlopeReadOutUsesOneContiguousRun) {
  NoiseTerms t;
  t[kN_deg_rt_h] = 2.5;
  t[kB_deg_h] = 30;
  std::vector<AdevPoint> adev = ExactCurve(t, 16, 1e4);
  adev[14].adev = 4 * 150.0 / std::sqrt(adev[14].tau_s);  // 4 x the white line, slope -1/2 between them
  adev[15].adev = 4 * 150.0 / std::sqrt(adev[15].tau_s);
  NoiseFitOptions o;
  o.detect_bandwidth = false;
  const NoiseFitResult f = FitNoiseTerms(adev, 1.0, o);
  ASSERT_TRUE(f.N_slope_deg_rt_h && f.N_slope_sigma);
  EXPECT_NEAR(*f.N_slope_deg_rt_h, 2.5, 0.05 * 2.5);
  EXPECT_LT(f.N_slope_taus_s[1], 100.0);
  EXPECT_GT(*f.N_slope_sigma, 0.0);
}

// Pulse output: S0 = 0.5 arcsec, N = 0.1 deg/sqrt(h) at 100 Hz. The
// quantization is plain at the first taus (a sixth of the variance at 10 ms,
// where the edf is near 1e6): Q within 15% of S0/sqrt(12), N within 2%.
TEST(MemsNoise, QuantizationOfPulsesIsFound) {
  NoiseTerms t;
  t[kN_deg_rt_h] = 0.1;
  RandomDrift d(t, 100, 1, 1, 8);
  AngleQuantizer pulses(0.5);
  MemsLog log;
  log.tau0_s = 0.01;
  for (int i = 0; i < 1000000; ++i) {
    const double counts = pulses.Counts((15.0 + d.Next_deg_h()) / 3600.0 * 0.01);
    log.rate_deg_h.push_back(counts * 0.5 / 0.01);  // arcsec/s = deg/h
  }
  std::vector<AdevPoint> adev;
  const NoiseFitResult f = Analyse(log, &adev);
  ASSERT_FALSE(f.terms[kQ_arcsec].undetermined);
  EXPECT_NEAR(f.terms[kQ_arcsec].value, 0.5 / std::sqrt(12.0), 0.15 * 0.5 / std::sqrt(12.0));
  ASSERT_FALSE(f.terms[kN_deg_rt_h].undetermined);
  EXPECT_NEAR(f.terms[kN_deg_rt_h].value, 0.1, 0.002);
}

TEST(MemsNoise, UnfilteredWhiteNoiseLosesNoTau) {
  NoiseTerms t;
  t[kN_deg_rt_h] = 0.6;
  RandomDrift d(t, 100, 1, 1, 5);
  MemsLog log;
  log.tau0_s = 0.01;
  for (int i = 0; i < 400000; ++i) log.rate_deg_h.push_back(d.Next_deg_h());
  std::vector<AdevPoint> adev;
  const NoiseFitResult f = Analyse(log, &adev);
  EXPECT_EQ(f.fitted_tau_range_s[0], 0.01);
  EXPECT_TRUE(f.excluded_why.empty()) << f.excluded_why;
}

// The terms do not depend on the tau set: octave and decade taus find the
// same terms, with values within their sigmas (the octaves of `all` are the
// octave set: denser taus are thinned to it, DenseTausClaimNoMoreThanOctaves).
TEST(MemsNoise, OctaveAndDecadeTausFindTheSameTerms) {
  for (const int64_t n : {int64_t{400000}, int64_t{1000000}}) {
    for (uint64_t seed : {21u, 22u, 23u}) {
      const MemsLog log = MakeMemsLog(n, 8, seed);
      Samples phase(log.rate_deg_h.begin(), log.rate_deg_h.end());
      RateToPhaseInPlace(&phase, log.tau0_s);
      std::array<NoiseFitResult, 2> f;
      for (int set = 0; set < 2; ++set) {
        const auto ms = AveragingFactors(set == 0 ? TauSpacing::kOctave : TauSpacing::kDecade, n, log.tau0_s, {}, 0, nullptr);
        const auto adev = AllanDeviation(phase, log.tau0_s, ms, 2);
        f[set] = FitNoiseTerms(adev, 1.0);
        // Past the filter the noise is white and flicker rate: a phase type
        // there (a lag-1 miss that the longer taus would inherit, with ten
        // times the edf) is caught by the curve's slope.
        for (const AdevPoint& p : adev) {
          if (p.tau_s < 1) continue;
          EXPECT_LE(p.alpha, 0) << "tau " << p.tau_s << " n " << n << " seed " << seed;
        }
      }
      for (int k = 0; k < kNoiseSize; ++k) {
        const Estimate &a = f[0].terms[k], &b = f[1].terms[k];
        EXPECT_EQ(a.undetermined, b.undetermined) << kNoise[k].key << " n " << n << " seed " << seed;
        if (a.undetermined || b.undetermined) continue;
        EXPECT_NEAR(a.value, b.value, std::max(*a.sigma, *b.sigma)) << kNoise[k].key << " n " << n << " seed " << seed;
      }
    }
  }
}

// Everything a MEMS static log holds at once, made apart from calib/noise:
// white noise, flicker, a rate random walk, a Gauss-Markov bump near 200 s,
// a first-order low-pass (T_c 30 ms), a 0.01 deg/s output step and 30 spikes
// of 30 deg/s. The spikes are found and clipped; the terms come back.
TEST(MemsNoise, AFullMemsLogGivesBackItsTerms) {
  const double fs = 100, N = 2.4, B = 30, K = 60, sigma_M = 50, tc_M = 100;
  const int64_t n = 2000000;
  std::mt19937_64 rng(404);
  std::normal_distribution<double> g;
  const std::vector<double> flicker = testing::FlickerNoise_deg_h(B, n, fs, 405);
  const double phi = std::exp(-1 / (fs * tc_M)), alpha = std::exp(-1 / (fs * 0.03)), step = 36.0;
  double gm = sigma_M * g(rng), walk = 0, filtered = 0;
  std::vector<double> rate(n);
  for (int64_t i = 0; i < n; ++i) {
    const double x = 5.0 + 60 * N * std::sqrt(fs) * g(rng) + flicker[i] + gm + walk;
    gm = phi * gm + sigma_M * std::sqrt(1 - phi * phi) * g(rng);
    walk += K / 60 * std::sqrt(1 / fs) * g(rng);
    filtered = i == 0 ? x : alpha * filtered + (1 - alpha) * x;
    rate[i] = step * std::round(filtered / step);
  }
  std::uniform_int_distribution<int64_t> where(1000, n - 1);
  for (int k = 0; k < 30; ++k) rate[where(rng)] += (k % 2 ? 1 : -1) * 30 * 3600.0;
  AllanAnalysisOptions o;
  o.clip_outliers_k = 10;
  const AllanAnalysis a = AnalyseAllan(Samples(rate.begin(), rate.end()), 1 / fs, o);
  EXPECT_GE(a.outliers.count, 30);
  EXPECT_LE(a.outliers.count, 40);
  EXPECT_EQ(a.outliers.clipped, a.outliers.count);
  const std::vector<AdevPoint>& adev = a.adev;
  const NoiseFitResult& f = a.fit;
  // White noise comes back within 3 sigma, through the filter's mark
  // (T_f = 1.5 T_c = 0.045 s).
  ASSERT_FALSE(f.terms[kN_deg_rt_h].undetermined);
  EXPECT_NEAR(f.terms[kN_deg_rt_h].value, N, 3 * *f.terms[kN_deg_rt_h].sigma);
  ASSERT_TRUE(f.filter_T_s);
  EXPECT_NEAR(*f.filter_T_s, 0.045, 3 * *f.filter_T_sigma);
  // The floor and the bump are explained (by flicker, or by a Markov term
  // that takes the floor with the bump: this realization of 2e4 s cannot
  // tell them apart at 2 sigma), the rise by the random walk; no term is
  // invented for the short taus, nor a ramp.
  EXPECT_TRUE(!f.terms[kB_deg_h].undetermined || !f.terms[kMarkovSigma_deg_h].undetermined);
  EXPECT_FALSE(f.terms[kK_deg_h_rt_h].undetermined);
  EXPECT_TRUE(f.terms[kQ_arcsec].undetermined);
  EXPECT_TRUE(f.terms[kR_deg_h2].undetermined);
  // And the model meets the curve at every fitted tau but one, which the
  // check names (the Markov term standing in for flicker leaves 2% at 5 s,
  // where the edf is 6000).
  const NoiseModelCheck check = CheckNoiseModel(adev, 1.0, f);
  EXPECT_LE(check.missed, 1) << check.MissedText();
}

// A MEMS log whose samples come in held pairs (a 50 Hz sensor read at 100
// Hz, each reading twice): the first octaves bend as no sum of noise terms
// can (rising, then falling), and a fit that took them would read them as
// quantization. The taus up to the bend's corner are left out and named,
// and the terms of the rest are the truth's: white noise and flicker.
TEST(MemsNoise, HeldSamplesAreLeftOutAndTheTermsFitTheRest) {
  const int64_t n = 1000000;
  const double fs = 100, N = 2.4, B = 30;
  NoiseTerms white;
  white[kN_deg_rt_h] = N;
  RandomDrift drift(white, fs / 2, 1, 1, 31);
  const std::vector<double> flicker = testing::FlickerNoise_deg_h(B, n, fs, 32);
  std::vector<double> rate(n);
  double held = 0;
  for (int64_t i = 0; i < n; ++i) {
    if (i % 2 == 0) held = drift.Next_deg_h();
    rate[i] = 5.0 + held + flicker[static_cast<size_t>(i)];
  }
  const AllanAnalysis a = AnalyseAllan(Samples(rate.begin(), rate.end()), 1 / fs, AllanAnalysisOptions{});
  const NoiseFitResult& f = a.fit;
  EXPECT_GE(f.fitted_tau_range_s[0], 0.04) << f.excluded_why;
  EXPECT_NE(f.excluded_why.find("bends"), std::string::npos) << f.excluded_why;
  ExpectOnlyNAndB(f);
  EXPECT_LE(a.check.missed, 2) << a.check.MissedText();
  // Without the bend's rule (the points from 0.02 s fitted), the fit misses
  // the bend's taus and the octaves after them (on the real log of this
  // shape 18 of 19; here 7, the model error of that misfit letting the
  // flicker floor be found).
  NoiseFitOptions from_002;
  from_002.tau_min_s = 0.02;
  const NoiseFitResult g = FitNoiseTerms(a.adev, 1.0, from_002);
  const NoiseModelCheck gc = CheckNoiseModel(a.adev, 1.0, g);
  EXPECT_GE(gc.missed, 5) << gc.MissedText() << " | " << g.alternative;
}

// A real MEMS log's Allan curve (1e6 samples at 100 Hz, octaves from 10
// ms): white noise of N below `from_s`, then the given deviations (deg/h),
// each with the edf and the chi-square 68% bounds gyrocal allan gives it.
std::vector<AdevPoint> RealMemsCurve(double n_deg_rt_h, double b_deg_h, double from_s, const std::vector<double>& tail) {
  NoiseTerms t;
  t[kN_deg_rt_h] = n_deg_rt_h;
  t[kB_deg_h] = b_deg_h;
  std::vector<AdevPoint> adev;
  const int64_t n = 1000000;
  const int first_tail = static_cast<int>(std::lround(std::log2(from_s / 0.01)));
  for (int k = 0; k < first_tail + static_cast<int>(tail.size()); ++k) {
    AdevPoint p;
    p.m = int64_t{1} << k;
    p.tau_s = 0.01 * static_cast<double>(p.m);
    p.adev = k >= first_tail ? tail[k - first_tail] : std::sqrt(NoiseAvar_deg_h2(t, p.tau_s));
    p.alpha = p.adev * p.adev > 2 * TermAvar_deg_h2(t, kN_deg_rt_h, p.tau_s) ? -1 : 0;
    p.edf = std::max(1.0, GreenhallEdf(p.alpha, p.m, n + 1));
    const boost::math::chi_squared chi(p.edf);
    const double ci = 0.6826894921370859;
    p.adev_lo = p.adev * std::sqrt(p.edf / boost::math::quantile(chi, 1 - 0.5 * (1 - ci)));
    p.adev_hi = p.adev * std::sqrt(p.edf / boost::math::quantile(chi, 0.5 * (1 - ci)));
    adev.push_back(p);
  }
  return adev;
}

std::string Terms(const NoiseFitResult& f) {
  std::string out;
  for (int k = 0; k < kNoiseSize; ++k)
    if (!f.terms[k].undetermined) out += std::string(out.empty() ? "" : " ") + kNoise[k].key;
  return out;
}

// Shape (b) of a real log: white noise to 80 s, a floor of 30 deg/h, then
// 43, 49 and 74 at 655, 1311 and 2621 s, where the edf is 16, 7 and 3. N + B
// misses the last of them by 0.36x, the one before by 0.54x; a rate random
// walk lowers chi2 by 6.3, just under the 1% point of chi2(1). The model
// that meets the curve is kept, and the note says which was passed over.
TEST(MemsNoise, ARiseAtTheLastOctavesIsARateRandomWalk) {
  const std::vector<AdevPoint> adev = RealMemsCurve(4.47, 40, 163.84, {30, 30, 43, 49, 74});
  const NoiseFitResult f = FitNoiseTerms(adev, 1.0);
  EXPECT_EQ(Terms(f), "N_deg_rt_h B_deg_h K_deg_h_rt_h");
  const NoiseModelCheck check = CheckNoiseModel(adev, 1.0, f);
  EXPECT_LE(check.missed, 1) << check.MissedText();
  for (size_t i = adev.size() - 3; i < adev.size(); ++i) {
    const TauCheck& t = check.taus[i];
    EXPECT_FALSE(t.missed) << t.tau_s << " s: model/data " << t.Ratio();
  }
  EXPECT_NE(f.alternative.find("N + B + K chosen over N + B"), std::string::npos) << f.alternative;
}

// Shape (c): a flat floor of 31-39 deg/h from 40 s to 2621 s, wandering as
// a real floor does. A Gauss-Markov bump could follow the wander and fall
// away from the last point; B meets every point with one parameter fewer.
TEST(MemsNoise, AFlatFloorIsBiasInstabilityNotAGaussMarkovBump) {
  const std::vector<AdevPoint> adev = RealMemsCurve(2.4, 45, 40.96, {38, 36, 37, 39, 38, 34, 31});
  const NoiseFitResult f = FitNoiseTerms(adev, 1.0);
  EXPECT_EQ(Terms(f), "N_deg_rt_h B_deg_h") << f.alternative;
  const NoiseModelCheck check = CheckNoiseModel(adev, 1.0, f);
  EXPECT_EQ(check.missed, 0) << check.MissedText();
  EXPECT_GT(std::sqrt(ModelAvar_deg_h2(f, adev.back().tau_s)) / adev.back().adev, 0.75);
}

// White noise to 20 s, then a floor of 34-42 deg/h from 40 s. Under the
// overdispersion of that misfit, N + K scores best but misses 7 of the 19
// taus (3.6x at the last); N + Gauss-Markov fits better and misses 2, and is
// kept, the note naming the model passed over.
TEST(MemsNoise, TheModelThatMeetsTheCurveIsKeptOverTheBestScore) {
  const std::vector<AdevPoint> adev = RealMemsCurve(2.4, 0, 40.96, {34, 35, 37, 40, 38, 35, 42});
  const NoiseFitResult f = FitNoiseTerms(adev, 1.0);
  EXPECT_EQ(Terms(f), "N_deg_rt_h markov_sigma_deg_h markov_tau_s") << f.alternative;
  const NoiseModelCheck check = CheckNoiseModel(adev, 1.0, f);
  EXPECT_LE(check.missed, 2) << check.MissedText();
  EXPECT_NE(f.alternative.find("chosen over N + K"), std::string::npos) << f.alternative;
}


// A real ADIS16405 X axis as its Allan table (1e6 samples at 100 Hz, fully
// overlapping, octaves from first_tau_s, deg/h), each point with the
// Greenhall-Riley edf of the noise type its own slope shows (the slope's
// type, as AllanDeviation takes where identification fails: white rate,
// flicker or a walk) and the chi-square 68% bounds gyrocal allan gives it.
std::vector<AdevPoint> AdisTable(double first_tau_s, const std::vector<double>& adev_deg_h) {
  const int64_t n = 1000000;
  std::vector<AdevPoint> adev;
  for (size_t k = 0; k < adev_deg_h.size(); ++k) {
    AdevPoint p;
    p.m = std::llround(first_tau_s / 0.01) << k;
    p.tau_s = 0.01 * static_cast<double>(p.m);
    p.adev = adev_deg_h[k];
    p.clusters = n + 1 - 2 * p.m;
    adev.push_back(p);
  }
  for (size_t k = 0; k < adev.size(); ++k) {
    const size_t a = k > 0 ? k - 1 : 0, b = std::min(k + 1, adev.size() - 1);
    const double mu = 2 * std::log(adev[b].adev / adev[a].adev) / std::log(adev[b].tau_s / adev[a].tau_s);
    AdevPoint& p = adev[k];
    p.alpha = std::clamp(static_cast<int>(std::lround(-mu - 1.0)), -2, 0);
    p.edf = std::max(1.0, GreenhallEdf(p.alpha, p.m, n + 1));
    const boost::math::chi_squared chi(p.edf);
    const double ci = 0.6826894921370859;
    p.adev_lo = p.adev * std::sqrt(p.edf / boost::math::quantile(chi, 1 - 0.5 * (1 - ci)));
    p.adev_hi = p.adev * std::sqrt(p.edf / boost::math::quantile(chi, 0.5 * (1 - ci)));
  }
  return adev;
}

// A rising tail (ADIS16405, from 0.08 s): white noise, a floor near 30 deg/h
// from 40 to 160 s, then 47.9, 66.5 and 74.9 at 655, 1311 and 2621 s (the
// Annex C +1/2 line gives K 192 deg/h/sqrt(h) over 328 to 1311 s). The
// shortest taus wander 1-4% about the white line where their edf is 1e4 to
// 2e5: scaled into every tau, that misfit (chi2/dof 20) drowned K and left
// Q + N + B at 0.34x the data at 2621 s. Under the misfit as a model error
// of each tau, K is found, near the read-out, and the model meets the tail.
TEST(MemsNoise, ARealRisingTailIsARateRandomWalk) {
  const std::vector<AdevPoint> adev = AdisTable(0.08, {531.5, 347.3, 246.1, 172.1, 124.4, 87.95, 62.5, 46.01, 35.7,
                                                       30.45, 29.13, 31.37, 33.31, 47.86, 66.49, 74.93});
  const NoiseFitResult f = FitNoiseTerms(adev, 1.0);
  EXPECT_EQ(Terms(f), "Q_arcsec N_deg_rt_h B_deg_h K_deg_h_rt_h") << f.alternative;
  const Estimate& K = f.terms[kK_deg_h_rt_h];
  ASSERT_TRUE(f.K_slope_deg_h_rt_h);
  EXPECT_NEAR(*f.K_slope_deg_h_rt_h, 192.0, 0.5);
  ASSERT_TRUE(K.sigma);
  EXPECT_LT(std::abs(K.value - *f.K_slope_deg_h_rt_h), 2 * *K.sigma) << K.value << " +- " << *K.sigma;
  EXPECT_NEAR(K.value, 188, 5);
  const NoiseModelCheck check = CheckNoiseModel(adev, 1.0, f);
  for (const TauCheck& t : check.taus) {
    if (t.tau_s < 10) continue;  // the shortest taus' wander is named, not a term
    EXPECT_FALSE(t.missed) << t.tau_s << " s: model/data " << t.Ratio();
    EXPECT_GT(t.Ratio(), 0.75) << t.tau_s;
    EXPECT_LT(t.Ratio(), 1.35) << t.tau_s;
  }
  EXPECT_LT(*check.chi2_per_dof, 1.5);
  EXPECT_NE(f.alternative.find("model error"), std::string::npos) << f.alternative;
}

// A flat floor (ADIS16405, from 0.04 s): 31.7 to 42 deg/h from 40 s to
// 2621 s, B near 48 deg/h by the Annex C minimum. The excess over the white
// line rises from 15 deg/h at 5 s to the floor at 160 s, which a flat B
// cannot follow where the edf is thousands; N + Gauss-Markov (T_c 184 s)
// follows it (chi2 11.9) and falls to 0.53x the data at 2621 s, where the
// edf is 3. B rolled off above f0 (calib/noise.h FlickerRolloffShareT)
// rises as the Markov term does and stays: chi2 7.2, the choice, 0.89x at
// the last tau.
TEST(MemsNoise, ARealFlatFloorIsBiasInstability) {
  const std::vector<AdevPoint> adev = AdisTable(0.04, {690.2, 500.6, 357.9, 254.8, 181.4, 129.3, 91.5, 65.86, 48.33,
                                                       37.22, 31.65, 31.86, 35.01, 34.28, 32.6, 36.2, 42.12});
  const NoiseFitResult f = FitNoiseTerms(adev, 1.0);
  EXPECT_FALSE(f.terms[kB_deg_h].undetermined) << Terms(f) << " | " << f.alternative;
  EXPECT_TRUE(f.terms[kMarkovSigma_deg_h].undetermined) << Terms(f);
  const NoiseModelCheck check = CheckNoiseModel(adev, 1.0, f);
  EXPECT_GT(check.taus.back().Ratio(), 0.75);
  // B is the rolled-off floor's level (56.8 +- 7.7 deg/h, f0 0.0044 Hz):
  // the Annex C read-out, minimum / 0.664 = 47.7, lies within 2 sigma of it
  // (the floor still rises slowly past its minimum, which the read-out
  // takes for the level). Nothing is missed, and from 20 s every tau lies
  // inside its 68% bounds (10.24 s just outside, model/data 0.978).
  EXPECT_NEAR(f.terms[kB_deg_h].value, f.B_floor_deg_h, 2 * *f.terms[kB_deg_h].sigma);
  EXPECT_NEAR(f.B_floor_deg_h, 47.7, 0.1);
  EXPECT_TRUE(f.B_cutoff_f0_Hz);
  EXPECT_EQ(check.missed, 0) << check.MissedText();
  for (const TauCheck& t : check.taus)
    if (t.tau_s >= 20) EXPECT_TRUE(t.inside) << t.tau_s << " s: model/data " << t.Ratio();
}

// A simulated floor that rises as the ADIS one does: white noise N 2.4
// deg/sqrt(h) and flicker B 48 deg/h drawn as first-order Markov processes
// one per decade of time constant (calib/noise.h RandomDrift), matched to
// the floor over 100 to 1000 s, so that the fastest has T_c near 5 s and the
// spectrum rolls off above about 0.03 Hz: 1e6 samples at 100 Hz. Its floor
// rises from under the white line to 0.664 B by about 100 s and stays; a
// Gauss-Markov term would fall past its peak. B is found (within 3 sigma of
// the floor's level) and no Markov term. (On this realization the rise lies
// under the white line, and the flat B is kept: the roll-off does not pass
// the term test.)
TEST(MemsNoise, ASimulatedRolledOffFlickerIsBiasInstability) {
  const double fs = 100;
  NoiseTerms t;
  t[kN_deg_rt_h] = 2.4;
  t[kB_deg_h] = 48;
  RandomDrift drift(t, fs, 100.0, 1000.0, 21);
  std::vector<double> y(1000000);
  for (double& v : y) v = drift.Next_deg_h();
  AllanAnalysisOptions o;
  const AllanAnalysis a = AnalyseAllan(Samples(y.begin(), y.end()), 1 / fs, o);
  const NoiseFitResult& f = a.fit;
  ASSERT_FALSE(f.terms[kB_deg_h].undetermined) << Terms(f) << " | " << f.alternative;
  EXPECT_TRUE(f.terms[kMarkovSigma_deg_h].undetermined) << Terms(f) << " | " << f.alternative;
  EXPECT_NEAR(f.terms[kB_deg_h].value, 48, 3 * *f.terms[kB_deg_h].sigma);
  EXPECT_NEAR(f.terms[kN_deg_rt_h].value, 2.4, 3 * *f.terms[kN_deg_rt_h].sigma);
  const NoiseModelCheck check = CheckNoiseModel(a.adev, 1.0, f);
  EXPECT_LE(check.missed, 1) << check.MissedText();
}

}  // namespace
}  // namespace gyrocal

