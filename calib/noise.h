// noise.h: the random drift D_R of DESIGN §3, sample by sample.
//
// Per sample k at interval dt (rates in deg/h):
//   white  N: sigma_w = 60 N sqrt(fs)                     (N in deg/sqrt(h))
//   RRW    K: b_K += (K/60) sqrt(dt) n                     (K in deg/h/sqrt(h))
//   ramp   R: R * t / 3600                                 (R in deg/h^2, t since the run's start)
//   Markov  : x = phi x + sigma_M sqrt(1 - phi^2) n, phi = exp(-dt/T_c),
//             started from its stationary distribution (exact discretization)
//   bias instability B: a sum of first-order Markov processes, one per decade
//             of time constant, spanning one decade beyond [tau_lo, tau_hi]
//             on each side, all of one variance chosen so that the mean Allan
//             variance over [tau_lo, tau_hi] is (2 ln2 / pi) B^2. The Allan
//             deviation then stays within about 2.5% of 0.664 B over that
//             range (see BiasInstabilityAvar and its test).
// Quantization Q is not a drift: it is applied to the output angle (see
// AngleQuantizer).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "calib/params.h"
#include "calib/rng.h"
#include "calib/units.h"

namespace gyrocal {

// The noise terms' values in file units (calib/params.h kNoise), indexed by
// NoiseIndex: what simulation and the Allan forms need of a spec's noise
// section (Spec::noise holds the same terms as estimates, with sigmas).
struct NoiseTerms {
  std::array<double, kNoiseSize> value{};
  double& operator[](NoiseIndex term) { return value[term]; }
  double operator[](NoiseIndex term) const { return value[term]; }
};

// The power-law terms' Allan variances (DESIGN §3), written once:
//   sigma^2(tau) = c tau^p,  p = -2 (Q), -1 (N), 0 (B), 1 (K), 2 (R),
// with c in (deg/h)^2 s^p from the term's value in file units:
//   Q: 3 Q^2                Q in arcsec (1 arcsec/s = 1 deg/h)
//   N: 3600 N^2 = (60 N)^2   N in deg/sqrt(h), 60 N in deg/h/sqrt(Hz)
//   B: (2 ln 2 / pi) B^2    B in deg/h
//   K: K^2 / 10800          K in deg/h/sqrt(h) (= (K/60)^2 / 3, K/60 in deg/h/sqrt(s))
//   R: R^2 / (2 3600^2)     R in deg/h^2 (R/3600 in deg/h/s)
inline constexpr int kPowerLawTerms = 5;  // Q, N, B, K, R: the first NoiseIndex values
constexpr int AvarTauPower(NoiseIndex power_law_term) { return static_cast<int>(power_law_term) - 2; }
inline double AvarCoefficient(NoiseIndex power_law_term, double value) {
  constexpr double kTwoLn2OverPi = 2.0 * 0.69314718055994530942 / 3.14159265358979323846;
  switch (power_law_term) {
    case kQ_arcsec: return 3.0 * value * value;
    case kN_deg_rt_h: return 3600.0 * value * value;
    case kB_deg_h: return kTwoLn2OverPi * value * value;
    case kK_deg_h_rt_h: return value * value / 10800.0;
    case kR_deg_h2: return value * value / (2.0 * 3600.0 * 3600.0);
    default: return 0.0;
  }
}
// The inverse: the term's value (file units) from its coefficient c >= 0.
inline double TermValueFromAvarCoefficient(NoiseIndex power_law_term, double c) {
  constexpr double kPiOverTwoLn2 = 3.14159265358979323846 / (2.0 * 0.69314718055994530942);
  switch (power_law_term) {
    case kQ_arcsec: return std::sqrt(c * (1.0 / 3.0));
    case kN_deg_rt_h: return std::sqrt(c * (1.0 / 3600.0));
    case kB_deg_h: return std::sqrt(c * kPiOverTwoLn2);
    case kK_deg_h_rt_h: return std::sqrt(c * 10800.0);
    case kR_deg_h2: return std::sqrt(c * (2.0 * 3600.0 * 3600.0));
    default: return 0.0;
  }
}

// Exact Allan variance of a first-order Gauss-Markov process (continuous
// time) of stationary sigma and time constant T_c, at averaging time tau:
//   sigma^2(tau) = (2 sigma^2 / r) [1 - (3 - 4 e^-r + e^-2r) / (2 r)],  r = tau / T_c.
// Below r = 0.5 the bracket is its Taylor series,
//   sum_{n>=3} (-1)^(n+1) (2^n - 4) r^(n-1) / (2 n!) = r^2/3 - r^3/4 + 7r^4/60 - ...,
// because the closed form cancels there (a bracket of r^2/3 is the
// difference of two numbers near 1: at r = 1e-3 it keeps ten digits of
// sixteen); 18 terms reach 1e-17 of the sum at 0.5,
// where the closed form loses about one digit. e^-r is dropped past r = 40.
// Templated for autodiff (noise-term fits).
template <typename T>
T MarkovAvarT(const T& sigma2, const T& tau_c_s, double tau_s) {
  using std::exp;
  const T r = tau_s / tau_c_s;
  T bracket;
  if (r < 0.5) {
    T power = r * r / 6.0;  // r^(n-1) / n! at n = 3
    double two_n = 8.0, sign = 1.0;
    bracket = T(0.0);
    for (int n = 3; n <= 20; ++n, two_n *= 2.0, sign = -sign) {
      bracket += sign * 0.5 * (two_n - 4.0) * power;
      power *= r / (n + 1.0);
    }
  } else if (r > 40.0) {
    // e^-r is below 1e-17 of the 3 beside it: the same value, without
    // exp's slow underflow path (or subnormal products) for long taus.
    bracket = 1.0 - 3.0 / (2.0 * r);
  } else {
    const T e1 = exp(-r);
    bracket = 1.0 - (3.0 - 4.0 * e1 + e1 * e1) / (2.0 * r);
  }
  return 2.0 * sigma2 / r * bracket;
}
inline double MarkovAvar(double sigma_deg_h, double tau_c_s, double tau_s) {
  return MarkovAvarT(sigma_deg_h * sigma_deg_h, tau_c_s, tau_s);
}
// Where MarkovAvarT peaks (its derivative in r is zero at r = 1.8926) and
// its value there, 0.3811 sigma^2: the Gauss-Markov term's mark on an Allan
// curve, for the noise fit's starts and bounds.
constexpr double kMarkovAllanPeakTauOverTc = 1.89;
constexpr double kMarkovAllanPeakShare = 0.38;

// The 24-point Gauss-Legendre rule on [0, 1] (nodes s, weights w), found
// once by Newton's method on the Legendre polynomial.
struct GaussLegendre24 {
  static constexpr int kN = 24;
  std::array<double, kN> s{}, w{};
  static const GaussLegendre24& Get() {
    static const GaussLegendre24 rule;
    return rule;
  }

 private:
  GaussLegendre24() {
    for (int i = 0; i < kN; ++i) {
      double x = std::cos(3.14159265358979323846 * (i + 0.75) / (kN + 0.5)), dp = 1;
      for (int it = 0; it < 100; ++it) {
        double p0 = 1, p1 = x;
        for (int k = 2; k <= kN; ++k) {
          const double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
          p0 = p1, p1 = p2;
        }
        dp = kN * (x * p1 - p0) / (x * x - 1);
        const double dx = p1 / dp;
        x -= dx;
        if (std::abs(dx) < 1e-16) break;
      }
      s[i] = 0.5 * (1 - x);
      w[i] = 1.0 / ((1 - x * x) * dp * dp);  // half the weight on [-1, 1]
    }
  }
};

// The cosine integral Ci(z) = gamma + ln z + int_0^z (cos t - 1)/t dt, z > 0,
// templated for autodiff: its power series up to z = 4 (terms below 11, no
// cancellation to speak of), Ci(4) plus a 24-point Gauss-Legendre rule of
// cos t / t over [4, z] up to z = 24 (at most four periods: exact to 1e-15),
// and the asymptotic series (8 terms, its error below 1e-10 there) beyond.
template <typename T>
T CosineIntegralT(const T& z) {
  using std::cos;
  using std::log;
  using std::sin;
  constexpr double kEulerGamma = 0.57721566490153286061;
  constexpr double kCi4 = -0.14098169788693041164;  // Ci(4)
  if (z <= 4.0) {
    const T z2 = z * z;
    T term(1.0), sum(0.0);
    for (int k = 1; k <= 20; ++k) {
      term = term * (-z2) / double((2 * k - 1) * (2 * k));  // (-z^2)^k / (2k)!
      sum += term / double(2 * k);
    }
    return kEulerGamma + log(z) + sum;
  }
  if (z <= 24.0) {
    const GaussLegendre24& rule = GaussLegendre24::Get();
    const T span = z - 4.0;
    T sum(0.0);
    for (int i = 0; i < 24; ++i) {
      const T t = 4.0 + span * rule.s[i];
      sum += rule.w[i] * cos(t) / t;
    }
    return kCi4 + span * sum;
  }
  // Ci = f sin z - g cos z, f ~ (1/z) sum (-1)^k (2k)!/z^2k, g ~ (1/z^2) sum (-1)^k (2k+1)!/z^2k.
  const T inv2 = 1.0 / (z * z);
  T f(1.0), g(1.0), tf(1.0), tg(1.0);
  for (int k = 1; k <= 8; ++k) {
    tf = -tf * inv2 * double((2 * k - 1) * (2 * k));
    tg = -tg * inv2 * double((2 * k) * (2 * k + 1));
    f += tf;
    g += tg;
  }
  return f * sin(z) / z - g * cos(z) * inv2;
}

// Bias instability with the cut-off of IEEE 952 Annex C: flicker rate noise
// of (two-sided) PSD (B^2 / 2 pi) / f below f0 and none above, whose Allan
// variance is
//   sigma^2(tau) = (2 B^2 / pi) [ln 2 - sin^3 x (sin x + 4 x cos x) / (2 x^2) + Ci(2x) - Ci(4x)],
// x = pi f0 tau. It rises as pi B^2 f0^2 tau^2 well below 1/f0 to the flat
// floor (2 ln 2 / pi) B^2 (95% of it at x = 2, 99% at x = 5), and stays
// there: a flicker floor whose spectrum ends at f0, unlike a Gauss-Markov
// term, which falls past its peak. The share of the floor at x, h(x) / ln 2:
// B's Allan variance is AvarCoefficient(kB_deg_h, B) times it. Below x = 1
// the logarithms of Ci(2x) - Ci(4x) cancel in closed form (-ln 2) and the
// series is summed directly.
template <typename T>
T FlickerCutoffShareT(const T& x) {
  using std::cos;
  using std::sin;
  constexpr double kLn2 = 0.69314718055994530942;
  if (!(x > 0.0)) return T(0.0);
  const T s = sin(x);
  const T window = s * s * s * (s + 4.0 * x * cos(x)) / (2.0 * x * x);
  if (x <= 1.0) {
    // ln 2 + Ci(2x) - Ci(4x) = sum_k (-1)^k (4^k - 16^k) x^2k / (2k (2k)!)
    const T x2 = x * x;
    T term(1.0), sum(0.0);
    double four = 1, sixteen = 1;
    for (int k = 1; k <= 14; ++k) {
      term = term * (-x2) / double((2 * k - 1) * (2 * k));
      four *= 4, sixteen *= 16;
      sum += term * ((four - sixteen) / double(2 * k));
    }
    return (sum - window) / kLn2;
  }
  return (kLn2 - window + CosineIntegralT(T(2.0 * x)) - CosineIntegralT(T(4.0 * x))) / kLn2;
}
inline double FlickerCutoffShare(double B_cutoff_f0_Hz, double tau_s) {
  return FlickerCutoffShareT(3.14159265358979323846 * B_cutoff_f0_Hz * tau_s);
}

// Bias instability whose flicker spectrum rolls off above f0: (two-sided)
// PSD (B^2 / 2 pi) (1/f) (2/pi) arctan(f0 / f), 1/f below f0 and a rate
// random walk's 1/f^2 above. It is the sum of first-order Markov processes
// of every time constant from T_min = 1 / (2 pi f0) up, each of variance
// density in ln T_c alike (the continuum of the simulator's one per decade),
// so its Allan variance is that of the Markov terms (MarkovAvarT) summed:
//   sigma^2(tau) = (B^2 / pi) int_0^R G(r) / r dr,  R = 2 pi f0 tau = tau / T_min,
// G(r) = (2/r) [1 - (3 - 4 e^-r + e^-2r) / (2r)] (a Markov's Allan variance
// over its variance). The integral is 2 ln 2 at R -> infinity (the floor
// (2 ln 2 / pi) B^2). Up to R = 1 it is summed from G's power series,
// G(r) = sum_{n>=3} (-1)^(n+1) (2^n - 4) r^(n-2) / n! (no cancellation; 2R/3
// at small R); past R = 40 it is exactly 2 ln 2 - 2/R + 3/(2 R^2) (the
// exponentials below 1e-17); between, its value at 1 plus four 24-point
// Gauss-Legendre panels in ln r. Its rise follows a Markov term's (as tau,
// the walk of the fastest process) where the sharp cut-off's goes as tau^2,
// and like it the floor stays. Returned: the share of the floor, the
// integral over 2 ln 2.
template <typename T>
T FlickerRolloffShareT(const T& R) {
  using std::exp;
  using std::log;
  constexpr double kTwoLn2 = 2.0 * 0.69314718055994530942;
  if (!(R > 0.0)) return T(0.0);
  if (R > 40.0) return (kTwoLn2 - 2.0 / R + 1.5 / (R * R)) / kTwoLn2;
  // int_0^r G(x)/x dx by the series, for r <= 1 (terms below 1e-19 past n = 28).
  auto series = [](const auto& r) {
    using S = std::decay_t<decltype(r)>;
    S sum(0.0), power(r);  // r^(n-2)
    double coef = 4.0 / 6.0;  // (2^n - 4) / n!, n = 3
    double two_n = 8.0, fact = 6.0;
    for (int n = 3; n <= 28; ++n) {
      sum += ((n % 2) ? 1.0 : -1.0) * coef / (n - 2) * power;
      power = power * r;
      two_n *= 2, fact *= n + 1;
      coef = (two_n - 4.0) / fact;
    }
    return sum;
  };
  if (R <= 1.0) return series(R) / kTwoLn2;
  const GaussLegendre24& rule = GaussLegendre24::Get();
  const T panel = log(R) / 4.0;
  T sum(0.0);
  for (int p = 0; p < 4; ++p) {
    for (int i = 0; i < GaussLegendre24::kN; ++i) {
      const T r = exp(panel * (p + rule.s[i]));  // G(r) / r dr = G(r) d ln r, r from 1
      const T e1 = exp(-r);
      sum += rule.w[i] * (2.0 / r) * (1.0 - (3.0 - 4.0 * e1 + e1 * e1) / (2.0 * r));
    }
  }
  return (series(1.0) + panel * sum) / kTwoLn2;
}
inline double FlickerRolloffShare(double B_cutoff_f0_Hz, double tau_s) {
  return FlickerRolloffShareT(2.0 * 3.14159265358979323846 * B_cutoff_f0_Hz * tau_s);
}

// What a sensor's own low-pass filter takes from the white term's Allan
// variance at taus past it: white_avar T_f / tau. Exact for a moving average
// over 2 T_f (for tau at least that long), and to terms in e^(-tau/T_c) for
// a first-order low-pass of time constant T_c (T_f = 1.5 T_c): the white
// line of the octaves above the filter bends down as 1/tau toward it.
template <typename T>
T FilterDeficit(const T& white_avar, const T& t_f_s, double tau_s) {
  return white_avar * t_f_s / tau_s;
}

// A noise model's Allan variance at tau, (deg/h)^2, as the noise fit and its
// read-outs evaluate it (the one sum of the terms' formulas above): each
// power-law term's coefficient c[k] (AvarCoefficient's; 0 for a term not in
// the model) times tau^(k - 2) (tau_powers[k]), B's rolled off at f0
// (FlickerRolloffShareT) where rolloff is set, a Gauss-Markov term
// (MarkovAvarT), less a sensor filter's deficit on the white term
// (FilterDeficit). Templated for the fit's Jets.
template <typename T>
struct AvarModelT {
  std::array<T, kPowerLawTerms> c{};
  bool rolloff = false, markov = false, filter = false;
  T two_pi_f0 = T(0.0), sigma2 = T(0.0), tau_c = T(1.0), t_f = T(0.0);
  T At(double tau_s, const double* tau_powers) const {
    T sum(0.0);
    for (int k = 0; k < kPowerLawTerms; ++k)
      if (!(rolloff && k == kB_deg_h)) sum += c[k] * tau_powers[k];
    if (rolloff) sum += c[kB_deg_h] * FlickerRolloffShareT(T(two_pi_f0 * tau_s));
    if (markov) sum += MarkovAvarT(sigma2, tau_c, tau_s);
    if (filter) sum -= FilterDeficit(T(c[kN_deg_rt_h] * tau_powers[kN_deg_rt_h]), t_f, tau_s);
    return sum;
  }
  T At(double tau_s) const {
    std::array<double, kPowerLawTerms> powers;
    for (int k = 0; k < kPowerLawTerms; ++k) powers[k] = std::pow(tau_s, k - 2);
    return At(tau_s, powers.data());
  }
};

// One term's Allan variance at tau, (deg/h)^2: a power-law term, or the
// Gauss-Markov term under kMarkovSigma_deg_h (its T_c from markov_tau_s; 0
// without one).
double TermAvar_deg_h2(const NoiseTerms& terms, NoiseIndex term, double tau_s);
// The sum over every term.
double NoiseAvar_deg_h2(const NoiseTerms& terms, double tau_s);

// Bias instability B as the sum of first-order Markov processes the drift
// draws (see the top of this file): time constants one per decade, their
// Allan-deviation peaks (tau = 1.89 T_c) covering [tau_lo, tau_hi] plus one
// decade either side, all of one sigma, set so that the mean Allan variance
// over the range is (2 ln2 / pi) B^2. The simulator draws it and the fit's
// bin covariance uses its exact covariance: one definition for both.
// The tau range of the bias-instability floor that a simulation (by
// default) and the fit's noise model assume for a run of span_s: from 1 s to
// 2% of the span, so that the slowest process has T_c = span / 9.5. Flicker
// slower than about a tenth of the run cannot be told from the run's bias and
// belongs to it. The share is chosen so that 1/f noise drawn from its
// spectrum over the run (tests/independent_noise.h) gives normalized bias
// errors of rms 1 on the shipped plans (bench/fit_honesty, docs/validation.md).
inline constexpr double kBiasInstabilityTauLo_s = 1.0;
inline constexpr double kFlickerSpanFraction = 0.02;
inline double BiasInstabilityTauHi_s(double span_s) {
  return std::max(kFlickerSpanFraction * span_s, 10.0 * kBiasInstabilityTauLo_s);
}
struct MarkovSum {
  double sigma_deg_h = 0;
  std::vector<double> tau_c_s;
  double Avar_deg_h2(double tau_s) const;
};
MarkovSum BiasInstabilityProcesses(double B_deg_h, double tau_lo_s, double tau_hi_s);
// The processes a run of span_s is simulated with by default, and the fit's
// noise model assumes: over kBiasInstabilityTauLo_s (moved down to a whole
// number of decades below the top) to BiasInstabilityTauHi_s(span_s).
MarkovSum FlickerOverRun(double B_deg_h, double span_s);
std::array<double, 2> FlickerRange_s(double span_s);  // its [tau_lo, tau_hi]

class RandomDrift {
 public:
  // b_tau_lo_s..b_tau_hi_s: the tau range where the bias-instability floor
  // is matched.
  RandomDrift(const NoiseTerms& terms, double sample_rate_hz, double b_tau_lo_s, double b_tau_hi_s,
              uint64_t seed);

  // D_R of the next sample, deg/h.
  double Next_deg_h() {
    double d = white_sigma_ * rng_.Normal();
    if (rrw_step_ != 0.0) {
      d += rrw_state_;
      rrw_state_ += rrw_step_ * rng_.Normal();
    }
    if (ramp_step_ != 0.0) d += ramp_step_ * static_cast<double>(k_);
    for (int j = 0; j < num_markov_; ++j) {
      Markov& m = markov_[j];
      if (m.mask == 0) {
        d += m.x;
        m.x = m.phi * m.x + m.q * rng_.Normal();
      } else {
        if ((k_ & m.mask) == 0) {  // next knot, M samples ahead
          m.x = m.next;
          m.next = m.phi * m.next + m.q * rng_.Normal();
          m.slope = (m.next - m.x) / static_cast<double>(m.mask + 1);
        } else {
          m.x += m.slope;
        }
        d += m.x;
      }
    }
    ++k_;
    return d;
  }

  // The bias-instability processes, for documentation and tests.
  const std::vector<double>& b_time_constants_s() const { return b_tau_c_s_; }
  double b_process_sigma_deg_h() const { return b_sigma_deg_h_; }
  // Allan variance of the bias-instability approximation at tau.
  double BiasInstabilityAvar(double tau_s) const;

 private:
  // A Markov process. Fast ones (mask == 0) step every sample. A slow one
  // (T_c >= 800 dt) steps exactly every M = mask + 1 samples (M a power of
  // two with M dt <= T_c / 100) and is interpolated linearly in between: its
  // spectrum is unchanged below 1/(M dt), where all of its Allan variance
  // lies, and its variance dips by at most 0.5% between knots.
  struct Markov {
    double phi = 0, q = 0, x = 0;
    int64_t mask = 0;
    double next = 0, slope = 0;
  };
  static constexpr int kMaxMarkov = 24;
  Rng rng_;
  double white_sigma_ = 0, rrw_step_ = 0, rrw_state_ = 0, ramp_step_ = 0;
  int64_t k_ = 0;
  int num_markov_ = 0;
  Markov markov_[kMaxMarkov];
  std::vector<double> b_tau_c_s_;
  double b_sigma_deg_h_ = 0;
  void AddMarkov(double sigma_deg_h, double tau_c_s, double dt_s);
};

// Quantizes the output angle with step_arcsec, carrying the residual angle
// from sample to sample, so the counts are integers and no angle is lost.
class AngleQuantizer {
 public:
  explicit AngleQuantizer(double step_arcsec) : step_deg_(units::ArcsecToDeg(step_arcsec)) {}
  // Whole steps for an angle increment of dtheta_deg. The residual is kept in
  // steps, so no division is needed per sample.
  double Counts(double dtheta_deg) {
    residual_steps_ += dtheta_deg * inv_step_;
    const double n = std::floor(residual_steps_);
    residual_steps_ -= n;
    return n;
  }
  double step_deg() const { return step_deg_; }

 private:
  double step_deg_;
  double inv_step_ = 1.0 / step_deg_;
  double residual_steps_ = 0.0;
};

}  // namespace gyrocal
