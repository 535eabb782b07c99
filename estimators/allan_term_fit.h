// allan_term_fit.h: one set of noise terms fitted to ln of an Allan variance,
// the step the noise fit (noise_fit.h) repeats for every candidate set of
// terms: the parameters' layout, the points and their whitening, the
// log-Allan residuals, the bounded solve and the sigmas, and the fitted
// model's Allan variance. Which candidate wins is term_selector.h's.
// Internal to the noise fit's sources: not installed.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "calib/noise.h"
#include "calib/params.h"
#include "estimators/allan.h"

namespace gyrocal::noise_fit_detail {

constexpr int kPowerTerms = kPowerLawTerms;  // Q, N, B, K, R: tau^-2 .. tau^2, ln of their coefficients
constexpr int kMarkovVar = 5;                // ln sigma_M^2 (the Gauss-Markov term's, NoiseIndex kMarkovSigma_deg_h)
constexpr int kMarkovTc = 6;                 // ln T_c (NoiseIndex kMarkovTau_s)
constexpr int kFilterT = 7;                  // T_f (s, not its ln): the sensor filter's mark on the white term (FilterDeficit)
constexpr int kBCutoff = 8;                  // ln f0 (Hz): B's roll-off (FlickerRolloffShareT), with B only
constexpr int kParamCount = 9;
static_assert(kMarkovVar == kMarkovSigma_deg_h && kMarkovTc == kMarkovTau_s, "parameters indexed like the terms");

// The most points a fit takes: taus at least twice apart (FitPoints) from
// one sample to a record of 2^63.
constexpr size_t kMaxFitPoints = 64;

// What the residuals need of the points, computed once for all candidates.
// The errors of ln avar have standard deviations sqrt(2/edf) and the
// correlation `rho` (allan_covariance.h); `whiten` is the inverse of the
// Cholesky factor of that covariance, so the whitened residuals are
// independent with unit variance. floor_var: the variance of a model error
// of each point's ln avar, independent from point to point (ModelErrorFloor),
// added to the estimate's own.
struct Points {
  Points(const std::vector<AdevPoint>& pts, const std::vector<double>& avar, const Eigen::MatrixXd& rho,
         double floor_var = 0);
  std::vector<double> tau, target;
  Eigen::MatrixXd whiten;  // lower triangular
  std::vector<std::array<double, kPowerTerms>> basis;
};

// The model of the terms in use from the parameters p (kParamCount, in the
// fit's form: ln coefficients, T_f itself).
template <typename T>
AvarModelT<T> ModelOf(const T* p, const std::array<bool, kParamCount>& on) {
  using std::exp;
  AvarModelT<T> m;
  for (int k = 0; k < kPowerTerms; ++k) m.c[k] = on[k] ? T(exp(p[k])) : T(0.0);
  m.rolloff = on[kBCutoff] && on[kB_deg_h];
  if (m.rolloff) m.two_pi_f0 = T(2.0 * 3.14159265358979323846 * exp(p[kBCutoff]));
  m.markov = on[kMarkovVar];
  if (m.markov) m.sigma2 = exp(p[kMarkovVar]), m.tau_c = exp(p[kMarkovTc]);
  m.filter = on[kFilterT] && on[kN_deg_rt_h];
  if (m.filter) m.t_f = p[kFilterT];
  return m;
}

// Residuals of every point at once (the coefficients' exponentials are
// then taken once an evaluation): the whitened difference of ln avar, bias
// -1/edf taken out, and the ln of the model of the terms in use. p = ln
// coefficients.
struct LogAvarResiduals {
  LogAvarResiduals(const Points& pts, const std::array<bool, kParamCount>& on) : pts_(pts), on_(on) {}
  template <typename T>
  bool operator()(const T* p, T* r) const {
    const AvarModelT<T> model = ModelOf(p, on_);
    const size_t n = pts_.tau.size();
    std::array<T, kMaxFitPoints> e;  // no allocation per evaluation
    for (size_t i = 0; i < n; ++i) e[i] = pts_.target[i] - log(model.At(pts_.tau[i], pts_.basis[i].data()));
    for (size_t i = 0; i < n; ++i) {
      r[i] = T(0.0);
      for (size_t k = 0; k <= i; ++k) r[i] += pts_.whiten(static_cast<int>(i), static_cast<int>(k)) * e[k];
    }
    return true;
  }
  const Points& pts_;
  std::array<bool, kParamCount> on_;
};

struct Fit {
  std::array<double, kParamCount> p{};
  std::array<double, kParamCount> upper{};  // ln of the most each coefficient can be
  std::array<double, kParamCount> sd{};  // of ln coefficient
  std::array<bool, kParamCount> on{};
  double chi2 = 0;
  bool ok = false;
  bool have_sd = false;  // Covariance has run
  int Params() const {  // the parameters in use
    int count = 0;
    for (bool b : on) count += b;
    return count;
  }
};

// The parameters a fit moves (the others are held at their values): a
// term's coefficients while it is on, T_c with the Markov term's variance.
struct Active {
  explicit Active(const Fit& f) {
    for (int k = 0; k < kParamCount; ++k)
      if (f.on[k] && (k != kMarkovTc || f.on[kMarkovVar])) index[size++] = k;
  }
  std::array<int, kParamCount> index{};
  int size = 0;
};

// The residuals as a function of the active parameters q alone, the held
// ones constants: derivatives are carried for those the fit moves only.
template <int N>
struct ActiveResiduals {
  template <typename T>
  bool operator()(const T* q, T* r) const {
    T p[kParamCount];
    for (int k = 0; k < kParamCount; ++k) p[k] = T(held[k]);
    for (int a = 0; a < N; ++a) p[active.index[a]] = q[a];
    return residuals(p, r);
  }
  LogAvarResiduals residuals;
  Active active;
  std::array<double, kParamCount> held;
};

// Least squares for f's terms: f.p, f.chi2 and f.ok (the sigmas come
// later, from Covariance, for the fits that may be chosen).
Fit Solve(const std::vector<AdevPoint>& pts, const Points& points, Fit f);

// The sigmas of a solved fit's ln coefficients (f.sd; 0 for a held one),
// from the Jacobian at the solution clamped into its bounds; f.ok false
// when the covariance cannot be computed.
void Covariance(const std::vector<AdevPoint>& pts, const Points& points, Fit* fit);

// A start for a power-law candidate from the points themselves: the
// non-negative coefficients of least sum of edf/2 (model/avar - 1)^2 (ln
// avar linearized about the data, the points taken as independent), found
// over every subset of the candidate's terms. A fit in ln coefficients has
// a stationary point wherever a term has sunk far under the others (its
// gradient vanishes there), so a start that gives a term most of the curve
// can stop with it at nothing; this one starts each term at its share. A
// term the least squares gives nothing starts at a hundredth of the most
// the points allow it (alone under every point).
Fit LinearStart(const std::vector<AdevPoint>& pts, const std::vector<double>& avar, Fit f);

// The Allan variance of a fit's term k (a power-law term, B with any
// roll-off, or the Markov term under kMarkovVar) and of its model, at tau.
double TermAvar(const Fit& f, int k, double tau);
double ModelAvar(const Fit& f, double tau);

// A fit's terms as values in file units (the ones not in use 0).
NoiseTerms TermsOf(const Fit& f);

// Largest share of the model variance the term carries over the taus.
// The most a term stands out of the Allan variance's own scatter: its share
// of the model at a tau over twice the relative standard deviation of the
// variance estimate there, sqrt(2 / edf). At least 1 somewhere: visible.
double MaxVisibility(const Fit& f, int k, const std::vector<AdevPoint>& pts);

// The points' averaging factors and sample interval (a curve given without
// its factors, m = 0, is taken as starting at the sample interval): what
// their correlation (AvarCorrelation) needs.
double SampleInterval_s(const std::vector<AdevPoint>& pts);
std::vector<int64_t> Factors(const std::vector<AdevPoint>& pts);

}  // namespace gyrocal::noise_fit_detail
