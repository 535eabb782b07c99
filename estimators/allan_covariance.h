// allan_covariance.h: how the overlapping Allan variance estimates at
// different taus of one record move together.
//
// The estimate at factor m is the mean of d_m(t)^2 / 2 over t, with
// d_m(t) = (x(t+2m) - 2 x(t+m) + x(t)) / (m tau0) from the phase x. For
// Gaussian noise and a record much longer than the taus,
//   Cov(avar_i, avar_j) ~ (1/M) sum_u C_ij(u)^2 / 2,  C_ij(u) = Cov(d_i(t), d_j(t+u)),
// and C_ij comes from the phase's generalized covariance G(h) (lag h in
// samples: Cov(sum a_p x_p, sum b_q x_q) = sum a_p b_q G(q - p) for taps
// that cancel constants and lines, as second differences do):
//   Q  white phase        G = delta(h)
//   N  white rate         G = -|h|
//   B  flicker rate       G = h^2 ln|h|
//   K  rate random walk   G = |h|^3 - |h|  (sampled)
//   Gauss-Markov (T_c)    G = -T^2 (x + expm1(-x) - x^2/2), x = |h|/T, T = T_c / tau0
// each scaled so that its own Allan variance is the term's (calib/noise.h,
// the one home of those). A rate ramp R is taken as deterministic: it
// shifts every estimate by a fixed amount and adds no scatter.
// Only the correlations are returned; the variances come from the
// Greenhall-Riley edf, which also knows the record's length.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <vector>

#include "calib/noise.h"

namespace gyrocal {

// Correlation matrix of the Allan variance estimates at factors ms (sample
// interval tau0_s) of a record whose noise is `model`.
Eigen::MatrixXd AvarCorrelation(const std::vector<int64_t>& ms, double tau0_s, const NoiseTerms& model);

}  // namespace gyrocal
