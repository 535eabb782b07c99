// state_space_whitening.h: the whitening of the bin means' covariance for
// campaigns too long for the dense matrix, as a Kalman filter over the bins.
//
// Every term that correlates bins has a small state: each first-order Markov
// process (the Gauss-Markov term and the processes of bias instability) its
// value, the rate random walk its value, the ramp its slope. Over bin j
// (start a, length T) a Markov process (sigma, tau) gives the bin mean
//   m = h x(a) + e_m,  h = tau (1 - e^-T/tau) / T,
//   var e_m = 2 sigma^2 (tau/T)(1 - h) - h^2 sigma^2,
// and moves on to the next bin's start (a gap g later) as
//   x' = e^-(T+g)/tau x(a) + u,  var u = sigma^2 (1 - e^-2(T+g)/tau),
//   cov(u, e_m) = e^-g/tau sigma^2 h (1 - e^-T/tau).
// The random walk (q = (K/60)^2 per s, 0 at the first bin's start): h = 1,
// var e_m = q T/3, var u = q (T + g), cov(u, e_m) = q T/2. The ramp: a constant
// slope c of variance (R/3600)^2, h = bin middle - first start. White noise
// and quantization add their variance to e_m. The filter's innovations over
// their standard deviations are exactly L^-1 (y - f) for the Cholesky factor
// L of the bins' covariance (in time order), in O(bins x states^2), without
// the matrix; the log-determinant is the sum of the innovations' log
// variances. tests/estimators/test_state_space_whitening checks both against
// the dense matrix of noise_model.h.
#pragma once

#include <Eigen/Core>

#include <vector>

#include "calib/noise.h"
#include "calib/observations.h"

namespace gyrocal {

class StateSpaceWhitener {
 public:
  // within_bin_var_deg_h2: each bin's white and quantization variance.
  // Throws Error when bins overlap in time.
  StateSpaceWhitener(const std::vector<Bin>& bins, const NoiseTerms& terms, const Eigen::VectorXd& within_bin_var_deg_h2);

  // W e for a vector of bin residuals (deg/h), in the bins' own order.
  Eigen::VectorXd Apply(const Eigen::VectorXd& e) const;
  // The same for each column.
  Eigen::MatrixXd Apply(const Eigen::MatrixXd& E) const;
  // L' w for the Cholesky factor L (C = L L'): w' C w2 = Adjoint(w) . Adjoint(w2),
  // in O(bins) for any weights over the bins.
  Eigen::VectorXd Adjoint(const Eigen::VectorXd& w) const;
  double LogDeterminant() const { return log_det_; }
  // The variance of each bin mean (the covariance's diagonal).
  const Eigen::VectorXd& variances() const { return variance_; }

 private:
  struct Step {  // one bin, in time order
    int bin = 0;
    Eigen::VectorXd h;     // measurement row
    Eigen::VectorXd gain;  // (F P h' + M) / S: how the innovation moves the next prior
    Eigen::VectorXd f;     // diagonal transition to the next bin's start
    double inv_sd = 0;     // 1 / sqrt(S)
  };
  std::vector<Step> steps_;
  int states_ = 0;
  double log_det_ = 0;
  Eigen::VectorXd variance_;
};

}  // namespace gyrocal
