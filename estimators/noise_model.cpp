#include "estimators/noise_model.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "calib/error.h"
#include "calib/units.h"
#include "estimators/state_space_whitening.h"

namespace gyrocal {

double WithinBinVariance_deg_h2(const NoiseTerms& t, double T_s) {
  return TermAvar_deg_h2(t, kQ_arcsec, T_s) + TermAvar_deg_h2(t, kN_deg_rt_h, T_s);
}

double RandomWalkMeanCovariance_deg_h2(double K_deg_h_rt_h, double t0_s, double a1_s, double T1_s, double a2_s,
                                       double T2_s) {
  if (a2_s < a1_s) {
    std::swap(a1_s, a2_s);
    std::swap(T1_s, T2_s);
  }
  const double q = std::pow(units::RrwDegHRtHToDegHRtS(K_deg_h_rt_h), 2);  // (deg/h)^2 per s
  if (a1_s == a2_s && T1_s == T2_s) return q * (a1_s - t0_s + T1_s / 3.0);
  return q * (a1_s - t0_s + T1_s / 2.0);  // disjoint: the walk at the earlier mean, shared
}

double RampMeanCovariance_deg_h2(double R_deg_h2, double t0_s, double a1_s, double T1_s, double a2_s, double T2_s) {
  const double slope = units::RampDegH2ToDegHPerS(R_deg_h2);  // deg/h per s
  return slope * slope * (a1_s + T1_s / 2.0 - t0_s) * (a2_s + T2_s / 2.0 - t0_s);
}

double MarkovMeanCovariance_deg_h2(double sigma, double tau, double a1, double T1, double a2, double T2) {
  if (a2 < a1) {
    std::swap(a1, a2);
    std::swap(T1, T2);
  }
  const double s2 = sigma * sigma;
  if (a1 == a2 && T1 == T2) {  // the same interval: variance of the mean
    const double r = T1 / tau;
    return 2.0 * s2 / r * (1.0 - (-std::expm1(-r)) / r);
  }
  if (a2 >= a1 + T1) {  // disjoint
    return s2 * tau * tau * (-std::expm1(-T1 / tau)) * (-std::expm1(-T2 / tau)) *
           std::exp(-(a2 - a1 - T1) / tau) / (T1 * T2);
  }
  // Overlapping intervals do not occur between bins; integrate numerically to
  // stay correct if they ever do.
  const int k = 400;
  double sum = 0;
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < k; ++j) {
      const double t = a1 + (i + 0.5) * T1 / k, s = a2 + (j + 0.5) * T2 / k;
      sum += std::exp(-std::abs(t - s) / tau);
    }
  return s2 * sum / (double(k) * k);
}

namespace {

// The bins' own scatter: sample variance / samples, independent.
BinCovariance ScatterCovariance(const std::vector<Bin>& bins, const std::vector<std::string>& station_ids) {
  BinCovariance c;
  c.diag = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(bins.size()));
  for (size_t i = 0; i < bins.size(); ++i) {
    if (!(bins[i].sample_var_deg_h2 > 0))
      throw Error("station '" + station_ids[bins[i].station] +
                  "': no scatter to estimate its noise from (constant or noise-free data); "
                  "give --nominal with the noise terms");
    c.diag(i) = bins[i].sample_var_deg_h2 / bins[i].samples;
  }
  return c;
}

// Covariance of the means of bins i and j from the terms that correlate the
// whole campaign: the Gauss-Markov term, bias instability (its Markov
// processes), rate random walk and rate ramp (both from the first bin).
struct CampaignTerms {
  NoiseTerms terms;
  MarkovSum b;
  double t0_s = 0;
  bool any() const {
    return terms[kMarkovSigma_deg_h] > 0 || !b.tau_c_s.empty() || terms[kK_deg_h_rt_h] > 0 || terms[kR_deg_h2] > 0;
  }
  double Covariance(const Bin& x, const Bin& y) const {
    double c = 0;
    if (terms[kMarkovSigma_deg_h] > 0)
      c += MarkovMeanCovariance_deg_h2(terms[kMarkovSigma_deg_h], terms[kMarkovTau_s], x.t_start_s, x.duration_s,
                                       y.t_start_s, y.duration_s);
    for (double tc : b.tau_c_s)
      c += MarkovMeanCovariance_deg_h2(b.sigma_deg_h, tc, x.t_start_s, x.duration_s, y.t_start_s, y.duration_s);
    if (terms[kK_deg_h_rt_h] > 0)
      c += RandomWalkMeanCovariance_deg_h2(terms[kK_deg_h_rt_h], t0_s, x.t_start_s, x.duration_s, y.t_start_s,
                                           y.duration_s);
    if (terms[kR_deg_h2] > 0)
      c += RampMeanCovariance_deg_h2(terms[kR_deg_h2], t0_s, x.t_start_s, x.duration_s, y.t_start_s, y.duration_s);
    return c;
  }
};

CampaignTerms CampaignTermsOf(const std::vector<Bin>& bins, const NoiseTerms& terms) {
  CampaignTerms c;
  c.terms = terms;
  double t0 = INFINITY, t1 = -INFINITY;
  for (const Bin& b : bins) {
    t0 = std::min(t0, b.t_start_s);
    t1 = std::max(t1, b.t_start_s + b.duration_s);
  }
  c.t0_s = t0;
  if (terms[kB_deg_h] > 0)
    c.b = FlickerOverRun(terms[kB_deg_h], t1 - t0);
  return c;
}

}  // namespace

BinCovariance CovarianceOfBins(const std::vector<Bin>& bins, const std::optional<NoiseTerms>& nominal,
                               const std::vector<std::string>& station_ids) {
  if (!nominal) return ScatterCovariance(bins, station_ids);
  const int n = static_cast<int>(bins.size());
  BinCovariance c;
  c.diag = Eigen::VectorXd::Zero(n);
  for (int i = 0; i < n; ++i) c.diag(i) = WithinBinVariance_deg_h2(*nominal, bins[i].duration_s);
  const CampaignTerms campaign = CampaignTermsOf(bins, *nominal);
  if (campaign.any() && n > kMaxDenseBins) {
    c.structural = std::make_shared<const StateSpaceWhitener>(bins, *nominal, c.diag);
    c.diag = c.structural->variances();
    std::vector<Bin> timing(bins);
    c.entry = [campaign, timing](int i, int j) { return campaign.Covariance(timing[i], timing[j]); };
  } else if (campaign.any()) {
    c.full = c.diag.asDiagonal();
    for (int i = 0; i < n; ++i)
      for (int j = 0; j <= i; ++j) {
        const double m = campaign.Covariance(bins[i], bins[j]);
        c.full(i, j) += m;
        if (i != j) c.full(j, i) += m;
      }
    c.diag = c.full.diagonal();
  }
  for (int i = 0; i < n; ++i)
    if (!(c.diag(i) > 0))
      throw Error("station '" + station_ids[bins[i].station] +
                  "': the nominal spec's noise terms are all zero, so no bin has a sigma; "
                  "give noise terms in --nominal, or leave it out to use the data's scatter");
  return c;
}

Whitening WhiteningOf(const BinCovariance& cov) {
  Whitening w;
  if (cov.diagonal()) {
    w.inv_sigma = cov.diag.cwiseSqrt().cwiseInverse();
    return w;
  }
  if (cov.structural) {
    w.structural = cov.structural;
    return w;
  }
  const int n = static_cast<int>(cov.full.rows());
  const Eigen::LLT<Eigen::MatrixXd> llt(cov.full);
  if (llt.info() != Eigen::Success) throw Error("the covariance of the bin means is not positive definite");
  Eigen::MatrixXd L = llt.matrixL();
  w.W = L.triangularView<Eigen::Lower>().solve(Eigen::MatrixXd::Identity(n, n));
  return w;
}

}  // namespace gyrocal
