// allan_term_fit.cpp: one set of noise terms fitted to ln of an Allan
// variance (allan_term_fit.h): the points' whitening, the parameters'
// bounds, the bounded solve and its sigmas, the start from the points, and
// the fitted model's Allan variance.
#include "estimators/allan_term_fit.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <type_traits>

#include "estimators/small_least_squares.h"

namespace gyrocal::noise_fit_detail {

namespace {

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

}  // namespace

Points::Points(const std::vector<AdevPoint>& pts, const std::vector<double>& avar, const Eigen::MatrixXd& rho,
               double floor_var) {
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
double ModelAvar(const Fit& f, double tau) { return ModelOf(f.p.data(), f.on).At(tau); }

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

double SampleInterval_s(const std::vector<AdevPoint>& pts) {
  return pts.front().m > 0 ? pts.front().tau_s / static_cast<double>(pts.front().m) : pts.front().tau_s;
}
std::vector<int64_t> Factors(const std::vector<AdevPoint>& pts) {
  std::vector<int64_t> ms;
  for (const AdevPoint& p : pts) ms.push_back(std::max<int64_t>(1, std::llround(p.tau_s / SampleInterval_s(pts))));
  return ms;
}

double MaxVisibility(const Fit& f, int k, const std::vector<AdevPoint>& pts) {
  double best = 0;
  for (const auto& p : pts)
    best = std::max(best, TermAvar(f, k, p.tau_s) / ModelAvar(f, p.tau_s) / (2 * std::sqrt(2 / p.edf)));
  return best;
}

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

}  // namespace gyrocal::noise_fit_detail
