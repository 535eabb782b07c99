#include "estimators/allan_covariance.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "calib/parallel.h"

namespace gyrocal {

namespace {

// The phase's generalized covariance shapes, lag h in samples (see the header).
enum Shape { kWhitePhase, kWhiteRate, kFlicker, kWalk, kMarkov, kShapes };
constexpr std::array<NoiseIndex, kShapes> kTermOf{kQ_arcsec, kN_deg_rt_h, kB_deg_h, kK_deg_h_rt_h, kMarkovSigma_deg_h};

// Without the white phase's delta, which only integer lags see (LagSum adds it).
inline double SmoothShape(Shape s, double h, double markov_T) {
  const double a = std::abs(h);
  switch (s) {
    case kWhiteRate: return -a;
    case kFlicker: return a > 0 ? h * h * std::log(a) : 0.0;
    case kWalk: return a * a * a - a;  // a sampled walk summed twice; -a its discreteness
    case kMarkov: {
      // x + expm1(-x) - x^2/2 (the x^2 part dropped: second differences
      // cancel it), by its series where the three nearly cancel.
      const double x = a / markov_T;
      const double r = x < 1e-3 ? x * x * x * (-1.0 / 6 + x / 24 - x * x / 120) : x + std::expm1(-x) - 0.5 * x * x;
      return -markov_T * markov_T * r;
    }
    default: return 0.0;
  }
}

// The second difference over factor m: taps at 0, m, 2m.
struct Taps {
  std::array<double, 3> at{}, weight{};
  explicit Taps(int64_t m) {
    const double md = static_cast<double>(m);
    at = {0.0, md, 2.0 * md};
    weight = {1.0 / md, -2.0 / md, 1.0 / md};
  }
};

// Cov(d_i(t), d_j(t+u)) of the smooth shapes, each weighted. The nine tap
// pairs' lags and weights are worked out once for all the shapes, and each
// shape's sum is a loop of its own (the sums as SmoothShape's, term by term).
double SmoothCov(const Taps& a, const Taps& b, double u, const std::array<double, kShapes>& w, double markov_T) {
  std::array<double, 9> h, ab;
  for (int p = 0; p < 3; ++p)
    for (int q = 0; q < 3; ++q) {
      h[3 * p + q] = u + b.at[q] - a.at[p];
      ab[3 * p + q] = a.weight[p] * b.weight[q];
    }
  double c = 0;
  for (int s = kWhiteRate; s < kShapes; ++s) {
    if (w[s] == 0) continue;
    double sum = 0;
    switch (s) {
      case kWhiteRate:
        for (int t = 0; t < 9; ++t) sum += ab[t] * SmoothShape(kWhiteRate, h[t], markov_T);
        break;
      case kFlicker:
        for (int t = 0; t < 9; ++t) sum += ab[t] * SmoothShape(kFlicker, h[t], markov_T);
        break;
      case kWalk:
        for (int t = 0; t < 9; ++t) sum += ab[t] * SmoothShape(kWalk, h[t], markov_T);
        break;
      default:
        for (int t = 0; t < 9; ++t) sum += ab[t] * SmoothShape(kMarkov, h[t], markov_T);
        break;
    }
    c += w[s] * sum;
  }
  return c;
}

// A shape's own Allan variance at factor m (half the variance of d_m).
double ShapeAvar(Shape s, int64_t m, double markov_T) {
  const Taps t(m);
  if (s == kWhitePhase) return 0.5 * (t.weight[0] * t.weight[0] + t.weight[1] * t.weight[1] + t.weight[2] * t.weight[2]);
  std::array<double, kShapes> w{};
  w[s] = 1;
  return 0.5 * SmoothCov(t, t, 0.0, w, markov_T);
}

// Each shape's weight: its Allan variance is then the term's.
std::array<double, kShapes> ShapeWeights(const NoiseTerms& model, int64_t m_ref, double tau0_s, double markov_T) {
  std::array<double, kShapes> w{};
  for (int s = 0; s < kShapes; ++s) {
    if (s == kMarkov && !(markov_T > 0)) continue;
    const double avar = TermAvar_deg_h2(model, kTermOf[s], static_cast<double>(m_ref) * tau0_s);
    if (avar > 0) w[s] = avar / ShapeAvar(static_cast<Shape>(s), m_ref, markov_T);
  }
  return w;
}

// 6-point Gauss-Legendre on [s, e].
template <typename F>
double GaussLegendre(double s, double e, const F& f) {
  static constexpr std::array<double, 3> x{0.2386191860831969, 0.6612093864662645, 0.9324695142031521};
  static constexpr std::array<double, 3> w{0.4679139345726910, 0.3607615730481386, 0.1713244923791704};
  const double mid = 0.5 * (s + e), half = 0.5 * (e - s);
  double sum = 0;
  for (int k = 0; k < 3; ++k) sum += w[k] * (f(mid - half * x[k]) + f(mid + half * x[k]));
  return sum * half;
}

// The integral of f over [s, e], where f is smooth inside and may bend
// sharply near the ends (flicker's log, a Markov term's short T): pieces
// growing fourfold from each end, the first `first` long.
template <typename F>
double Integrate(double s, double e, const F& f, double first) {
  double sum = 0, piece = first;
  while (e - s > 4 * piece) {
    sum += GaussLegendre(s, s + piece, f) + GaussLegendre(e - piece, e, f);
    s += piece;
    e -= piece;
    piece *= 4;
  }
  return sum + (e > s ? GaussLegendre(s, e, f) : 0.0);
}

// sum_u C_ij(u)^2 (up to the factor every pair shares), u the lag in
// samples. C is smooth between the lags where a tap of one difference meets
// a tap of the other, so the sum is an integral between those, exact for the
// white and walk terms (C^2 a polynomial there) and fine for the others.
// Where the shorter factor is at most kExactFactor, the lags near its taps
// are summed one by one instead (the integral would miss the
// discreteness). The white phase's delta adds its few exact lags.
constexpr int64_t kExactFactor = 8;
double LagSum(int64_t mi, int64_t mj, const std::array<double, kShapes>& w, double markov_T) {
  const Taps a(std::min(mi, mj)), b(std::max(mi, mj));  // C_ij(u) = C_ji(-u): the same sum
  const auto c2 = [&](double u) { return std::pow(SmoothCov(a, b, u, w, markov_T), 2); };
  // d_a and d_b overlap for u in [-2 m_b, 2 m_a]; flicker and a Markov
  // term reach further.
  const bool bends = w[kFlicker] > 0 || w[kMarkov] > 0;
  const double tail = bends ? std::max(16.0 * b.at[1], 16.0 * markov_T) : 0.0;
  // White and walk alone make C^2 a polynomial between the cuts (one
  // Gauss-Legendre rule is exact); flicker and a Markov term bend it near
  // them on the scale of the shorter difference or T.
  const double first = !bends ? INFINITY : std::max(1.0, 0.25 * std::min(a.at[1], w[kMarkov] > 0 ? markov_T : a.at[1]));
  std::vector<double> cuts{-b.at[2] - tail, a.at[2] + tail};
  for (double pa : a.at)
    for (double pb : b.at) cuts.push_back(pa - pb);
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
  double sum = 0;
  if (a.at[1] <= kExactFactor) {
    // Windows of exact sums around each group of meeting lags (one per tap of b).
    const double pad = 2.0 * kExactFactor;
    double from = cuts.front();
    for (int q = 2; q >= 0; --q) {
      const double lo = std::max(from, -b.at[q] - pad), hi = std::min(cuts.back(), -b.at[q] + a.at[2] + pad);
      if (hi < lo) continue;
      const double start = std::ceil(lo);
      sum += Integrate(from, start - 0.5, c2, first);
      for (double u = start; u <= hi; u += 1.0) sum += c2(u);
      from = std::floor(hi) + 0.5;
    }
    sum += Integrate(from, cuts.back(), c2, first);
  } else {
    for (size_t k = 0; k + 1 < cuts.size(); ++k) sum += Integrate(cuts[k], cuts[k + 1], c2, first);
  }
  if (w[kWhitePhase] > 0) {
    // C_Q(u) = w_Q sum of a_p b_q over the taps with at_p - at_q = u.
    std::vector<std::pair<double, double>> lags;
    for (int p = 0; p < 3; ++p)
      for (int q = 0; q < 3; ++q) {
        const double u = a.at[p] - b.at[q];
        auto it = std::find_if(lags.begin(), lags.end(), [&](const auto& l) { return l.first == u; });
        if (it == lags.end()) it = lags.insert(lags.end(), {u, 0.0});
        it->second += w[kWhitePhase] * a.weight[p] * b.weight[q];
      }
    for (const auto& [u, cq] : lags) sum += 2.0 * SmoothCov(a, b, u, w, markov_T) * cq + cq * cq;
  }
  return sum;
}

}  // namespace

Eigen::MatrixXd AvarCorrelation(const std::vector<int64_t>& ms, double tau0_s, const NoiseTerms& model) {
  const int n = static_cast<int>(ms.size());
  Eigen::MatrixXd rho = Eigen::MatrixXd::Identity(n, n);
  if (n == 0) return rho;
  const double markov_T = model[kMarkovTau_s] / tau0_s;
  // Matched at the longest factor, where sampled and continuous shapes agree.
  const std::array<double, kShapes> w = ShapeWeights(model, *std::max_element(ms.begin(), ms.end()), tau0_s, markov_T);
  // Each pair's sum is its own task (rows of more pairs first), on two threads.
  std::vector<double> own(n);
  RunTasks(n, 2, [&](size_t i) { own[i] = LagSum(ms[i], ms[i], w, markov_T); });
  RunTasks(n, 2, [&](size_t i) {
    for (int j = static_cast<int>(i) + 1; j < n; ++j) {
      if (!(own[i] > 0 && own[j] > 0)) continue;
      rho(i, j) = rho(j, i) = LagSum(ms[i], ms[j], w, markov_T) / std::sqrt(own[i] * own[j]);
    }
  });
  return rho;
}

}  // namespace gyrocal
