#include "estimators/state_space_whitening.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "calib/error.h"
#include "calib/units.h"

namespace gyrocal {

namespace {

struct MarkovState {
  double sigma2, tau_s;
};

// Everything the filter needs of the noise terms over this campaign.
struct States {
  std::vector<MarkovState> markov;
  double q = 0;       // random walk, (deg/h)^2 per s
  double slope2 = 0;  // ramp slope variance, (deg/h per s)^2
  int size() const { return static_cast<int>(markov.size()) + (q > 0) + (slope2 > 0); }
};

States StatesOf(const NoiseTerms& terms, double span_s) {
  States s;
  if (terms[kMarkovSigma_deg_h] > 0 && terms[kMarkovTau_s] > 0)
    s.markov.push_back({terms[kMarkovSigma_deg_h] * terms[kMarkovSigma_deg_h], terms[kMarkovTau_s]});
  if (terms[kB_deg_h] > 0) {
    const MarkovSum b = FlickerOverRun(terms[kB_deg_h], span_s);
    for (double tc : b.tau_c_s) s.markov.push_back({b.sigma_deg_h * b.sigma_deg_h, tc});
  }
  s.q = std::pow(units::RrwDegHRtHToDegHRtS(terms[kK_deg_h_rt_h]), 2);
  s.slope2 = std::pow(units::RampDegH2ToDegHPerS(terms[kR_deg_h2]), 2);
  return s;
}

// Var of a Markov process' bin mean given its value at the bin's start, per
// unit sigma^2, and h: the mean's regression on that value.
void MarkovMean(double T_s, double tau_s, double* h, double* residual_var) {
  const double r = T_s / tau_s;
  *h = r < 1e-8 ? 1.0 - r / 2 : -std::expm1(-r) / r;
  *residual_var = r < 1e-3 ? 2 * r / 3 - r * r / 2 : 2.0 / r * (1.0 - *h) - *h * *h;
}

}  // namespace

StateSpaceWhitener::StateSpaceWhitener(const std::vector<Bin>& bins, const NoiseTerms& terms,
                                       const Eigen::VectorXd& within) {
  const int n = static_cast<int>(bins.size());
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return bins[a].t_start_s < bins[b].t_start_s; });
  const double t0 = n ? bins[order.front()].t_start_s : 0.0;
  const double t1 = n ? bins[order.back()].t_start_s + bins[order.back()].duration_s : 0.0;
  const States st = StatesOf(terms, t1 - t0);
  const int d = states_ = st.size(), nm = static_cast<int>(st.markov.size());
  const int iw = nm, ic = nm + (st.q > 0);
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(d, d);
  for (int p = 0; p < nm; ++p) P(p, p) = st.markov[p].sigma2;
  if (st.slope2 > 0) P(ic, ic) = st.slope2;
  variance_ = within;
  for (int j = 0; j < n; ++j) {
    const Bin& b = bins[order[j]];
    const double T = b.duration_s;
    const double gap = j + 1 < n ? bins[order[j + 1]].t_start_s - (b.t_start_s + T) : 0.0;
    if (gap < -1e-9 * std::max(1.0, T)) throw Error("bins overlap in time: the structural covariance needs them apart");
    Step s;
    s.bin = order[j];
    s.h = Eigen::VectorXd::Zero(d);
    s.f = Eigen::VectorXd::Ones(d);
    Eigen::VectorXd q = Eigen::VectorXd::Zero(d), m = Eigen::VectorXd::Zero(d);
    double R = within(s.bin);
    for (int p = 0; p < nm; ++p) {
      const MarkovState& k = st.markov[p];
      double h, rv;
      MarkovMean(T, k.tau_s, &h, &rv);
      s.h(p) = h;
      R += k.sigma2 * rv;
      variance_(s.bin) += k.sigma2 * (h * h + rv);
      s.f(p) = std::exp(-(T + gap) / k.tau_s);
      q(p) = -k.sigma2 * std::expm1(-2 * (T + gap) / k.tau_s);
      m(p) = std::exp(-gap / k.tau_s) * k.sigma2 * h * -std::expm1(-T / k.tau_s);
    }
    if (st.q > 0) {
      s.h(iw) = 1;
      R += st.q * T / 3;
      variance_(s.bin) += st.q * (b.t_start_s - t0 + T / 3);
      q(iw) = st.q * (T + gap);
      m(iw) = st.q * T / 2;
    }
    if (st.slope2 > 0) {
      s.h(ic) = b.t_start_s + T / 2 - t0;
      variance_(s.bin) += st.slope2 * s.h(ic) * s.h(ic);
    }
    const Eigen::VectorXd Ph = P * s.h;
    const double S = s.h.dot(Ph) + R;
    if (!(S > 0)) throw Error("the covariance of the bin means is not positive definite");
    s.inv_sd = 1 / std::sqrt(S);
    log_det_ += std::log(S);
    s.gain = (s.f.asDiagonal() * Ph + m) / S;
    P = s.f.asDiagonal() * P * s.f.asDiagonal();
    P.diagonal() += q;
    P -= S * s.gain * s.gain.transpose();
    steps_.push_back(std::move(s));
  }
}

Eigen::VectorXd StateSpaceWhitener::Apply(const Eigen::VectorXd& e) const {
  Eigen::VectorXd r(e.size()), mean = Eigen::VectorXd::Zero(states_);
  for (const Step& s : steps_) {
    const double innovation = e(s.bin) - s.h.dot(mean);
    r(s.bin) = innovation * s.inv_sd;
    mean = s.f.cwiseProduct(mean) + s.gain * innovation;
  }
  return r;
}

// The transpose of the filter run backwards: e = L r is
//   e_j = h_j . m_j + sd_j r_j,  m_j+1 = f_j * m_j + gain_j sd_j r_j,
// so L' w accumulates, from the last bin back, the adjoint state l:
//   v_j = sd_j (w_j + gain_j . l),  l = h_j w_j + f_j * l.
Eigen::VectorXd StateSpaceWhitener::Adjoint(const Eigen::VectorXd& w) const {
  Eigen::VectorXd v(w.size()), l = Eigen::VectorXd::Zero(states_);
  for (auto s = steps_.rbegin(); s != steps_.rend(); ++s) {
    const double wj = w(s->bin);
    v(s->bin) = (wj + s->gain.dot(l)) / s->inv_sd;
    l = s->h * wj + s->f.cwiseProduct(l);
  }
  return v;
}

Eigen::MatrixXd StateSpaceWhitener::Apply(const Eigen::MatrixXd& E) const {
  Eigen::MatrixXd R(E.rows(), E.cols());
  for (Eigen::Index c = 0; c < E.cols(); ++c) R.col(c) = Apply(Eigen::VectorXd(E.col(c)));
  return R;
}

}  // namespace gyrocal
