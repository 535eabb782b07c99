// Random source and simulated noise against closed forms (IEEE 952 Annex C,
// with the exact discrete expressions where they differ).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "calib/noise.h"
#include "calib/rng.h"
#include "calib/units.h"
#include "estimators/allan.h"

namespace gyrocal {
namespace {

TEST(Rng, Xoshiro256StarStarReferenceOutputs) {
  // First outputs of xoshiro256** from the state {1, 2, 3, 4} (the reference
  // C implementation of Blackman and Vigna).
  Rng r = Rng::FromState({1, 2, 3, 4});
  const uint64_t expected[] = {11520ULL, 0ULL, 1509978240ULL, 1215971899390074240ULL, 1216172134540287360ULL,
                               607988272756665600ULL};
  for (uint64_t e : expected) EXPECT_EQ(r.NextU64(), e);
}

TEST(Rng, SameSeedSameStreamDifferentSeedDifferentStream) {
  Rng a(7), b(7), c(8);
  for (int i = 0; i < 1000; ++i) {
    const double x = a.Normal();
    EXPECT_EQ(x, b.Normal());
    if (i == 0) {
      EXPECT_NE(x, c.Normal());
    }
  }
}

TEST(Rng, ZigguratNormalMoments) {
  Rng r(12345);
  const int n = 4000000;
  double s1 = 0, s2 = 0, s4 = 0;
  int beyond_2 = 0, beyond_tail = 0;
  for (int i = 0; i < n; ++i) {
    const double x = r.Normal();
    s1 += x;
    s2 += x * x;
    s4 += x * x * x * x;
    beyond_2 += std::abs(x) > 2.0;
    beyond_tail += std::abs(x) > 3.442619855899;
  }
  const double mean = s1 / n, var = s2 / n;
  EXPECT_NEAR(mean, 0.0, 5.0 / std::sqrt(n));
  EXPECT_NEAR(var, 1.0, 5.0 * std::sqrt(2.0 / n));
  EXPECT_NEAR(s4 / n, 3.0, 5.0 * std::sqrt(96.0 / n));
  // P(|x| > 2) = 0.0455003, P(|x| > R) = 5.76109e-4 (the ziggurat's tail).
  EXPECT_NEAR(beyond_2 / double(n), 0.04550026, 5.0 * std::sqrt(0.0455 / n));
  EXPECT_NEAR(beyond_tail / double(n), 5.761085e-4, 5.0 * std::sqrt(5.76e-4 / n));
}

std::vector<double> SimulateDrift(const NoiseTerms& t, double fs, int64_t n, uint64_t seed, double b_lo = 1,
                        double b_hi = 1e4) {
  RandomDrift d(t, fs, b_lo, b_hi, seed);
  std::vector<double> y(n);
  for (auto& v : y) v = d.Next_deg_h();
  return y;
}

double Adev(const std::vector<double>& y, double fs, int64_t m) {
  return std::sqrt(OverlappingAvar(y, 1.0 / fs, m).avar);
}

TEST(Noise, WhiteSampleSigma) {
  NoiseTerms t;
  t[kN_deg_rt_h] = 0.6;
  const double fs = 100;
  const auto y = SimulateDrift(t, fs, 1000000, 1);
  double s2 = 0;
  for (double v : y) s2 += v * v;
  const double sigma = std::sqrt(s2 / y.size());
  // N / 60 * sqrt(fs) deg/s = 0.1 deg/s = 360 deg/h.
  EXPECT_NEAR(sigma, 360.0, 360.0 * 4 * std::sqrt(0.5 / y.size()));
}

TEST(Noise, WhiteAllanVarianceIsNSquaredOverTau) {
  NoiseTerms t;
  t[kN_deg_rt_h] = 0.2;
  const double fs = 100;
  const auto y = SimulateDrift(t, fs, 2000000, 2);
  for (int64_t m : {1, 10, 100, 1000}) {
    const double tau = m / fs;
    const double expected = 3600.0 * 0.2 * 0.2 / tau;  // N^2/tau with tau in hours, in (deg/h)^2
    const double edf = 1.5 * y.size() / m;             // overlapping estimator, white noise
    EXPECT_NEAR(OverlappingAvar(y, 1 / fs, m).avar / expected, 1.0, 4 * std::sqrt(2 / edf)) << "m=" << m;
  }
}

TEST(Noise, RateRandomWalkExactDiscreteAllan) {
  // Sampled random walk with step s: avar(m) = s^2 (2 m^2 + 1) / (6 m); at
  // m = 1 that is s^2/2, 1.5x the continuous K^2 tau / 3.
  NoiseTerms t;
  t[kK_deg_h_rt_h] = 3.0;
  const double fs = 10;
  const double s = 3.0 / 60.0 * std::sqrt(1 / fs);
  const auto y = SimulateDrift(t, fs, 2000000, 3);
  for (int64_t m : {1, 4, 32}) {
    const double expected = s * s * (2.0 * m * m + 1) / (6.0 * m);
    EXPECT_NEAR(OverlappingAvar(y, 1 / fs, m).avar / expected, 1.0, 0.06) << "m=" << m;
  }
  EXPECT_NEAR(s * s / 2 / (s * s * 1 / 3.0), 1.5, 1e-15);  // the discrete/continuous ratio at m = 1
  // Far from m = 1 the continuous form K^2 tau / 3 holds (K in deg/h/sqrt(s) = K/60).
  const double tau = 3000 / fs;
  EXPECT_NEAR(OverlappingAvar(y, 1 / fs, 3000).avar / (std::pow(3.0 / 60.0, 2) * tau / 3), 1.0, 0.35);
}

TEST(Noise, RateRampAllanIsExact) {
  NoiseTerms t;
  t[kR_deg_h2] = 36.0;  // 0.01 deg/h per second
  const double fs = 10;
  const auto y = SimulateDrift(t, fs, 100000, 4);
  for (int64_t m : {1, 100, 10000}) {
    const double tau = m / fs;
    const double expected = 0.01 * 0.01 * tau * tau / 2;  // R^2 tau^2 / 2
    EXPECT_NEAR(OverlappingAvar(y, 1 / fs, m).avar / expected, 1.0, 1e-9) << "m=" << m;
  }
}

// Exact Allan variance of a sampled AR(1) process x_k = phi x_{k-1} + ...,
// stationary variance sigma^2, from its autocovariance sigma^2 phi^|k|.
double DiscreteMarkovAvar(double sigma, double phi, int64_t m) {
  double var_sum = m, cross = 0;  // in units of sigma^2
  for (int64_t k = 1; k < m; ++k) var_sum += 2.0 * (m - k) * std::pow(phi, k);
  // Cov(S1, S2) = sum_{i,j<m} phi^(m + j - i) = sum_{d=1}^{2m-1} (m - |d - m|) phi^d
  for (int64_t d = 1; d <= 2 * m - 1; ++d) cross += (m - std::abs(d - m)) * std::pow(phi, d);
  return sigma * sigma * (var_sum - cross) / (double(m) * m);
}

TEST(Noise, MarkovAllanMatchesExactDiscreteForm) {
  NoiseTerms t;
  t[kMarkovSigma_deg_h] = 2.0;
  t[kMarkovTau_s] = 10.0;
  const double fs = 10;
  const double phi = std::exp(-1 / (fs * 10.0));
  const auto y = SimulateDrift(t, fs, 4000000, 5);
  for (int64_t m : {1, 10, 100, 190, 1000}) {
    const double expected = DiscreteMarkovAvar(2.0, phi, m);
    EXPECT_NEAR(OverlappingAvar(y, 1 / fs, m).avar / expected, 1.0, 0.08) << "m=" << m;
  }
  // The continuous form agrees with the discrete one once tau >> dt.
  EXPECT_NEAR(MarkovAvar(2.0, 10.0, 19.0) / DiscreteMarkovAvar(2.0, phi, 190), 1.0, 0.01);
  // Peak of the Markov Allan deviation: 0.6174 sigma at tau = 1.8967 T_c.
  EXPECT_NEAR(std::sqrt(MarkovAvar(2.0, 10.0, 18.967)) / 2.0, 0.61736, 1e-4);
}

// The Allan variance from its definition, (4 D(tau) - D(2 tau)) / (2 tau^2)
// with the structure function D(s) = 2 int_0^s (s - u) R(u) du of the
// autocorrelation R(u) = sigma^2 e^(-u/T_c): one integral of a piecewise
// linear kernel (2 tau - 3u below tau, u - 2 tau above) against R. The
// kernel's integral is zero, so R's constant part drops out and
// sigma^2 expm1(-u/T_c) is integrated instead: no cancellation at any tau,
// an independent check of the closed form and its series.
double MarkovAvarByQuadrature(double sigma, double tau_c_s, double tau_s) {
  // Composite Simpson, 4000 panels per T_c a piece: the integrand is smooth in each.
  const auto piece = [&](double a, double b, auto kernel) {
    const int n = 4000 * static_cast<int>(std::ceil(std::max(1.0, tau_s / tau_c_s)));
    const double h = (b - a) / n;
    double sum = 0;
    for (int i = 0; i <= n; ++i) {
      const double u = a + i * h, w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
      sum += w * kernel(u) * std::expm1(-u / tau_c_s);
    }
    return sum * h / 3;
  };
  const double below = piece(0, tau_s, [&](double u) { return 2 * tau_s - 3 * u; });
  const double above = piece(tau_s, 2 * tau_s, [&](double u) { return u - 2 * tau_s; });
  return sigma * sigma * (below + above) / (tau_s * tau_s);
}

// The closed form cancels where tau is a small part of T_c (it kept ten
// digits at tau / T_c = 1e-3, thirteen at 2e-2): the series carries the
// bracket there, to the definition's value at every tau / T_c.
TEST(Noise, MarkovAvarKeepsItsDigitsAtEveryTauOverTc) {
  for (double r : {1e-5, 1e-4, 1e-3, 1.5e-3, 4e-3, 1e-2, 2e-2, 0.1, 0.3, 0.49, 0.51, 1.0, 1.9, 5.0, 20.0, 39.0, 41.0})
    EXPECT_NEAR(MarkovAvar(0.7, 100.0, r * 100.0) / MarkovAvarByQuadrature(0.7, 100.0, r * 100.0), 1.0, 1e-12)
        << "tau/T_c " << r;
  // The series' leading terms by hand: (2/r)(r^2/3 - r^3/4) sigma^2.
  EXPECT_NEAR(MarkovAvar(1.0, 1.0, 1e-3) / (2e-3 / 3 - 2e-6 / 4), 1.0, 1e-6);  // next: 7r^3/30
}

// The peak's place and height the noise fit starts its Markov candidates
// from (0.6174^2 = 0.3811 at tau = 1.89 T_c, IEEE 952 Annex C): the
// constants beside MarkovAvarT are its own maximum.
TEST(Noise, MarkovPeakConstantsAreTheFormulasMaximum) {
  double best_r = 0, best = 0;
  for (double r = 1.0; r < 3.0; r += 1e-4)
    if (MarkovAvar(1.0, 1.0, r) > best) best = MarkovAvar(1.0, 1.0, r), best_r = r;
  EXPECT_NEAR(best_r, kMarkovAllanPeakTauOverTc, 0.005);
  EXPECT_NEAR(best, kMarkovAllanPeakShare, 0.002);
  EXPECT_NEAR(best, 0.6174 * 0.6174, 1e-3);
}

TEST(Noise, SlowMarkovTableIIsInterpolatedBetweenExactKnots) {
  // T_c = 1000 s at 10 Hz is stepped every 64 samples and interpolated; its
  // Allan variance must still be the continuous-time form, and its variance
  // sigma_M^2.
  NoiseTerms t;
  t[kMarkovSigma_deg_h] = 0.5;
  t[kMarkovTau_s] = 1000.0;
  const double fs = 10;
  const auto y = SimulateDrift(t, fs, 4000000, 11);
  for (int64_t m : {100, 1000, 4000}) {
    const double expected = MarkovAvar(0.5, 1000.0, m / fs);
    EXPECT_NEAR(OverlappingAvar(y, 1 / fs, m).avar / expected, 1.0, 0.12) << "m=" << m;
  }
  double s2 = 0;
  for (double v : y) s2 += v * v;
  EXPECT_NEAR(std::sqrt(s2 / y.size()), 0.5, 0.05);  // 400 correlation times
}

TEST(Noise, MarkovAutocorrelationAtLagTcIsOneOverE) {
  NoiseTerms t;
  t[kMarkovSigma_deg_h] = 1.0;
  t[kMarkovTau_s] = 10.0;
  const double fs = 10;
  const auto y = SimulateDrift(t, fs, 2000000, 6);
  const int64_t lag = 100;  // T_c / dt
  double c0 = 0, c1 = 0;
  for (size_t k = 0; k + lag < y.size(); ++k) {
    c0 += y[k] * y[k];
    c1 += y[k] * y[k + lag];
  }
  EXPECT_NEAR(c1 / c0, std::exp(-1.0), 0.03);
  EXPECT_NEAR(std::sqrt(c0 / (y.size() - lag)), 1.0, 0.03);  // stationary sigma_M
}

TEST(Noise, BiasInstabilityFloorIs0664B) {
  NoiseTerms t;
  t[kB_deg_h] = 0.05;
  const double fs = 10;
  RandomDrift d(t, fs, 1.0, 1e4, 7);
  // The approximation itself: within 3% of 0.664 B over its tau range.
  for (double tau = 1.0; tau <= 1e4; tau *= 1.3)
    EXPECT_NEAR(std::sqrt(d.BiasInstabilityAvar(tau)) / (0.664 * 0.05), 1.0, 0.03) << "tau=" << tau;
  // One Markov process per decade, one decade beyond each end.
  EXPECT_EQ(d.b_time_constants_s().size(), 7u);
  // And the simulated series shows it.
  const auto y = SimulateDrift(t, fs, 2000000, 8, 1.0, 1e4);
  for (int64_t m : {10, 100, 1000, 10000})
    EXPECT_NEAR(Adev(y, fs, m) / (0.664 * 0.05), 1.0, 0.1) << "tau=" << m / fs;
}

// Ci at each branch's edges and inside, against reference values (to 17
// digits, from an arbitrary-precision library): to 1e-12 up to z = 24, to
// 1e-10 on the asymptotic series beyond.
TEST(Noise, CosineIntegralMatchesReferenceValues) {
  const std::vector<std::pair<double, double>> ci = {
      {0.5, -0.1777840788066129},   {1.0, 0.33740392290096816},  {3.9, -0.12349934920781512},
      {4.1, -0.15616539182812106},  {10.0, -0.045456433004455371}, {23.9, -0.039912136833711573},
      {24.1, -0.036384226893902007}, {60.0, -0.0048132433774432156}};
  for (const auto& [z, expected] : ci) EXPECT_NEAR(CosineIntegralT(z), expected, z > 24 ? 1e-10 : 1e-12) << "z=" << z;
}

// The share of the floor of a cut-off flicker, h(x) / ln 2 (IEEE 952 Annex
// C), against the Allan transfer function integrated over its PSD: with
// S(f) = (B^2 / 2 pi) / f below f0 (two-sided) and 4 sin^4(pi f tau) /
// (pi f tau)^2, u = pi f tau gives (2 B^2 / pi) int_0^x sin^4 u / u^3 du.
// Simpson's rule, 1e-4 steps (its error below 1e-12), and the closed form
// must agree to 1e-6 of the floor at every x, on both sides of each branch.
double FlickerShareByQuadrature(double x) {
  const int n = 2 * static_cast<int>(std::ceil(x / 2e-4));
  const double h = x / n;
  auto f = [](double u) { return u > 0 ? std::pow(std::sin(u), 4) / (u * u * u) : 0.0; };
  double sum = f(0) + f(x);
  for (int i = 1; i < n; ++i) sum += (i % 2 ? 4 : 2) * f(i * h);
  return sum * h / 3 / std::log(2.0);
}
TEST(Noise, FlickerCutoffShareIsTheIntegralOfItsSpectrum) {
  for (double x : {0.01, 0.3, 0.99, 1.01, 2.0, 5.9, 6.1, 11.9, 12.1, 30.0, 100.0})
    EXPECT_NEAR(FlickerCutoffShareT(x), FlickerShareByQuadrature(x), 1e-6) << "x=" << x;
  // Hand checks: the short-tau law pi B^2 f0^2 tau^2 (share x^2 / (2 ln 2)),
  // and reference values of the closed form at x = 1 and 2 (to 17 digits).
  EXPECT_NEAR(FlickerCutoffShareT(1e-3) / (1e-6 / (2 * std::log(2.0))), 1.0, 1e-6);
  EXPECT_NEAR(FlickerCutoffShareT(1.0), 0.523087155683454926, 1e-13);
  EXPECT_NEAR(FlickerCutoffShareT(2.0), 0.9480637517551902, 1e-13);
  EXPECT_NEAR(FlickerCutoffShareT(100.0), 0.99997322880084016, 1e-12);
  EXPECT_EQ(FlickerCutoffShareT(0.0), 0.0);
  // Continuous where the branches meet (x = 1; 2x = 4 and 24).
  for (double x : {1.0, 2.0, 12.0})
    EXPECT_NEAR(FlickerCutoffShareT(x * (1 - 1e-12)), FlickerCutoffShareT(x * (1 + 1e-12)), 1e-10) << "x=" << x;
  // The derivative, which a fit of f0 needs: sin^4 x / x^3 / ln 2, by
  // central differences on either side of each branch's edge.
  for (double x : {0.5, 0.999, 1.001, 1.999, 2.001, 11.99, 12.01, 20.0}) {
    const double d = 1e-6, slope = (FlickerCutoffShareT(x + d) - FlickerCutoffShareT(x - d)) / (2 * d);
    EXPECT_NEAR(slope, std::pow(std::sin(x), 4) / std::pow(x, 3) / std::log(2.0), 1e-7) << "x=" << x;
  }
  // The physical cut-off: f0 in Hz, tau in s.
  EXPECT_DOUBLE_EQ(FlickerCutoffShare(0.01, 100.0), FlickerCutoffShareT(M_PI));
}

// The share of the floor of flicker rolling off above f0, against the Allan
// transfer function integrated over its PSD: with S(f) = (B^2 / 2 pi) (1/f)
// (2/pi) arctan(f0 / f) and u = pi f tau (R = 2 pi f0 tau), the share is
// (2/pi) int_0^inf arctan(R / 2u) sin^4 u / u^3 du / ln 2. Simpson's rule to
// u = 3000 (steps 1e-3), plus the tail's mean (3/8) R / (2u^4) beyond.
double RolloffShareByQuadrature(double R) {
  const double U = 3000.0, h = 1e-3;
  const int n = static_cast<int>(U / h);
  auto f = [R](double u) { return u > 0 ? std::atan(R / (2 * u)) * std::pow(std::sin(u), 4) / (u * u * u) : 0.0; };
  double sum = f(0) + f(U);
  for (int i = 1; i < n; ++i) sum += (i % 2 ? 4 : 2) * f(i * h);
  const double integral = sum * h / 3 + 0.375 * R / (6 * U * U * U);
  return 2 / M_PI * integral / std::log(2.0);
}
TEST(Noise, FlickerRolloffShareIsTheIntegralOfItsSpectrum) {
  for (double R : {0.01, 0.5, 3.0, 20.0, 39.0, 41.0})
    EXPECT_NEAR(FlickerRolloffShareT(R), RolloffShareByQuadrature(R), 1e-6) << "R=" << R;
  // Reference values of the Markov-sum integral (to 17 digits, arbitrary
  // precision), the short-tau law R / (3 ln 2) and the floor.
  EXPECT_NEAR(FlickerRolloffShareT(0.1), 0.046341102652649961, 1e-12);
  EXPECT_NEAR(FlickerRolloffShareT(1.0), 0.34455876437439869, 1e-12);
  EXPECT_NEAR(FlickerRolloffShareT(5.0), 0.75464063352492791, 1e-12);
  EXPECT_NEAR(FlickerRolloffShareT(1000.0), 0.9985583869803917, 1e-12);
  EXPECT_NEAR(FlickerRolloffShareT(1e-6) / (1e-6 / (3 * std::log(2.0))), 1.0, 1e-6);
  // Continuous where the branches meet, and its derivative G(R) / R / (2 ln 2).
  for (double R : {1.0, 40.0})
    EXPECT_NEAR(FlickerRolloffShareT(R * (1 - 1e-12)), FlickerRolloffShareT(R * (1 + 1e-12)), 1e-10) << "R=" << R;
  for (double R : {0.01, 0.7, 0.999, 1.001, 6.0, 39.9, 40.1}) {
    const double d = 1e-6 * R, slope = (FlickerRolloffShareT(R + d) - FlickerRolloffShareT(R - d)) / (2 * d);
    EXPECT_NEAR(slope, MarkovAvar(1.0, 1.0, R) / R / (2 * std::log(2.0)), 1e-6) << "R=" << R;
  }
  EXPECT_NEAR(FlickerRolloffShare(0.01, 100.0), FlickerRolloffShareT(2 * M_PI), 1e-15);
}

TEST(Noise, QuantizationAllanIs3QSquaredOverTauSquared) {
  // Angle quantized with step q: the quantization error is uniform with
  // variance q^2/12 = Q^2 and, when the angle moves by several steps with a
  // jitter of half a step per sample, independent from sample to sample, so
  // it adds avar = 3 Q^2 / tau^2 (Q in angle units) to the unquantized rate's.
  const double fs = 100, dt = 1 / fs;
  const double q_arcsec = 2.0;
  AngleQuantizer quant(q_arcsec);
  Rng rng(9);
  const size_t n = 1000000;
  std::vector<double> quantized(n), exact(n);
  for (size_t k = 0; k < n; ++k) {
    exact[k] = 1000.37 + 100.0 * rng.Normal();  // arcsec/s: 5 steps a sample, jitter 0.5 step
    quantized[k] = quant.Counts(exact[k] * dt / 3600.0) * q_arcsec / dt;
  }
  const double Q = q_arcsec / std::sqrt(12.0);
  for (int64_t m : {1, 2, 5, 10}) {
    const double tau = m * dt;
    const double added = OverlappingAvar(quantized, dt, m).avar - OverlappingAvar(exact, dt, m).avar;
    EXPECT_NEAR(added / (3 * Q * Q / (tau * tau)), 1.0, 0.05) << "m=" << m;
  }
}

TEST(Noise, QuantizerKeepsTheResidualAngle) {
  AngleQuantizer quant(1.0);  // 1 arcsec pulses
  double counts = 0;
  const double dtheta_deg = 0.37 / 3600.0;
  for (int i = 0; i < 10000; ++i) counts += quant.Counts(dtheta_deg);
  EXPECT_NEAR(counts, 3700.0, 1.0);
  EXPECT_EQ(counts, std::floor(counts));
}

}  // namespace

// The Allan forms of DESIGN §3 by hand, at tau = 2 s, for one of each term in
// file units; and each coefficient read back to its value.
TEST(NoiseAvar, EachTermByHandAndItsInverse) {
  NoiseTerms t;
  t[kQ_arcsec] = 2;        // 3 Q^2 / tau^2 = 12 / 4 = 3 (deg/h)^2 (1 arcsec/s = 1 deg/h)
  t[kN_deg_rt_h] = 0.5;    // (60 N)^2 / tau = 900 / 2 = 450
  t[kB_deg_h] = 3;         // (2 ln2 / pi) 9
  t[kK_deg_h_rt_h] = 60;   // (K/60)^2 tau / 3 = 2/3
  t[kR_deg_h2] = 3600;     // (R/3600)^2 tau^2 / 2 = 2
  const double tau = 2.0;
  EXPECT_DOUBLE_EQ(TermAvar_deg_h2(t, kQ_arcsec, tau), 3.0);
  EXPECT_DOUBLE_EQ(TermAvar_deg_h2(t, kN_deg_rt_h, tau), 450.0);
  EXPECT_DOUBLE_EQ(TermAvar_deg_h2(t, kB_deg_h, tau), 2.0 * std::log(2.0) / M_PI * 9.0);
  EXPECT_DOUBLE_EQ(TermAvar_deg_h2(t, kK_deg_h_rt_h, tau), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(TermAvar_deg_h2(t, kR_deg_h2, tau), 2.0);
  EXPECT_DOUBLE_EQ(NoiseAvar_deg_h2(t, tau), 3.0 + 450.0 + 2.0 * std::log(2.0) / M_PI * 9.0 + 2.0 / 3.0 + 2.0);
  for (int k = 0; k < kPowerLawTerms; ++k) {
    const auto term = static_cast<NoiseIndex>(k);
    const double v = t[term];
    EXPECT_NEAR(TermValueFromAvarCoefficient(term, AvarCoefficient(term, v)), v, 1e-12 * v) << kNoise[k].key;
  }
  // The Gauss-Markov term only with its correlation time.
  t[kMarkovSigma_deg_h] = 1;
  EXPECT_EQ(TermAvar_deg_h2(t, kMarkovSigma_deg_h, tau), 0.0);
  t[kMarkovTau_s] = 100;
  EXPECT_DOUBLE_EQ(TermAvar_deg_h2(t, kMarkovSigma_deg_h, tau), MarkovAvar(1.0, 100.0, tau));
}

}  // namespace gyrocal
