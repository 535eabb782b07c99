#include "estimators/noise_model.h"

#include <Eigen/Cholesky>
#include <cmath>

#include "calib/error.h"
#include "calib/units.h"

namespace gyrocal {

double AllanMeanVariance_deg_h2(const NoiseTerms& t, double T_s) {
  double sum = 0.0;
  for (int k = 0; k < kPowerLawTerms; ++k) sum += TermAvar_deg_h2(t, static_cast<NoiseIndex>(k), T_s);
  return sum;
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

BinCovariance CovarianceOfBins(const std::vector<Bin>& bins, const std::optional<NoiseTerms>& nominal,
                               const std::vector<std::string>& station_ids) {
  const int n = static_cast<int>(bins.size());
  BinCovariance c;
  c.diag = Eigen::VectorXd::Zero(n);
  if (!nominal) {
    for (int i = 0; i < n; ++i) {
      if (!(bins[i].sample_var_deg_h2 > 0))
        throw Error("station '" + station_ids[bins[i].station] +
                    "': no scatter to estimate its noise from (constant or noise-free data); "
                    "give --nominal with the noise terms");
      c.diag(i) = bins[i].sample_var_deg_h2 / bins[i].samples;
    }
    return c;
  }
  for (int i = 0; i < n; ++i) c.diag(i) = AllanMeanVariance_deg_h2(*nominal, bins[i].duration_s);
  if ((*nominal)[kMarkovSigma_deg_h] > 0) {
    if (n > kMaxCorrelatedBins)
      throw Error(std::to_string(n) + " bins: too many for the full Gauss-Markov covariance (at most " +
                  std::to_string(kMaxCorrelatedBins) + "); use longer bins (--bin-s) or fewer stations");
    c.full = c.diag.asDiagonal();
    for (int i = 0; i < n; ++i)
      for (int j = 0; j <= i; ++j) {
        const double m = MarkovMeanCovariance_deg_h2((*nominal)[kMarkovSigma_deg_h], (*nominal)[kMarkovTau_s],
                                                     bins[i].t_start_s, bins[i].duration_s, bins[j].t_start_s,
                                                     bins[j].duration_s);
        c.full(i, j) += m;
        if (i != j) c.full(j, i) += m;
      }
  }
  if (!c.diagonal()) c.diag = c.full.diagonal();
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
  const int n = static_cast<int>(cov.full.rows());
  const Eigen::LLT<Eigen::MatrixXd> llt(cov.full);
  if (llt.info() != Eigen::Success) throw Error("the covariance of the bin means is not positive definite");
  Eigen::MatrixXd L = llt.matrixL();
  w.W = L.triangularView<Eigen::Lower>().solve(Eigen::MatrixXd::Identity(n, n));
  return w;
}

}  // namespace gyrocal
