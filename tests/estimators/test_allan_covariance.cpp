// The correlation of overlapping Allan variances at octave taus, against
// the scatter of the estimates over many simulated records of each noise
// type (white phase, white rate, flicker from the FFT generator, random
// walk) and of a mix.
#include "estimators/allan_covariance.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

#include "estimators/allan.h"
#include "independent_noise.h"

namespace gyrocal {
namespace {

constexpr int64_t kSamples = 8192;
const std::vector<int64_t> kMs{2, 4, 8, 16, 32};

// Correlation matrix of the Allan variance estimates over `records` series.
Eigen::MatrixXd ScatterCorrelation(const std::vector<int64_t>& ms, const std::function<std::vector<double>(int)>& series,
                                   int records) {
  const int n = static_cast<int>(ms.size());
  Eigen::MatrixXd x(records, n);
  for (int r = 0; r < records; ++r) {
    const std::vector<double> y = series(r);
    for (int i = 0; i < n; ++i) x(r, i) = OverlappingAvar(y, 1.0, ms[i]).avar;
  }
  const Eigen::MatrixXd c = x.rowwise() - x.colwise().mean();
  const Eigen::MatrixXd cov = c.transpose() * c / (records - 1);
  const Eigen::VectorXd sd = cov.diagonal().cwiseSqrt();
  return cov.cwiseQuotient(sd * sd.transpose());
}

std::vector<double> Gaussian(int seed, int64_t n) {
  std::mt19937_64 rng(1000 + seed);
  std::normal_distribution<double> g;
  std::vector<double> y(n);
  for (double& v : y) v = g(rng);
  return y;
}

// Every correlation within 4 of its sampling standard deviations
// ((1 - rho^2) / sqrt(records)) and 0.03.
void ExpectClose(const std::vector<int64_t>& ms, const Eigen::MatrixXd& expected, const Eigen::MatrixXd& scatter, int records, const char* what) {
  for (int i = 0; i < expected.rows(); ++i)
    for (int j = i + 1; j < expected.cols(); ++j) {
      const double tol = std::max(0.03, 4 * (1 - expected(i, j) * expected(i, j)) / std::sqrt(records));
      EXPECT_NEAR(expected(i, j), scatter(i, j), tol) << what << ": m " << ms[i] << " and " << ms[j];
    }
}

constexpr int kRecords = 1500;

TEST(AllanCovariance, WhiteRate) {
  NoiseTerms model;
  model[kN_deg_rt_h] = 1;
  const Eigen::MatrixXd rho = AvarCorrelation(kMs, 1.0, model);
  // Adjacent octaves of white noise share about half their information.
  EXPECT_GT(rho(1, 2), 0.4);
  EXPECT_LT(rho(1, 2), 0.8);
  ExpectClose(kMs, rho, ScatterCorrelation(kMs, [](int s) { return Gaussian(s, kSamples); }, kRecords), kRecords, "white rate");
}

TEST(AllanCovariance, WhitePhase) {
  NoiseTerms model;
  model[kQ_arcsec] = 1;
  const auto series = [](int s) {
    const std::vector<double> x = Gaussian(s, kSamples + 1);
    std::vector<double> y(kSamples);
    for (int64_t i = 0; i < kSamples; ++i) y[i] = x[i + 1] - x[i];
    return y;
  };
  ExpectClose(kMs, AvarCorrelation(kMs, 1.0, model), ScatterCorrelation(kMs, series, kRecords), kRecords, "white phase");
}

TEST(AllanCovariance, Flicker) {
  NoiseTerms model;
  model[kB_deg_h] = 1;
  const auto series = [](int s) { return testing::FlickerNoise_deg_h(1.0, kSamples, 1.0, 7000 + s); };
  ExpectClose(kMs, AvarCorrelation(kMs, 1.0, model), ScatterCorrelation(kMs, series, kRecords), kRecords, "flicker");
}

TEST(AllanCovariance, RandomWalk) {
  NoiseTerms model;
  model[kK_deg_h_rt_h] = 1;
  const auto series = [](int s) {
    std::vector<double> y = Gaussian(s, kSamples);
    for (int64_t i = 1; i < kSamples; ++i) y[i] += y[i - 1];
    return y;
  };
  ExpectClose(kMs, AvarCorrelation(kMs, 1.0, model), ScatterCorrelation(kMs, series, kRecords), kRecords, "random walk");
}

// White rate and a Gauss-Markov process of T_c = 8 samples, of about equal
// Allan variance at m = 8.
TEST(AllanCovariance, WhiteAndGaussMarkov) {
  NoiseTerms model;
  model[kN_deg_rt_h] = 1.0 / 60.0;  // (60 N)^2 = 1 (deg/h)^2 s: unit white noise at 1 Hz
  model[kMarkovSigma_deg_h] = 0.6;
  model[kMarkovTau_s] = 8;
  const auto series = [](int s) {
    std::vector<double> y = Gaussian(s, kSamples), z = Gaussian(s + 50000, kSamples);
    const double phi = std::exp(-1.0 / 8), sd = 0.6 * std::sqrt(1 - phi * phi);
    double gm = 0.6 * z[0];
    for (int64_t i = 0; i < kSamples; ++i) {
      y[i] += gm;
      gm = phi * gm + sd * z[(i + 1) % kSamples];
    }
    return y;
  };
  ExpectClose(kMs, AvarCorrelation(kMs, 1.0, model), ScatterCorrelation(kMs, series, kRecords), kRecords, "white + GM");
}

// Far taus: the shorter factors summed lag by lag, the longer ones
// integrated. White phase stays correlated at any distance (every estimate
// is about the variance of the same phase samples); white rate does not.
TEST(AllanCovariance, FarTaus) {
  const std::vector<int64_t> ms{1, 8, 64, 256};
  const int records = 1000;
  NoiseTerms white, phase, walk;
  white[kN_deg_rt_h] = phase[kQ_arcsec] = walk[kK_deg_h_rt_h] = 1;
  const auto phase_series = [](int s) {
    const std::vector<double> x = Gaussian(s, kSamples + 1);
    std::vector<double> y(kSamples);
    for (int64_t i = 0; i < kSamples; ++i) y[i] = x[i + 1] - x[i];
    return y;
  };
  const auto walk_series = [](int s) {
    std::vector<double> y = Gaussian(s, kSamples);
    for (int64_t i = 1; i < kSamples; ++i) y[i] += y[i - 1];
    return y;
  };
  const Eigen::MatrixXd rho_white = AvarCorrelation(ms, 1.0, white), rho_phase = AvarCorrelation(ms, 1.0, phase);
  EXPECT_LT(rho_white(0, 3), 0.05);
  EXPECT_GT(rho_phase(0, 3), 0.3);
  ExpectClose(ms, rho_white, ScatterCorrelation(ms, [](int s) { return Gaussian(s, kSamples); }, records), records, "white");
  ExpectClose(ms, rho_phase, ScatterCorrelation(ms, phase_series, records), records, "white phase");
  ExpectClose(ms, AvarCorrelation(ms, 1.0, walk), ScatterCorrelation(ms, walk_series, records), records, "walk");
}

}  // namespace
}  // namespace gyrocal
