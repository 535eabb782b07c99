#include "estimators/noise_fit.h"

#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/normal.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <type_traits>

#include "calib/noise.h"
#include "calib/parallel.h"
#include "calib/params.h"
#include "calib/spec.h"
#include "estimators/allan_covariance.h"
#include "estimators/small_least_squares.h"
#include "estimators/term_selection.h"

namespace gyrocal {

namespace {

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
         double floor_var = 0) {
    const int n = static_cast<int>(pts.size());
    Eigen::VectorXd sd(n);
    for (int i = 0; i < n; ++i) {
      tau.push_back(pts[i].tau_s);
      target.push_back(std::log(avar[i]) + 1.0 / pts[i].edf);
      sd[i] = std::sqrt(2.0 / pts[i].edf);
      std::array<double, kPowerTerms> b;
      for (int k = 0; k < kPowerTerms; ++k) b[k] = std::pow(pts[i].tau_s, k - 2);
      basis.push_back(b);
    }
    Eigen::MatrixXd cov = sd.asDiagonal() * rho * sd.asDiagonal();
    cov.diagonal().array() += floor_var;
    Eigen::LLT<Eigen::MatrixXd> llt(cov);
    if (llt.info() == Eigen::Success) {
      whiten = llt.matrixL().solve(Eigen::MatrixXd::Identity(n, n));
    } else {  // not positive definite (cannot happen for a valid rho): the points as independent
      whiten = sd.cwiseInverse().asDiagonal();
    }
  }
  std::vector<double> tau, target;
  Eigen::MatrixXd whiten;  // lower triangular
  std::vector<std::array<double, kPowerTerms>> basis;
};

// What a sensor's own low-pass filter takes from the white term's Allan
// variance at taus past it: white_avar T_f / tau. Exact for a moving average
// over 2 T_f (for tau at least that long), and to terms in e^(-tau/T_c) for
// a first-order low-pass of time constant T_c (T_f = 1.5 T_c): the white
// line of the octaves above the filter bends down as 1/tau toward it.
template <typename T>
T FilterDeficit(const T& white_avar, const T& t_f_s, double tau_s) {
  return white_avar * t_f_s / tau_s;
}

// Residuals of every point at once (the coefficients' exponentials are
// then taken once an evaluation): the whitened difference of ln avar, bias
// -1/edf taken out, and the ln of the model of the terms in use. p = ln
// coefficients.
struct LogAvarResiduals {
  LogAvarResiduals(const Points& pts, const std::array<bool, kParamCount>& on) : pts_(pts), on_(on) {}
  template <typename T>
  bool operator()(const T* p, T* r) const {
    T c[kPowerTerms];
    for (int k = 0; k < kPowerTerms; ++k) c[k] = on_[k] ? T(exp(p[k])) : T(0.0);
    T sigma2(0.0), tau_c(1.0);
    const bool filter = on_[kFilterT] && on_[kN_deg_rt_h];
    const T t_f = filter ? p[kFilterT] : T(0.0);
    const bool cutoff = on_[kBCutoff] && on_[kB_deg_h];
    const T two_pi_f0 = cutoff ? T(2.0 * 3.14159265358979323846 * exp(p[kBCutoff])) : T(0.0);
    if (on_[kMarkovVar]) {
      sigma2 = exp(p[kMarkovVar]);
      tau_c = exp(p[kMarkovTc]);
    }
    const size_t n = pts_.tau.size();
    std::array<T, kMaxFitPoints> e;  // no allocation per evaluation
    for (size_t i = 0; i < n; ++i) {
      T sum(0.0);
      for (int k = 0; k < kPowerTerms; ++k)
        if (on_[k] && !(cutoff && k == kB_deg_h)) sum += c[k] * pts_.basis[i][k];
      if (cutoff) sum += c[kB_deg_h] * FlickerRolloffShareT(T(two_pi_f0 * pts_.tau[i]));
      if (on_[kMarkovVar]) sum += MarkovAvarT(sigma2, tau_c, pts_.tau[i]);
      if (filter) sum -= FilterDeficit(c[kN_deg_rt_h] * pts_.basis[i][kN_deg_rt_h], t_f, pts_.tau[i]);
      e[i] = pts_.target[i] - log(sum);
    }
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

// f(std::integral_constant<int, N>) for N = size, the active parameters'
// count (1 .. kParamCount): the one place a count picks its template.
template <typename F>
auto WithActiveSize(int size, const F& f) {
  switch (size) {
    case 1: return f(std::integral_constant<int, 1>());
    case 2: return f(std::integral_constant<int, 2>());
    case 3: return f(std::integral_constant<int, 3>());
    case 4: return f(std::integral_constant<int, 4>());
    case 5: return f(std::integral_constant<int, 5>());
    case 6: return f(std::integral_constant<int, 6>());
    case 7: return f(std::integral_constant<int, 7>());
    case 8: return f(std::integral_constant<int, 8>());
    default: return f(std::integral_constant<int, kParamCount>());
  }
}

// Fit f's parameters clamped into their bounds: lower[k] .. upper[k].
void Clamp(const std::vector<AdevPoint>& pts, Fit* fit, std::array<double, kParamCount>* lower,
           std::array<double, kParamCount>* upper) {
  Fit& f = *fit;
  // Bounds keep exp() finite: a coefficient lies between 1e-30 of the most
  // the data allows and 10 times that.
  for (int k = 0; k <= kMarkovVar; ++k) {
    (*upper)[k] = f.upper[k];
    (*lower)[k] = f.upper[k] - 70.0;
  }
  if (f.on[kFilterT]) {
    // The filter's mark at most half the white term at the shortest tau.
    // Linear in T_f, and allowed below 0 (a quantization-like rise), so that
    // the data's own scatter around no mark at all gives T_f a true sigma
    // instead of pinning it at a bound.
    (*upper)[kFilterT] = 0.5 * pts.front().tau_s;
    (*lower)[kFilterT] = -(*upper)[kFilterT];
  }
  if (f.on[kMarkovVar]) {
    // T_c inside the analysed taus: its Allan peak (1.89 T_c) must be seen;
    // a T_c below the shortest tau is white noise, above the longest a walk.
    (*lower)[kMarkovTc] = std::log(pts[1].tau_s);
    (*upper)[kMarkovTc] = std::max((*lower)[kMarkovTc], std::log(pts[pts.size() - 2].tau_s / kMarkovAllanPeakTauOverTc));
  }
  if (f.on[kBCutoff]) {
    // The roll-off's rise inside the analysed taus: the fastest process's
    // time constant T_min = 1 / (2 pi f0) from half the second tau (the
    // floor's share there at most 0.45) to a fifth of the third from the end
    // (three quarters of the floor reached by it). Beyond those the floor is
    // flat over the taus or unseen.
    (*lower)[kBCutoff] = std::log(5.0 / (2 * M_PI * pts[pts.size() - 3].tau_s));
    (*upper)[kBCutoff] = std::max((*lower)[kBCutoff], std::log(2.0 / (2 * M_PI * pts[1].tau_s)));
  }
  for (int k = 0; k < kParamCount; ++k)
    if (f.on[k]) f.p[k] = std::min(std::max(f.p[k], (*lower)[k]), (*upper)[k]);
}

// Fit f clamped into its bounds (Clamp), and its active parameters' values
// and bounds packed as q, lo and hi. Returns false when every parameter is
// held.
bool PackActive(const std::vector<AdevPoint>& pts, Fit* f, const Active& active, double* q, double* lo, double* hi) {
  std::array<double, kParamCount> lower{}, upper{};
  Clamp(pts, f, &lower, &upper);
  for (int a = 0; a < active.size; ++a) {
    q[a] = f->p[active.index[a]];
    lo[a] = lower[active.index[a]];
    hi[a] = upper[active.index[a]];
  }
  return active.size > 0;
}

// Least squares for f's terms: f.p, f.chi2 and f.ok (the sigmas come
// later, from Covariance, for the fits that may be chosen).
Fit Solve(const std::vector<AdevPoint>& pts, const Points& points, Fit f) {
  const Active active(f);
  double q[kParamCount], lo[kParamCount], hi[kParamCount];
  if (!PackActive(pts, &f, active, q, lo, hi)) return f;
  const SmallLsqResult r = WithActiveSize(active.size, [&](auto n) {
    constexpr int N = decltype(n)::value;
    const ActiveResiduals<N> residuals{LogAvarResiduals(points, f.on), active, f.p};
    return SolveBounded<N, kMaxFitPoints>(residuals, static_cast<int>(points.tau.size()), q, lo, hi);
  });
  for (int a = 0; a < active.size; ++a) f.p[active.index[a]] = q[a];
  f.chi2 = 2 * r.cost;
  f.ok = r.usable;
  return f;
}

// The sigmas of a solved fit's ln coefficients (f.sd; 0 for a held one),
// from the Jacobian at the solution clamped into its bounds; f.ok false
// when the covariance cannot be computed.
void Covariance(const std::vector<AdevPoint>& pts, const Points& points, Fit* fit) {
  Fit& f = *fit;
  if (!f.ok || f.have_sd) return;
  f.have_sd = true;
  Fit at = f;
  const Active active(at);
  double q[kParamCount], lo[kParamCount], hi[kParamCount];
  if (!PackActive(pts, &at, active, q, lo, hi)) return;
  double C[kParamCount * kParamCount];
  const bool computed = WithActiveSize(active.size, [&](auto n) {
    constexpr int N = decltype(n)::value;
    const ActiveResiduals<N> residuals{LogAvarResiduals(points, at.on), active, at.p};
    return CovarianceAt<N, kMaxFitPoints>(residuals, static_cast<int>(points.tau.size()), q, C);
  });
  f.sd.fill(0.0);
  if (!computed) {
    f.ok = false;
    return;
  }
  for (int a = 0; a < active.size; ++a) f.sd[active.index[a]] = std::sqrt(std::max(0.0, C[a * active.size + a]));
}

double TermAvar(const Fit& f, int k, double tau) {
  if (k == kB_deg_h && f.on[kBCutoff]) return std::exp(f.p[k]) * FlickerRolloffShare(std::exp(f.p[kBCutoff]), tau);
  if (k < kPowerTerms) return std::exp(f.p[k]) * std::pow(tau, k - 2);
  return MarkovAvarT(std::exp(f.p[kMarkovVar]), std::exp(f.p[kMarkovTc]), tau);
}
double ModelAvar(const Fit& f, double tau) {
  double s = 0;
  for (int k = 0; k < kPowerTerms; ++k)
    if (f.on[k]) s += TermAvar(f, k, tau);
  if (f.on[kMarkovVar]) s += TermAvar(f, kMarkovVar, tau);
  if (f.on[kFilterT] && f.on[kN_deg_rt_h]) s -= FilterDeficit(TermAvar(f, kN_deg_rt_h, tau), f.p[kFilterT], tau);
  return s;
}
// A model's deviation missing a point's: beyond twice the 68% interval's
// half-width on its side (about the 95% bound; no chance scatter of a 68%
// interval explains it).
bool Missed(double model, double data, double lo, double hi) {
  return model < data - 2 * (data - lo) || model > data + 2 * (hi - data);
}

// A fit's terms as values in file units (the ones not in use 0).
NoiseTerms TermsOf(const Fit& f) {
  NoiseTerms t;
  for (int k = 0; k < kPowerTerms; ++k)
    if (f.on[k]) t.value[k] = TermValueFromAvarCoefficient(static_cast<NoiseIndex>(k), std::exp(f.p[k]));
  if (f.on[kMarkovVar]) {
    t[kMarkovSigma_deg_h] = std::sqrt(std::exp(f.p[kMarkovVar]));
    t[kMarkovTau_s] = std::exp(f.p[kMarkovTc]);
  }
  return t;
}

// The points' averaging factors and sample interval (a curve given without
// its factors, m = 0, is taken as starting at the sample interval).
double SampleInterval_s(const std::vector<AdevPoint>& pts) {
  return pts.front().m > 0 ? pts.front().tau_s / static_cast<double>(pts.front().m) : pts.front().tau_s;
}
std::vector<int64_t> Factors(const std::vector<AdevPoint>& pts) {
  std::vector<int64_t> ms;
  for (const AdevPoint& p : pts) ms.push_back(std::max<int64_t>(1, std::llround(p.tau_s / SampleInterval_s(pts))));
  return ms;
}

// Largest share of the model variance the term carries over the taus.
// The most a term stands out of the Allan variance's own scatter: its share
// of the model at a tau over twice the relative standard deviation of the
// variance estimate there, sqrt(2 / edf). At least 1 somewhere: visible.
double MaxVisibility(const Fit& f, int k, const std::vector<AdevPoint>& pts) {
  double best = 0;
  for (const auto& p : pts)
    best = std::max(best, TermAvar(f, k, p.tau_s) / ModelAvar(f, p.tau_s) / (2 * std::sqrt(2 / p.edf)));
  return best;
}


// The points the fit uses, by tau: finite and positive, each tau at least
// twice the one before. Denser taus (--taus all, a list) are thinned to
// that: neighbours closer than that are so nearly the same estimate that
// their correlation matrix is near singular, and a small misfit of the model
// would be read as information. Octave and decade (1, 2, 5) sets are kept
// whole. (A list of taus may come in any order.)
std::vector<AdevPoint> FitPoints(const std::vector<AdevPoint>& adev) {
  std::vector<AdevPoint> by_tau = adev;
  std::stable_sort(by_tau.begin(), by_tau.end(), [](const AdevPoint& a, const AdevPoint& b) { return a.tau_s < b.tau_s; });
  std::vector<AdevPoint> pts;
  for (const auto& p : by_tau)
    if (p.adev > 0 && std::isfinite(p.adev) && p.edf > 0 && (pts.empty() || p.tau_s >= 1.999 * pts.back().tau_s) &&
        pts.size() < kMaxFitPoints)
      pts.push_back(p);
  return pts;
}

// A start for a power-law candidate from the points themselves: the
// non-negative coefficients of least sum of edf/2 (model/avar - 1)^2 (ln
// avar linearized about the data, the points taken as independent), found
// over every subset of the candidate's terms. A fit in ln coefficients has
// a stationary point wherever a term has sunk far under the others (its
// gradient vanishes there), so a start that gives a term most of the curve
// can stop with it at nothing; this one starts each term at its share. A
// term the least squares gives nothing starts at a hundredth of the most
// the points allow it (alone under every point).
Fit LinearStart(const std::vector<AdevPoint>& pts, const std::vector<double>& avar, Fit f) {
  std::vector<int> terms;
  for (int k = 0; k < kPowerTerms; ++k)
    if (f.on[k]) terms.push_back(k);
  const int n = static_cast<int>(pts.size()), t = static_cast<int>(terms.size());
  Eigen::MatrixXd A(n, t);
  Eigen::VectorXd w(n);
  for (int i = 0; i < n; ++i) {
    w[i] = std::sqrt(pts[i].edf / 2);
    for (int j = 0; j < t; ++j) A(i, j) = w[i] * std::pow(pts[i].tau_s, terms[j] - 2) / avar[i];
  }
  Eigen::VectorXd best_c = Eigen::VectorXd::Zero(t);
  double best_cost = INFINITY;
  for (int subset = 1; subset < (1 << t); ++subset) {
    std::vector<int> cols;
    for (int j = 0; j < t; ++j)
      if ((subset >> j) & 1) cols.push_back(j);
    Eigen::MatrixXd As(n, static_cast<int>(cols.size()));
    for (size_t j = 0; j < cols.size(); ++j) As.col(static_cast<int>(j)) = A.col(cols[j]);
    const Eigen::VectorXd cs = As.colPivHouseholderQr().solve(w);
    if (!cs.allFinite() || cs.minCoeff() <= 0) continue;
    const double cost = (As * cs - w).squaredNorm();
    if (cost < best_cost) {
      best_cost = cost;
      best_c.setZero();
      for (size_t j = 0; j < cols.size(); ++j) best_c[cols[j]] = cs[static_cast<int>(j)];
    }
  }
  for (int j = 0; j < t; ++j) {
    double most = INFINITY;
    for (int i = 0; i < n; ++i) most = std::min(most, avar[i] / std::pow(pts[i].tau_s, terms[j] - 2));
    f.p[terms[j]] = std::log(best_c[j] > 0 ? best_c[j] : 0.01 * most);
  }
  return f;
}

// Chooses the noise terms of one set of points. The points' correlation
// is that of the candidate that fits best (Choose), found by iteration from
// a first fit of all five power-law terms to them as independent points:
// the noise mix at each tau is what the correlation needs, not which terms
// are real. Every subset of the power-law terms is fitted with that
// covariance (generalized least squares); a subset
// counts only when each of its terms is 2 sigma from zero and stands out of
// the Allan variance's own scatter somewhere (MaxVisibility). Of those, the
// one of least chi^2 / c + 6.63 per parameter wins: a term must lower chi^2
// by the 1% point of chi^2(1), as the calibration fit's terms must
// (term_selection.h), with chi^2 scaled by the overdispersion c = max(1,
// chi^2/dof of the candidate that fits best) so that a model that misses the data
// somewhat does not read its misfit as terms. A Gauss-Markov term joins the
// subsets of up to three power-law terms, started at each tau in turn (its
// Allan peak sits at 1.89 T_c).
class TermSelector {
 public:
  // model_filter: the shortest taus were found shaped by the sensor's
  // filter, so its mark past them (FilterDeficit) is fitted with the white
  // term.
  // seed_rho: a correlation of these points already near the one the
  // choice settles on (that of a choice made on the same points and one
  // more): the first, rough round is then skipped.
  TermSelector(const std::vector<AdevPoint>& pts, double rate_to_deg_h, bool model_filter,
               const Eigen::MatrixXd* seed_rho = nullptr)
      : pts_(pts), rate_to_deg_h_(rate_to_deg_h), avar_(Avar(pts, rate_to_deg_h)), model_filter_(model_filter),
        start_(StartFit()), seeded_(seed_rho != nullptr) {
    if (seed_rho) {
      rho_ = *seed_rho;
    } else {
      const Points independent(pts_, avar_, Eigen::MatrixXd::Identity(pts_.size(), pts_.size()));
      rho_ = AvarCorrelation(Factors(pts_), SampleInterval_s(pts_), TermsOf(Solve(pts_, independent, start_)));
    }
    points_ = std::make_unique<Points>(pts_, avar_, rho_);
  }

  // The correlation the choice was made with.
  const Eigen::MatrixXd& Correlation() const { return rho_; }
  // The model error given to each point's ln avar (0 when the best-fitting
  // candidate met the points within chance): its variance.
  double ModelErrorVar() const { return floor_var_; }

  // The best valid fit; without one, the single term that fits best
  // (flagged by its sigma).
  Fit Choose() {
    // The correlation is that of the model which fits the points best
    // (whether or not its terms pass the test: the noise mix at each tau is
    // what it needs), found by iteration from the first fit's. The first
    // round only needs a model that fits, so it solves the largest
    // candidates; a full round follows, and another only where the
    // best-fitting model's correlation differs from the one it was fitted
    // with by 0.02 or more (two models that both meet the curve give nearly
    // the same). A seeded choice starts at the full round.
    for (int round = seeded_ ? 1 : 0; round < kCorrelationRounds; ++round) {
      SolveCandidates(round == 0);
      const Fit& fitting = BestFitting();
      if (!fitting.ok || round + 1 == kCorrelationRounds) break;
      Eigen::MatrixXd rho = AvarCorrelation(Factors(pts_), SampleInterval_s(pts_), TermsOf(fitting));
      const bool settled = round > 0 && (rho - rho_).cwiseAbs().maxCoeff() < 0.02;
      if (settled) break;
      rho_ = std::move(rho);
      points_ = std::make_unique<Points>(pts_, avar_, rho_);
    }
    const Fit chosen = ChooseUnderOverdispersion();
    // A misfit of the best-fitting candidate beyond chance, scaled into
    // every point's chi^2 (the overdispersion), weighs the long taus' few
    // edf as if they shared the short taus' misfit: a term that only they
    // show (the last octaves' rise) is then refused, and the choice lies
    // below the data there. Then the misfit is taken for what it is, a
    // shape no term follows, given to each point as a model error
    // (ModelErrorFloor), and the choice is made again under it.
    if (!chosen.ok || !MisfitBeyondChance(BestFitting()) || !MissesTheEndLow(chosen)) return chosen;
    return ChooseUnderModelError(chosen);
  }

  // The choice made again under a model error of every point. The model
  // error is found with the fits it weighs: from the best-fitting
  // candidate's residuals, the candidates fitted again under it, until it
  // settles (to 10%; at most kFloorRounds). The choice is kept only when
  // it misses fewer taus of the data's own bounds than `chosen` does: on a
  // white record whose fit strays beyond chance, the model error would
  // otherwise free the shortest taus (edf 1e5) to follow the longest, and
  // the white level with them.
  Fit ChooseUnderModelError(const Fit& chosen) {
    const std::string before_note = curve_choice_;
    const int before_misses = Misses(chosen);
    for (int round = 0; round < kFloorRounds && BestFitting().ok; ++round) {
      const double v = ModelErrorFloor(BestFitting());
      if (round > 0 && std::abs(std::sqrt(v) - std::sqrt(floor_var_)) < 0.1 * std::sqrt(floor_var_)) break;
      floor_var_ = v;
      points_ = std::make_unique<Points>(pts_, avar_, rho_, floor_var_);
      SolveCandidates(false);
    }
    curve_choice_.clear();
    const Fit under = ChooseUnderOverdispersion();
    const double floor_var = floor_var_;
    floor_var_ = 0;  // the data's own bounds
    if (Misses(under) >= before_misses) {
      // The candidates as they were, for the notes (Alternative).
      points_ = std::make_unique<Points>(pts_, avar_, rho_);
      SolveCandidates(false);
      ChooseUnderOverdispersion();
      curve_choice_ = before_note;
      return chosen;
    }
    floor_var_ = floor_var;
    if (curve_choice_.empty()) curve_choice_ = ModelErrorNote(under, chosen);
    return under;
  }

  std::string ModelErrorNote(const Fit& under, const Fit& chosen) const {
    char text[240];
    if (SameTerms(under, chosen)) {
      std::snprintf(text, sizeof text,
                    "%s fitted under a model error of %.2g%% in each tau's deviation (the best fit's misfit beyond "
                    "chance)",
                    TermNames(under).c_str(), 50 * std::sqrt(floor_var_));
    } else {
      std::snprintf(text, sizeof text,
                    "%s chosen under a model error of %.2g%% in each tau's deviation (the best fit's misfit beyond "
                    "chance); under the misfit scaled into every tau, %s, below the data at the last taus",
                    TermNames(under).c_str(), 50 * std::sqrt(floor_var_), TermNames(chosen).c_str());
    }
    return text;
  }

  // The choice under the points' current covariance: the best valid score,
  // checked against the curve.
  Fit ChooseUnderOverdispersion() {
    // The overdispersion: chi^2/dof of the candidate that fits best.
    const Fit& fitting = BestFitting();
    overdispersion_ = 1.0;
    if (fitting.ok) overdispersion_ = std::max(1.0, fitting.chi2 / (static_cast<int>(pts_.size()) - fitting.Params()));
    Fit best;
    if (!BestValid(&best)) return BestSingleTerm();
    return MeetingTheCurve(FloorOverMarkov(best));
  }

  // A Gauss-Markov term must show its fall. When the choice holds one, and
  // a candidate with B in its place (flat or cut off at f0; the other
  // power-law terms the same) scores within the term test's threshold of it
  // (a tie within chance), the taus from an octave past the Markov's Allan
  // peak (2 x 1.89 T_c) decide: a Markov there falls as 1/tau, a flicker
  // floor stays. When the data there lie nearer the floor (their chi^2 at
  // each point's own sd, under any model error), B is the choice. The
  // short taus, where the edf is thousands, do not tell a Markov's rise from
  // that of a cut-off floor; the long taus, with their few edf, are the only
  // ones that can, and a tie is where they must be heard.
  Fit FloorOverMarkov(const Fit& best) {
    if (!best.on[kMarkovVar]) return best;
    const double tail_from_s = 2 * kMarkovAllanPeakTauOverTc * std::exp(best.p[kMarkovTc]);
    const double markov_tail = TailChi2(best, tail_from_s);
    const Fit* pick = nullptr;
    for (Fit& f : cands_) {
      if (!f.ok || f.on[kMarkovVar] || !f.on[kB_deg_h] || Score(f) - Score(best) >= kTermTestChi2) continue;
      bool same_others = true;
      for (int k = 0; k < kPowerTerms; ++k) same_others = same_others && (k == kB_deg_h || f.on[k] == best.on[k]);
      if (!same_others || TailChi2(f, tail_from_s) >= markov_tail) continue;
      if (pick && Score(f) >= Score(*pick)) continue;
      if (!f.have_sd) Covariance(pts_, *points_, &f);
      if (Valid(f)) pick = &f;
    }
    if (!pick) return best;
    char text[240];
    std::snprintf(text, sizeof text,
                  "%s chosen over %s (chi2 %.3g against %.3g, within chance): from %.3g s, where a Markov term "
                  "falls, the data stay on the floor (chi2 %.3g against %.3g there)",
                  TermNames(*pick).c_str(), TermNames(best).c_str(), pick->chi2, best.chi2, tail_from_s,
                  TailChi2(*pick, tail_from_s), markov_tail);
    curve_choice_ = text;
    return *pick;
  }

  // The chi^2 of a fit's model at the points from tau_from_s on, each at its
  // own sd of ln avar (sqrt(2/edf), widened by any model error), as if
  // independent: how well the long taus alone follow the model.
  double TailChi2(const Fit& f, double tau_from_s) const {
    double chi2 = 0;
    for (size_t i = 0; i < pts_.size(); ++i) {
      if (pts_[i].tau_s < tau_from_s) continue;
      const double e = points_->target[i] - std::log(ModelAvar(f, pts_[i].tau_s));
      chi2 += e * e / (2.0 / pts_[i].edf + floor_var_);
    }
    return chi2;
  }

  // What the notes say of the choice: the model passed over for the curve's
  // sake, or else another set of terms the data cannot rule out
  // (Alternative; empty when none).
  std::string ChoiceNote(const Fit& chosen) const {
    return curve_choice_.empty() ? Alternative(chosen) : curve_choice_;
  }

  // Another set of terms the data cannot rule out, as text for the notes:
  // "N + B + K fits nearly as well (chi2 19.1 against 25.6)"; empty when
  // none. Either it fits clearly better (chi^2 / c lower by half the test's
  // threshold) yet missed the test (score within it), or it is as simple
  // and scores within 2 of the chosen one. A term that lowers chi^2 by
  // next to nothing is no alternative.
  std::string Alternative(const Fit& chosen) const {
    const Fit* alt = nullptr;
    for (const Fit& f : cands_) {
      if (!f.ok || SameTerms(f, chosen) || !Rival(f, chosen)) continue;
      if (!alt || Score(f) < Score(*alt)) alt = &f;
    }
    if (!alt) return "";
    const std::string terms = TermNames(*alt);
    char text[160];
    std::snprintf(text, sizeof text, "%s fits nearly as well (chi2 %.3g against %.3g; the fewer terms kept)",
                  terms.c_str(), alt->chi2, chosen.chi2);
    return text;
  }

 private:
  static constexpr int kCorrelationRounds = 3;
  static constexpr int kFloorRounds = 3;

  // The candidates solved: the power-law subsets first; each Gauss-Markov
  // candidate then starts from its subset's solution, the Markov term taking
  // the excess over it at its start tau (from cold starts, B and the Markov
  // term share a bump between them and the fit stops in a poor minimum).
  // largest_only: of the Gauss-Markov candidates, only those with three
  // power-law terms. The others are marked not ok.
  void SolveCandidates(bool largest_only) {
    cands_.clear();
    MakeCandidates();
    std::vector<size_t> power, markov, cutoff;
    for (size_t i = 0; i < cands_.size(); ++i) {
      const Fit& c = cands_[i];
      if (c.on[kBCutoff]) {
        if (largest_only) {
          cands_[i].ok = false;  // not solved
        } else {
          cutoff.push_back(i);
        }
      } else if (!c.on[kMarkovVar]) {
        power.push_back(i);
      } else if (!largest_only || c.on[0] + c.on[1] + c.on[2] + c.on[3] + c.on[4] == 3) {
        markov.push_back(i);
      } else {
        cands_[i].ok = false;  // not solved
      }
    }
    SolveAll(power, true);
    std::vector<size_t> worth;
    for (size_t i : markov) {
      if (WarmStart(&cands_[i])) {
        worth.push_back(i);
      } else {
        cands_[i].ok = false;  // not solved
      }
    }
    for (size_t i : cutoff) {
      if (WarmStartCutoff(&cands_[i])) {
        worth.push_back(i);
      } else {
        cands_[i].ok = false;  // not solved
      }
    }
    SolveAll(worth);
  }

  // Whether a fit's chi^2 exceeds the 99% point of chi^2 with its dof.
  bool MisfitBeyondChance(const Fit& f) const {
    const int dof = static_cast<int>(pts_.size()) - f.Params();
    return dof > 0 && f.chi2 > boost::math::quantile(boost::math::chi_squared(dof), 0.99);
  }

  // The variance v of a model error of ln avar, the same at every point and
  // independent between them, under which the fit f (held) has chi^2 = dof.
  // The points' errors are then scatter where the estimate's own is large
  // (the long taus, edf a few) and the model's where it is small (the short
  // taus of a long log, edf 1e5, where a sensor's shape of a few percent
  // outweighs every long-tau point): a chi^2 scaled as a whole would read
  // that shape as scatter at the long taus too and drown their terms.
  double ModelErrorFloor(const Fit& f) const {
    const int n = static_cast<int>(pts_.size());
    Eigen::VectorXd e(n), sd(n);
    for (int i = 0; i < n; ++i) {
      e[i] = points_->target[static_cast<size_t>(i)] - std::log(ModelAvar(f, pts_[static_cast<size_t>(i)].tau_s));
      sd[i] = std::sqrt(2.0 / pts_[static_cast<size_t>(i)].edf);
    }
    const Eigen::MatrixXd cov = sd.asDiagonal() * rho_ * sd.asDiagonal();
    const double dof = n - f.Params();
    auto chi2 = [&](double v) {
      Eigen::MatrixXd c = cov;
      c.diagonal().array() += v;
      return e.dot(c.llt().solve(e));
    };
    double lo = 0, hi = 1;  // ln avar errors of 100% bound it
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      (chi2(mid) > dof ? lo : hi) = mid;
    }
    return hi;
  }

  // The solved candidate of least chi^2/dof (a failed fit when none is ok).
  // A rolled-off B is left out: the points' correlation (AvarCorrelation)
  // knows B's flicker only as flat, so a roll-off's would be stated as flat
  // flicker down to the shortest taus; the correlation, the overdispersion
  // and the model error come from the candidates whose terms it states.
  const Fit& BestFitting() const {
    static const Fit kNone;
    const Fit* best = &kNone;
    double least = INFINITY;
    for (const Fit& f : cands_) {
      const int dof = static_cast<int>(pts_.size()) - f.Params();
      if (f.ok && !f.on[kBCutoff] && dof > 0 && f.chi2 / dof < least) {
        least = f.chi2 / dof;
        best = &f;
      }
    }
    return *best;
  }

  static std::vector<double> Avar(const std::vector<AdevPoint>& pts, double rate_to_deg_h) {
    std::vector<double> avar;
    for (const auto& p : pts) avar.push_back(std::pow(p.adev * rate_to_deg_h, 2));
    return avar;
  }

  // Each power-law term started between the least and the most the points
  // allow it (avar / basis over the taus), bounded at 100 times the most.
  Fit StartFit() const {
    Fit f;
    for (int k = 0; k < kPowerTerms; ++k) {
      double lo = INFINITY, hi = 0;
      for (size_t i = 0; i < pts_.size(); ++i) {
        const double c = avar_[i] / std::pow(pts_[i].tau_s, k - 2);
        lo = std::min(lo, c);
        hi = std::max(hi, c);
      }
      f.p[k] = 0.5 * (std::log(lo) + std::log(hi)) - std::log(2.0);
      f.upper[k] = std::log(100.0 * hi);
      f.on[k] = true;
    }
    f.p[kFilterT] = 0.05 * pts_.front().tau_s;
    f.on[kFilterT] = model_filter_;
    return f;
  }

  void MakeCandidates() {
    for (int mask = 1; mask < (1 << kPowerTerms); ++mask) {
      const int size = __builtin_popcount(mask);
      for (int with_gm = 0; with_gm <= (size <= 3 && pts_.size() >= 6 ? 1 : 0); ++with_gm) {
        // Gauss-Markov starts at every other tau (T_c four times apart; the
        // fit moves it between).
        const size_t first = with_gm ? 2 : 0, last = with_gm ? pts_.size() - 2 : 1;
        for (size_t i = first; i < last; i += with_gm ? 2 : 1) {
          Fit g = start_;
          for (int k = 0; k < kPowerTerms; ++k) g.on[k] = (mask >> k) & 1;
          g.on[kFilterT] = model_filter_ && g.on[kN_deg_rt_h];
          if (with_gm) {
            g.on[kMarkovVar] = g.on[kMarkovTc] = true;
            g.p[kMarkovVar] = std::log(0.5 * avar_[i] / kMarkovAllanPeakShare);
            g.upper[kMarkovVar] = std::log(100.0 * avar_[i]);
            g.p[kMarkovTc] = std::log(pts_[i].tau_s / kMarkovAllanPeakTauOverTc);
          }
          if (!with_gm) power_of_mask_[static_cast<size_t>(mask)] = cands_.size();
          cands_.push_back(g);
        }
      }
      // B rolled off above f0: with at most two other power-law terms and no
      // Markov term, started with half its floor (R = 1.6) at every other tau.
      if (!((mask >> kB_deg_h) & 1) || size > 3 || pts_.size() < 6) continue;
      for (size_t i = 2; i + 2 < pts_.size(); i += 2) {
        Fit g = start_;
        for (int k = 0; k < kPowerTerms; ++k) g.on[k] = (mask >> k) & 1;
        g.on[kFilterT] = model_filter_ && g.on[kN_deg_rt_h];
        g.on[kBCutoff] = true;
        g.p[kBCutoff] = std::log(1.6 / (2 * M_PI * pts_[i].tau_s));
        cands_.push_back(g);
      }
    }
  }

  // g's power-law terms and filter set from the solved power-law candidate
  // of the same terms, which is returned; none when that one failed.
  const Fit* StartFromPowerLaw(Fit* g) const {
    int mask = 0;
    for (int k = 0; k < kPowerTerms; ++k) mask |= g->on[k] ? 1 << k : 0;
    const Fit& base = cands_[power_of_mask_[static_cast<size_t>(mask)]];
    if (!base.ok) return nullptr;
    for (int k = 0; k < kPowerTerms; ++k) g->p[k] = base.p[k];
    g->p[kFilterT] = base.p[kFilterT];
    return &base;
  }

  // A cut-off B candidate started from the solved power-law candidate of
  // its terms (B at that fit's floor). Returns whether it is worth solving:
  // the rise must show as data below that fit's flat floor, by more than two
  // standard deviations of the point, at a tau no longer than twice the
  // start's.
  bool WarmStartCutoff(Fit* g) const {
    const Fit* start = StartFromPowerLaw(g);
    if (!start) return true;
    const Fit& base = *start;
    const double start_tau = 1.6 / (2 * M_PI * std::exp(g->p[kBCutoff]));
    bool below = false;
    for (size_t i = 0; i < pts_.size() && pts_[i].tau_s <= 2 * start_tau; ++i)
      below = below || std::log(ModelAvar(base, pts_[i].tau_s) / avar_[i]) > 2 * std::sqrt(2 / pts_[i].edf);
    return below;
  }

  // A Gauss-Markov candidate started from the solved power-law candidate
  // of its terms, its Markov term at the excess of the data over that fit
  // at the start tau (at least a tenth of the data there). Returns whether
  // the candidate is worth solving: a Markov bump must show as data above
  // the subset's fit, by more than two standard deviations of the point, at
  // the start tau or a neighbour.
  bool WarmStart(Fit* g) const {
    const Fit* start = StartFromPowerLaw(g);
    if (!start) return true;
    const Fit& base = *start;
    const double tau = kMarkovAllanPeakTauOverTc * std::exp(g->p[kMarkovTc]);
    size_t at = 0;  // the point nearest the start tau
    for (size_t i = 1; i < pts_.size(); ++i)
      if (std::abs(std::log(pts_[i].tau_s / tau)) < std::abs(std::log(pts_[at].tau_s / tau))) at = i;
    g->p[kMarkovVar] = std::log(std::max(avar_[at] - ModelAvar(base, tau), 0.1 * avar_[at]) / kMarkovAllanPeakShare);
    bool excess = false;
    for (size_t i = at > 0 ? at - 1 : 0; i <= std::min(at + 1, pts_.size() - 1); ++i)
      excess = excess || std::log(avar_[i] / ModelAvar(base, pts_[i].tau_s)) > 2 * std::sqrt(2 / pts_[i].edf);
    return excess;
  }

  // The candidates fitted on two threads (the choice is made in order
  // afterwards, the same as one thread would make).
  // both_starts: each also from LinearStart, keeping the fit of lower chi^2.
  void SolveAll(const std::vector<size_t>& which, bool both_starts = false) {
    RunTasks(which.size(), 2, [&](size_t k) {
      Fit& c = cands_[which[k]];
      const Fit from_linear = both_starts ? Solve(pts_, *points_, LinearStart(pts_, avar_, c)) : Fit{};
      c = Solve(pts_, *points_, c);
      if (from_linear.ok && (!c.ok || from_linear.chi2 < c.chi2)) c = from_linear;
    });
  }

  // A candidate whose every term is `sigmas` from zero and, when asked,
  // stands out of the scatter somewhere.
  bool Valid(const Fit& fit, double sigmas = 2.0, bool visible = true) const {
    if (!fit.ok) return false;
    // A Gauss-Markov term at the edge of the fitted taus is not resolved. At
    // the short end (T_c within two octaves of the shortest tau) it is white
    // noise plus a shape of the first octaves, the very place a sensor's
    // filter leaves its mark; at the long end (its Allan peak, 1.89 T_c, in
    // the last octave) an unfinished rise.
    if (fit.on[kMarkovVar]) {
      const double tc = std::exp(fit.p[kMarkovTc]);
      if (tc < 4 * pts_.front().tau_s || kMarkovAllanPeakTauOverTc * tc > pts_.back().tau_s / 2) return false;
    }
    // B's roll-off is resolved when its rise lies inside the fitted taus
    // (Clamp's bounds, not at them: there the flat B or no B at all says the
    // same with fewer parameters), and its sigma is finite.
    if (fit.on[kBCutoff]) {
      const double t_min = 1.0 / (2 * M_PI * std::exp(fit.p[kBCutoff]));
      if (t_min < 0.5 * pts_[1].tau_s * 1.01 || 5 * t_min > pts_[pts_.size() - 3].tau_s * 0.99) return false;
      if (!(fit.sd[kBCutoff] > 0) || !std::isfinite(fit.sd[kBCutoff])) return false;
    }
    for (int k = 0; k <= kMarkovVar; ++k) {
      if (!fit.on[k]) continue;
      if (!(fit.sd[k] > 0) || sigmas * std::sqrt(overdispersion_) * fit.sd[k] > 1.0) return false;
      if (visible && MaxVisibility(fit, k, pts_) < 1) return false;  // must stand out of the scatter somewhere
    }
    return true;
  }
  double Score(const Fit& fit) const { return fit.chi2 / overdispersion_ + kTermTestChi2 * fit.Params(); }
  bool Rival(const Fit& f, const Fit& chosen) const {
    const double gap = Score(f) - Score(chosen);
    const bool better = (chosen.chi2 - f.chi2) / overdispersion_ >= 0.5 * kTermTestChi2 && gap < kTermTestChi2;
    const bool as_simple = f.Params() <= chosen.Params() && gap < 2.0;
    return better || as_simple;
  }
  static bool SameTerms(const Fit& a, const Fit& b) {
    for (int k = 0; k <= kMarkovVar; ++k)
      if (a.on[k] != b.on[k]) return false;
    return a.on[kBCutoff] == b.on[kBCutoff];
  }

  // Whether a fit's model misses point i (beyond twice its 68% bound,
  // Missed): -1 below the data, +1 above, 0 not.
  // Under a model error (ModelErrorVar), each side's ln half-width is
  // widened by it (in quadrature; half of ln avar's).
  int MissAt(const Fit& f, size_t i) const {
    const double model = std::sqrt(ModelAvar(f, pts_[i].tau_s)), data = std::sqrt(avar_[i]);
    auto widen = [&](double bound) {
      const double ln_half = std::log(bound / data);
      return data * std::exp(std::copysign(std::sqrt(ln_half * ln_half + 0.25 * floor_var_), ln_half));
    };
    if (!Missed(model, data, widen(pts_[i].adev_lo * rate_to_deg_h_), widen(pts_[i].adev_hi * rate_to_deg_h_))) return 0;
    return model < data ? -1 : 1;
  }
  int Misses(const Fit& f) const {
    int n = 0;
    for (size_t i = 0; i < pts_.size(); ++i) n += MissAt(f, i) != 0;
    return n;
  }
  // Whether the model falls below the data beyond their bounds at one of
  // the last two taus: the mark of a rise it leaves out.
  bool MissesTheEndLow(const Fit& f) const {
    for (size_t i = pts_.size() >= 2 ? pts_.size() - 2 : 0; i < pts_.size(); ++i)
      if (MissAt(f, i) < 0) return true;
    return false;
  }

  // The score's choice, checked against the curve. Two rules:
  //  - A model that misses two or more points, one of them below the data
  //    at the last two taus, gives way to the same with K or R added when
  //    that misses at most one and passes the 5% test (chi2 lower by 3.84;
  //    the 1% test alone leaves out a rise of the last octaves, where the
  //    edf is few). One missed point stays scatter, as a flicker record's
  //    last point often is; a hump in the middle is no rise. Its terms need
  //    be 1 sigma from zero.
  //  - A model that misses three or more points gives way to one that fits
  //    better (lower chi2) and misses at most half as many: under a large
  //    overdispersion the penalty per parameter outweighs a misfit that
  //    sits at half the curve.
  // The pick misses fewest, then scores least.
  static constexpr double kRiseChi2 = 3.841458820694124;  // chi-square(1) quantile at 0.95
  Fit MeetingTheCurve(const Fit& best) {
    const int misses = Misses(best);
    const bool end_low = MissesTheEndLow(best);
    const Fit* pick = nullptr;
    int pick_misses = misses;
    for (Fit& f : cands_) {
      if (!f.ok || SameTerms(f, best)) continue;
      const int f_misses = Misses(f);
      const bool fits_rise = misses >= 2 && f_misses <= 1 && end_low && AddsOnlyRise(best, f) &&
                             (best.chi2 - f.chi2) / overdispersion_ >= kRiseChi2;
      const bool meets = misses >= 3 && 2 * f_misses <= misses && f.chi2 < best.chi2;
      if (!fits_rise && !meets) continue;
      if (pick && (f_misses > pick_misses || (f_misses == pick_misses && Score(f) >= Score(*pick)))) continue;
      if (!f.have_sd) Covariance(pts_, *points_, &f);
      // The rise is in the last octaves, whose edf is few: there its term
      // cannot stand out of one point's scatter, only of theirs together
      // (the chi2 it gains), and 1 sigma from zero is asked of it.
      if (fits_rise ? Valid(f, 1.0, false) : Valid(f)) {
        pick = &f;
        pick_misses = f_misses;
      }
    }
    if (!pick) return best;
    char text[200];
    std::snprintf(text, sizeof text, "%s chosen over %s (chi2 %.3g against %.3g), which misses %d tau%s against %d",
                  TermNames(*pick).c_str(), TermNames(best).c_str(), pick->chi2, best.chi2, misses,
                  misses == 1 ? "" : "s", pick_misses);
    curve_choice_ = text;
    return *pick;
  }

  // Whether `more` is `base` with a rate random walk or a rate ramp added:
  // the terms of the last octaves' rise.
  static bool AddsOnlyRise(const Fit& base, const Fit& more) {
    if (base.on[kBCutoff] != more.on[kBCutoff]) return false;
    bool added = false;
    for (int k = 0; k <= kMarkovVar; ++k) {
      if (base.on[k] && !more.on[k]) return false;
      if (!base.on[k] && more.on[k]) {
        if (k != kK_deg_h_rt_h && k != kR_deg_h2) return false;
        added = true;
      }
    }
    return added;
  }

  static std::string TermNames(const Fit& f) {
    static const char* kShort[] = {"Q", "N", "B", "K", "R", "Gauss-Markov"};
    std::string terms;
    for (int k = 0; k <= kMarkovVar; ++k)
      if (f.on[k]) terms += (terms.empty() ? "" : " + ") + std::string(kShort[k]) + (k == kB_deg_h && f.on[kBCutoff] ? " rolled off at f0" : "");
    return terms;
  }

  // The valid candidate of least score among the solved ones: the best
  // score first, the first valid one wins (sigmas are only computed here:
  // most candidates never need them). Equal scores keep the candidates'
  // order. (Preferring a candidate that meets every point would chase the
  // long taus' scatter: a flicker record often puts its last point beyond
  // twice its 68% bound, and the truth misses it too.)
  bool BestValid(Fit* best) {
    std::vector<size_t> by_score(cands_.size());
    for (size_t i = 0; i < by_score.size(); ++i) by_score[i] = i;
    std::stable_sort(by_score.begin(), by_score.end(),
                     [&](size_t a, size_t b) { return Score(cands_[a]) < Score(cands_[b]); });
    for (size_t i : by_score) {
      Fit& fit = cands_[i];
      if (!fit.ok) continue;
      Covariance(pts_, *points_, &fit);
      if (Valid(fit)) {
        *best = fit;
        return true;
      }
    }
    return false;
  }

  Fit BestSingleTerm() {
    Fit best;
    bool have = false;
    for (int k = 0; k < kPowerTerms; ++k) {
      Fit g = start_;
      for (int j = 0; j < kPowerTerms; ++j) g.on[j] = j == k;
      g.on[kFilterT] = model_filter_ && g.on[kN_deg_rt_h];
      Fit fit = Solve(pts_, *points_, g);
      Covariance(pts_, *points_, &fit);
      if (fit.ok && (!have || fit.chi2 < best.chi2)) {
        best = fit;
        have = true;
      }
    }
    return best;
  }

  const std::vector<AdevPoint>& pts_;
  const double rate_to_deg_h_;
  const std::vector<double> avar_;
  std::string curve_choice_;
  const bool model_filter_;
  const Fit start_;
  const bool seeded_;
  Eigen::MatrixXd rho_;
  std::unique_ptr<Points> points_;
  double overdispersion_ = 1.0;
  double floor_var_ = 0;
  std::vector<Fit> cands_;
  std::array<size_t, 1 << kPowerTerms> power_of_mask_{};
};

// The chosen fit's terms in file units (calib/noise.h), each with its sigma
// and the taus where it is visible (MaxVisibility).
void ToTermEstimates(const Fit& best, const std::vector<AdevPoint>& pts, NoiseFitResult* out) {
  for (int k = 0; k <= kMarkovVar; ++k) {
    if (!best.on[k]) continue;
    Estimate& e = out->terms[k];
    e.undetermined = false;
    e.value = k < kPowerTerms ? TermValueFromAvarCoefficient(static_cast<NoiseIndex>(k), std::exp(best.p[k]))
                              : std::sqrt(std::exp(best.p[kMarkovVar]));
    // The value goes as the square root of the coefficient.
    e.sigma = 0.5 * best.sd[k] * e.value;
    double lo = INFINITY, hi = 0;
    for (const auto& p : pts) {  // where it is visible (MaxVisibility)
      if (TermAvar(best, k, p.tau_s) >= 2 * std::sqrt(2 / p.edf) * ModelAvar(best, p.tau_s)) {
        lo = std::min(lo, p.tau_s);
        hi = std::max(hi, p.tau_s);
      }
    }
    if (hi > 0) e.tau_range_s = std::array<double, 2>{lo, hi};
  }
  if (best.on[kFilterT] && best.on[kN_deg_rt_h]) {
    out->filter_T_s = best.p[kFilterT];
    out->filter_T_sigma = best.sd[kFilterT];
  }
  if (best.on[kBCutoff] && best.on[kB_deg_h]) {
    out->B_cutoff_f0_Hz = std::exp(best.p[kBCutoff]);
    out->B_cutoff_f0_sigma = best.sd[kBCutoff] * *out->B_cutoff_f0_Hz;
  }
  if (best.on[kMarkovVar]) {
    Estimate& t = out->terms[kMarkovTau_s];
    t.undetermined = false;
    t.value = std::exp(best.p[kMarkovTc]);
    t.sigma = best.sd[kMarkovTc] * t.value;
    t.tau_range_s = out->terms[kMarkovSigma_deg_h].tau_range_s;
  }
}

// The Annex C slope line of `target` (-1/2 for N, +1/2 for K): the longest
// run of consecutive points whose local slopes (point to next point) all lie
// within kSlopeTolerance of it, at least one octave; its level is the
// edf-weighted mean of ln(adev tau^-target) over the run, with the standard
// deviation of that mean under the points' correlation rho (each ln adev of
// standard deviation sqrt(1/(2 edf))).
constexpr double kSlopeTolerance = 0.15;
struct SlopeLine {
  double level = 0, ln_sigma = 0;  // ln of adev tau^-target, deg/h units
  std::array<double, 2> taus_s{};
};
std::optional<SlopeLine> ReadSlopeLine(const std::vector<AdevPoint>& pts, double rate_to_deg_h, double target,
                                       const Eigen::MatrixXd& rho) {
  auto near = [&](size_t i) {
    const double s = std::log(pts[i + 1].adev / pts[i].adev) / std::log(pts[i + 1].tau_s / pts[i].tau_s);
    return std::isfinite(s) && std::abs(s - target) < kSlopeTolerance;
  };
  size_t best_begin = 0, best_len = 0;
  for (size_t i = 0; i + 1 < pts.size();) {
    if (!near(i)) {
      ++i;
      continue;
    }
    size_t j = i;
    while (j + 1 < pts.size() && near(j)) ++j;  // points i..j
    if (j - i > best_len) {
      best_begin = i;
      best_len = j - i;
    }
    i = j;
  }
  if (best_len == 0) return std::nullopt;
  SlopeLine line;
  double sum = 0, edf = 0;
  for (size_t i = best_begin; i <= best_begin + best_len; ++i) {
    sum += pts[i].edf * std::log(pts[i].adev * rate_to_deg_h * std::pow(pts[i].tau_s, -target));
    edf += pts[i].edf;
  }
  line.level = sum / edf;
  double var = 0;
  for (size_t i = best_begin; i <= best_begin + best_len; ++i)
    for (size_t j = best_begin; j <= best_begin + best_len; ++j)
      var += pts[i].edf * pts[j].edf * rho(static_cast<int>(i), static_cast<int>(j)) * std::sqrt(0.25 / (pts[i].edf * pts[j].edf));
  line.ln_sigma = std::sqrt(var) / edf;
  line.taus_s = {pts[best_begin].tau_s, pts[best_begin + best_len].tau_s};
  return line;
}

// Annex C read-outs: N and K from their slope lines, B from the minimum / 0.664.
void AnnexCReadOuts(const std::vector<AdevPoint>& pts, double rate_to_deg_h, const Eigen::MatrixXd& rho,
                    NoiseFitResult* out) {
  out->B_floor_deg_h = INFINITY;
  for (const AdevPoint& p : pts) {
    const double a = p.adev * rate_to_deg_h;
    if (a / 0.664 < out->B_floor_deg_h) {
      out->B_upper_bound_deg_h = p.adev_hi * rate_to_deg_h / 0.664;
      const double hi_k2 = AdevUpperAtK(p, 2.0);
      out->B_upper_bound_k2_deg_h = hi_k2 > 0 ? std::optional<double>(hi_k2 * rate_to_deg_h / 0.664) : std::nullopt;
    }
    out->B_floor_deg_h = std::min(out->B_floor_deg_h, a / 0.664);
  }
  // The line's level, squared, is the term's Allan-variance coefficient; the
  // value goes as the level, so its relative sigma is the level's.
  if (const auto n = ReadSlopeLine(pts, rate_to_deg_h, -0.5, rho)) {
    out->N_slope_deg_rt_h = TermValueFromAvarCoefficient(kN_deg_rt_h, std::exp(2.0 * n->level));
    out->N_slope_sigma = *out->N_slope_deg_rt_h * n->ln_sigma;
    out->N_slope_taus_s = n->taus_s;
  }
  if (const auto k = ReadSlopeLine(pts, rate_to_deg_h, 0.5, rho)) {
    out->K_slope_deg_h_rt_h = TermValueFromAvarCoefficient(kK_deg_h_rt_h, std::exp(2.0 * k->level));
    out->K_slope_sigma = *out->K_slope_deg_h_rt_h * k->ln_sigma;
    out->K_slope_taus_s = k->taus_s;
  }
}

}  // namespace

namespace {

// ln of a point's deviation, and its standard deviation (sqrt(1/(2 edf)):
// half that of ln avar).
double LnSd(const AdevPoint& p) { return std::sqrt(0.5 / p.edf); }

// The sensor-filter region (NoiseFitOptions): whether the shortest point
// (sorted by tau) lies below the white line through the next three (the
// filter is there), and how many of the shortest lie more than
// kFilterCutLn below it (left out). Past those, the filter's mark is
// fitted (FilterDeficit), which holds to a few 0.1% for a first-order
// low-pass there and exactly for a moving average.
constexpr double kFilterCutLn = 0.05;
struct FilterRegion {
  bool detected = false;
  size_t cut = 0;
};
FilterRegion FindFilterRegion(const std::vector<AdevPoint>& pts) {
  FilterRegion region;
  size_t s = 0;
  double previous = -INFINITY;  // no gap before the first point
  bool fading = false;
  while (s + 4 <= pts.size() && s < pts.size() / 2) {
    // ln N of the line: edf-weighted mean of ln(adev sqrt(tau)) over s+1..s+3.
    double sum = 0, weight = 0;
    for (size_t i = s + 1; i <= s + 3; ++i) {
      sum += pts[i].edf * std::log(pts[i].adev * std::sqrt(pts[i].tau_s));
      weight += pts[i].edf;
    }
    const double line = sum / weight - 0.5 * std::log(pts[s].tau_s);
    const double below = line - std::log(pts[s].adev);
    if (!(below > std::max(3.0 * LnSd(pts[s]), 0.03))) break;
    // Once a filter's mark fades with tau (after the first octaves, where
    // the line above is filtered too), a gap that stops shrinking is the
    // line lifted by flicker above it, not the filter.
    if (fading && below > 0.9 * previous) break;
    fading = fading || below < previous;
    previous = below;
    region.detected = true;
    if (below > kFilterCutLn) region.cut = s + 1;
    ++s;
  }
  return region;
}

// The leading points before a wrong-way bend. The log-log slope of any sum
// of power-law terms never falls as tau grows (ln of a sum of exponentials
// in ln tau is convex), so where the slope between the first octaves drops
// by more than kBendSlope (and three of its standard deviations), those
// taus carry something no term describes: duplicated or held samples, a
// decimating filter's corner (flat from tau0 to 2 tau0, then slope -1). The
// points up to the bend's corner are left out. Only among the first four
// octaves: later, a Gauss-Markov bump bends the curve the same way.
constexpr double kBendSlope = 0.3;
size_t LeadingBendCut(const std::vector<AdevPoint>& pts) {
  size_t cut = 0;
  for (size_t i = 1; i + 1 < pts.size() && i <= 3 && i + 1 < pts.size() / 2; ++i) {
    const double o1 = std::log(pts[i].tau_s / pts[i - 1].tau_s), o2 = std::log(pts[i + 1].tau_s / pts[i].tau_s);
    const double before = std::log(pts[i].adev / pts[i - 1].adev) / o1;
    const double after = std::log(pts[i + 1].adev / pts[i].adev) / o2;
    const double sd = std::sqrt(std::pow(LnSd(pts[i - 1]) / o1, 2) + std::pow(LnSd(pts[i]) * (1 / o1 + 1 / o2), 2) +
                                std::pow(LnSd(pts[i + 1]) / o2, 2));
    if (before - after > std::max(kBendSlope, 3.0 * sd)) cut = i + 1;
  }
  return cut;
}

// The points the terms are fitted to, why the shorter ones are left out,
// and whether the filter's mark is to be fitted.
std::vector<AdevPoint> FittedPoints(const std::vector<AdevPoint>& adev, const NoiseFitOptions& options,
                                    std::string* why, bool* model_filter) {
  std::vector<AdevPoint> pts = FitPoints(adev);
  size_t cut = 0;
  char text[400];
  if (options.tau_min_s) {
    while (cut < pts.size() && pts[cut].tau_s < *options.tau_min_s * (1 - 1e-9)) ++cut;
    if (cut) std::snprintf(text, sizeof text, "taus below %g s left out (--tau-min)", *options.tau_min_s);
  } else if (options.detect_bandwidth) {
    const size_t bend = LeadingBendCut(pts);
    const std::vector<AdevPoint> rest(pts.begin() + static_cast<std::ptrdiff_t>(bend), pts.end());
    const FilterRegion region = FindFilterRegion(rest);
    cut = bend + region.cut;
    *model_filter = region.detected;
    if (region.cut)
      std::snprintf(text, sizeof text,
                    "taus up to %g s left out: %smore than 5%% below the white-noise line of the octaves above them "
                    "(the sensor's own low-pass filtering or decimation; --tau-min overrides)",
                    pts[cut - 1].tau_s, bend ? "the curve bends there as no sum of noise terms can, then " : "");
    else if (bend)
      std::snprintf(text, sizeof text,
                    "taus up to %g s left out: the curve bends there as no sum of noise terms can (its slope falls: "
                    "duplicated or held samples, or a decimating filter; --tau-min overrides)",
                    pts[cut - 1].tau_s);
  }
  if (cut) *why = text;
  pts.erase(pts.begin(), pts.begin() + static_cast<std::ptrdiff_t>(cut));
  return pts;
}

// Each power-law term alone under the upper bound of every point.
void UpperBounds(const std::vector<AdevPoint>& pts, double rate_to_deg_h, NoiseFitResult* out) {
  for (int k = 0; k < kPowerLawTerms; ++k) {
    const NoiseIndex term = static_cast<NoiseIndex>(k);
    bool every_k2 = true;
    for (const AdevPoint& p : pts) {
      // The white term's line bends under a fitted sensor filter (FilterDeficit).
      const double bend = term == kN_deg_rt_h && out->filter_T_s ? 1.0 - *out->filter_T_s / p.tau_s : 1.0;
      auto value = [&](double adev) {
        const double hi = adev * rate_to_deg_h;
        return TermValueFromAvarCoefficient(term, hi * hi / std::pow(p.tau_s, AvarTauPower(term)) / bend);
      };
      const double v = value(p.adev_hi);
      if (!out->upper_bounds[k] || v < *out->upper_bounds[k]) out->upper_bounds[k] = v;
      const double hi_k2 = AdevUpperAtK(p, 2.0);
      every_k2 = every_k2 && hi_k2 > 0;
      if (hi_k2 > 0 && (!out->upper_bounds_k2[k] || value(hi_k2) < *out->upper_bounds_k2[k]))
        out->upper_bounds_k2[k] = value(hi_k2);
    }
    if (!every_k2) out->upper_bounds_k2[k].reset();  // a point without an edf: no bound at k = 2
  }
}

// The white line's test stops where a filter's mark falls under 5% (or 3%
// and three standard deviations, without a filter); the model fitted to
// the points above the shortest remaining one (with any flicker the line
// could not know of, and the filter's mark) then judges it: while it lies
// below that model by more than three of its standard deviations and 1%,
// it goes too (at most two more).
Fit DropFilteredPoints(double rate_to_deg_h, bool model_filter, Fit best, Eigen::MatrixXd rho,
                       std::vector<AdevPoint>* pts, NoiseFitResult* out) {
  for (int drop = 0; drop < 2 && pts->size() > 6; ++drop) {
    // Judged by the model of the points above it, which it did not pull. A
    // point above the model it pulled would lie higher still over the
    // model without it: no need to fit that one.
    const AdevPoint first = pts->front();
    if (std::log(first.adev * rate_to_deg_h) >= 0.5 * std::log(ModelAvar(best, first.tau_s))) break;
    const std::vector<AdevPoint> rest(pts->begin() + 1, pts->end());
    const Eigen::MatrixXd seed = rho.bottomRightCorner(rho.rows() - 1, rho.cols() - 1);
    TermSelector selector(rest, rate_to_deg_h, model_filter, &seed);
    const Fit without = selector.Choose();
    const double below = 0.5 * std::log(ModelAvar(without, first.tau_s)) - std::log(first.adev * rate_to_deg_h);
    if (!(below > std::max(3.0 * LnSd(first), 0.01))) break;
    *pts = rest;
    best = without;
    rho = selector.Correlation();
    out->alternative = selector.ChoiceNote(without);
    char text[240];
    std::snprintf(text, sizeof text,
                  "taus up to %g s left out: below the white-noise line of the octaves above them or below the "
                  "fitted model (the sensor's own low-pass filtering or decimation; --tau-min overrides)",
                  first.tau_s);
    out->excluded_why = text;
  }
  out->points = static_cast<int>(pts->size());
  out->fitted_tau_range_s = {pts->front().tau_s, pts->back().tau_s};
  return best;
}

}  // namespace

NoiseFitResult FitNoiseTerms(const std::vector<AdevPoint>& adev, double rate_to_deg_h, const NoiseFitOptions& options) {
  NoiseFitResult out;
  bool model_filter = false;
  std::vector<AdevPoint> pts = FittedPoints(adev, options, &out.excluded_why, &model_filter);
  out.points = static_cast<int>(pts.size());
  if (!pts.empty()) out.fitted_tau_range_s = {pts.front().tau_s, pts.back().tau_s};
  if (pts.size() < 2) return out;
  TermSelector selector(pts, rate_to_deg_h, model_filter);
  Fit best = selector.Choose();
  out.alternative = selector.ChoiceNote(best);
  // Where the filter's mark is fitted, the points past the cut are its to
  // explain: dropping those below the model of the points above them would
  // choose the realizations whose mark looks smallest, and bias N.
  if (options.detect_bandwidth && !options.tau_min_s && !model_filter)
    best = DropFilteredPoints(rate_to_deg_h, model_filter, best, selector.Correlation(), &pts, &out);
  out.chi2 = best.chi2;
  ToTermEstimates(best, pts, &out);
  // The read-outs' sigmas under the chosen model's correlation.
  AnnexCReadOuts(pts, rate_to_deg_h, AvarCorrelation(Factors(pts), SampleInterval_s(pts), TermsOf(best)), &out);
  UpperBounds(pts, rate_to_deg_h, &out);
  return out;
}

namespace {

// The chance, over a whole curve, that a model which is the truth misses one
// of its taus, by the Bonferroni bound below. A tenth of the 1% a run may
// have: a triad's or an IMU's run holds three curves, and the equivalent
// chi-square of an overlapping estimate (matched in mean and variance) is
// thinner in the far tail than the estimate (bench/warning_rates.cpp
// measures the rates per shipped plan, docs/fit.md).
constexpr double kCurveFalseAlarm = 0.001;

// Whether the data's deviation is further from the model's than chance
// allows at one of `taus` points: under the model, edf (data/model)^2 is
// chi-square with the point's edf, and the point is missed when its
// two-sided tail lies below kCurveFalseAlarm / taus (Bonferroni over the
// curve's taus, which are positively correlated). Without an edf (a curve given as a table without
// one), beyond the same normal quantile's multiple of its 68% half-width.
bool MissedAtCurveLevel(double edf, double model, double data, double lo, double hi, int taus) {
  if (!std::isfinite(model) || !(data > 0)) return false;
  if (!(model > 0)) return true;
  const double tail = kCurveFalseAlarm / std::max(1, taus) / 2;
  if (!(edf > 0)) {
    const double k = boost::math::quantile(boost::math::complement(boost::math::normal(), tail));
    return model < data - k * (data - lo) || model > data + k * (hi - data);
  }
  const boost::math::chi_squared chi2(edf);
  const double x = edf * (data / model) * (data / model);
  return boost::math::cdf(chi2, x) < tail || boost::math::cdf(boost::math::complement(chi2, x)) < tail;
}

// The noise type (allan.h's alpha) of the model's largest term at tau: a
// Gauss-Markov term is a random walk well below its correlation time and
// white above it, a ramp is taken as a random walk.
int ModelAlpha(const NoiseFitResult& fit, double tau_s) {
  static constexpr int kAlphaOfTerm[kPowerLawTerms] = {2, 0, -1, -2, -2};  // Q, N, B, K, R
  int alpha = 0;
  double largest = 0;
  for (int k = 0; k < kPowerLawTerms; ++k) {
    const double v = fit.terms[k].undetermined ? 0.0 : TermAvar_deg_h2(fit, k, tau_s);
    if (v > largest) largest = v, alpha = kAlphaOfTerm[k];
  }
  const Estimate& tc = fit.terms[kMarkovTau_s];
  if (!fit.terms[kMarkovSigma_deg_h].undetermined && TermAvar_deg_h2(fit, kMarkovSigma_deg_h, tau_s) > largest)
    alpha = tau_s < tc.value ? -2 : 0;
  return alpha;
}

// The edf a point would have if the model were the truth, where that is
// the fewer: the data's own identification of the type can take a chance
// dip of a white curve for a phase noise and give it ten times the edf; a
// check against the model rests on the model's type.
double EdfUnderModel(const AdevPoint& p, const NoiseFitResult& fit) {
  if (!(p.edf > 0) || p.m < 1 || p.clusters < 1) return p.edf;
  return std::min(p.edf, std::max(1.0, GreenhallEdf(ModelAlpha(fit, p.tau_s), p.m, p.clusters + 2 * p.m)));
}

}  // namespace

NoiseModelCheck CheckNoiseModel(const std::vector<AdevPoint>& adev, double rate_to_deg_h, const NoiseFitResult& fit) {
  NoiseModelCheck c;
  int terms = 0;
  for (const Estimate& e : fit.terms) terms += e.undetermined ? 0 : 1;
  if (fit.points > terms && terms > 0) c.chi2_per_dof = fit.chi2 / (fit.points - terms);
  int fitted_taus = 0;
  for (const AdevPoint& p : adev) fitted_taus += p.tau_s >= fit.fitted_tau_range_s[0] * (1 - 1e-9) ? 1 : 0;
  for (const AdevPoint& p : adev) {
    TauCheck t;
    t.tau_s = p.tau_s;
    t.data_deg_h = p.adev * rate_to_deg_h;
    t.fitted = p.tau_s >= fit.fitted_tau_range_s[0] * (1 - 1e-9);
    // A fitted filter's mark holds past the fitted taus only.
    t.model_deg_h = t.fitted || !fit.filter_T_s ? std::sqrt(ModelAvar_deg_h2(fit, p.tau_s)) : NAN;
    const double lo = p.adev_lo * rate_to_deg_h, hi = p.adev_hi * rate_to_deg_h;
    t.inside = t.model_deg_h >= lo && t.model_deg_h <= hi;
    t.missed = MissedAtCurveLevel(EdfUnderModel(p, fit), t.model_deg_h, t.data_deg_h, lo, hi, fitted_taus);
    // The sensor-filter region is left out of the fit, and out of its check.
    c.outside += t.inside || !t.fitted ? 0 : 1;
    c.missed += t.missed && t.fitted ? 1 : 0;
    c.taus.push_back(t);
  }
  return c;
}

std::string NoiseModelCheck::MissedText() const {
  std::string out;
  char b[96];
  for (const TauCheck& t : taus) {
    if (!t.missed || !t.fitted) continue;
    std::snprintf(b, sizeof b, "%s%.4g s (model/data %.3g)", out.empty() ? "" : ", ", t.tau_s, t.Ratio());
    out += b;
  }
  return out;
}

NoiseTerms DetectedTerms(const NoiseFitResult& fit) {
  NoiseTerms t;
  for (int k = 0; k < kNoiseSize; ++k)
    if (!fit.terms[k].undetermined) t.value[k] = fit.terms[k].value;
  return t;
}

double TermAvar_deg_h2(const NoiseFitResult& fit, int term, double tau) {
  const double avar = TermAvar_deg_h2(DetectedTerms(fit), static_cast<NoiseIndex>(term), tau);
  return term == kB_deg_h && fit.B_cutoff_f0_Hz ? avar * FlickerRolloffShare(*fit.B_cutoff_f0_Hz, tau) : avar;
}

double ModelAvar_deg_h2(const NoiseFitResult& fit, double tau) {
  const NoiseTerms terms = DetectedTerms(fit);
  const double filter = fit.filter_T_s ? FilterDeficit(TermAvar_deg_h2(terms, kN_deg_rt_h, tau), *fit.filter_T_s, tau) : 0.0;
  const double cut = fit.B_cutoff_f0_Hz
                         ? TermAvar_deg_h2(terms, kB_deg_h, tau) * (1.0 - FlickerRolloffShare(*fit.B_cutoff_f0_Hz, tau))
                         : 0.0;
  return NoiseAvar_deg_h2(terms, tau) - filter - cut;
}

std::string FittedRangeText(const NoiseFitResult& fit) {
  char text[96];
  std::snprintf(text, sizeof text, "terms fitted over taus %.4g to %.4g s", fit.fitted_tau_range_s[0],
                fit.fitted_tau_range_s[1]);
  std::string out = text + (fit.excluded_why.empty() ? std::string() : " (" + fit.excluded_why + ")");
  if (fit.filter_T_s) {
    std::snprintf(text, sizeof text, "; the sensor filter's mark on the white term fitted: T_f %.3g s", *fit.filter_T_s);
    out += text;
  }
  return out;
}

void ApplyNoiseFit(const NoiseFitResult& fit, const std::string& given_source, Spec* spec) {
  const std::string source = given_source + "; " + FittedRangeText(fit);
  for (int k = 0; k < kNoiseSize; ++k) {
    Estimate e = fit.terms[k];
    e.note = e.undetermined ? "not shown by the data (" + source + ")" : source;
    if (k == kB_deg_h && !e.undetermined && fit.B_cutoff_f0_Hz) {
      char text[200];
      std::snprintf(text, sizeof text,
                    "; the floor's rise fitted as B's roll-off (flicker 1/f below f0, 1/f^2 above): f0 %.3g +- %.2g "
                    "Hz, the floor 0.664 B three quarters reached at %.3g s",
                    *fit.B_cutoff_f0_Hz, fit.B_cutoff_f0_sigma.value_or(0.0), 5.0 / (2 * M_PI * *fit.B_cutoff_f0_Hz));
      e.note += text;
    }
    if (e.undetermined) e.value = 0;
    if (e.undetermined && k == kB_deg_h) e.upper_bound = fit.B_upper_bound_deg_h, e.upper_bound_k2 = fit.B_upper_bound_k2_deg_h;
    if (e.undetermined && k < kPowerLawTerms && k != kB_deg_h)
      e.upper_bound = fit.upper_bounds[k], e.upper_bound_k2 = fit.upper_bounds_k2[k];
    spec->noise[k] = e;
  }
}

}  // namespace gyrocal
