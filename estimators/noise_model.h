// noise_model.h: the covariance of the bin means, and its whitening.
#pragma once

#include <Eigen/Core>

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "calib/noise.h"
#include "calib/observations.h"

namespace gyrocal {

// Variance (deg/h)^2 of a T-second mean under the terms that do not
// correlate bins: quantization and white noise, their Allan variance at T,
// 3 Q^2/T^2 + N^2/T (Q in arcsec, 1 arcsec/s = 1 deg/h; N in deg/s^1/2 h).
double WithinBinVariance_deg_h2(const NoiseTerms& terms, double T_s);

// Covariance of the means over [a1, a1 + T1] and [a2, a2 + T2] (disjoint
// or equal) of a rate random walk K that starts at 0 at t0 (the walk before
// t0 is part of the bias), and of a rate ramp R from t0 (R a random slope of
// that size: the covariance of a term the fit does not model).
double RandomWalkMeanCovariance_deg_h2(double K_deg_h_rt_h, double t0_s, double a1_s, double T1_s, double a2_s,
                                       double T2_s);
double RampMeanCovariance_deg_h2(double R_deg_h2, double t0_s, double a1_s, double T1_s, double a2_s, double T2_s);

// Covariance of the means of a first-order Gauss-Markov process (sigma_M,
// T_c) over the intervals [a1, a1 + T1] and [a2, a2 + T2] (exact,
// continuous time).
double MarkovMeanCovariance_deg_h2(double sigma_deg_h, double tau_c_s, double a1_s, double T1_s, double a2_s,
                                   double T2_s);

// The covariance of the bin means:
//  - with nominal noise terms: WithinBinVariance on the diagonal, plus the
//    exact covariance between every pair of bins (and of each bin with
//    itself) of the terms that correlate the whole campaign: the
//    Gauss-Markov term, bias instability as the Markov processes
//    BiasInstabilityProcesses draws (over kBiasInstabilityTauLo_s to the
//    campaign's span), rate random walk and rate ramp;
//  - without: the bins' own scatter, sample variance / samples, independent.
class StateSpaceWhitener;
struct BinCovariance {
  Eigen::VectorXd diag;   // (deg/h)^2, always
  Eigen::MatrixXd full;   // (deg/h)^2, dense: correlated bins, up to kMaxDenseBins
  // Past kMaxDenseBins, correlated bins keep their covariance in state-space
  // form (state_space_whitening.h) and give single entries on demand.
  std::shared_ptr<const StateSpaceWhitener> structural;
  std::function<double(int, int)> entry;
  bool diagonal() const { return full.size() == 0 && !structural; }
  double at(int i, int j) const {
    if (full.size() != 0) return full(i, j);
    if (i == j) return diag(i);
    return entry ? entry(i, j) : 0.0;
  }
};
// Up to this many correlated bins the covariance is a dense matrix and its
// Cholesky factor; past it, the Kalman filter of state_space_whitening.h
// (the same whitening in O(bins); the dense form remains for the robust loss).
// (The dense fit costs bins^2 per evaluation: 2 s at 500 bins.)
inline constexpr int kMaxDenseBins = 500;
// Throws Error naming the station when a bin has no scatter to estimate from.
BinCovariance CovarianceOfBins(const std::vector<Bin>& bins, const std::optional<NoiseTerms>& nominal,
                               const std::vector<std::string>& station_ids);

// W lower triangular with W Sigma W^T = I (W = L^-1, Sigma = L L^T); for
// independent bins just 1/sigma per bin.
struct Whitening {
  Eigen::VectorXd inv_sigma;  // diagonal case
  Eigen::MatrixXd W;          // correlated case, dense
  std::shared_ptr<const StateSpaceWhitener> structural;  // correlated case, long campaigns
  bool diagonal() const { return W.size() == 0 && !structural; }
};
Whitening WhiteningOf(const BinCovariance& cov);

}  // namespace gyrocal
