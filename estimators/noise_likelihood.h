// noise_likelihood.h: the bias instability a campaign's own bins show.
//
// Without a nominal spec, the fit knows the white noise (from the plan's
// Allan station, or from the scatter inside the bins) but not always the
// flicker: a short Allan station may never reach its floor. Flicker
// correlates every bin, so it shows in how the bins' residuals scatter about
// the fitted model. B is estimated by restricted maximum likelihood (REML)
// of those residuals with the other noise terms held:
//   -2 l(B) = log det S + log det (J' S^-1 J) + r' P r,
//   P = S^-1 - S^-1 J (J' S^-1 J)^-1 J' S^-1,
// with S(B) the bin covariance (noise_model.h), J the Jacobian of the bin
// predictions over the estimated parameters and r the residuals. REML rather
// than plain likelihood, so that the parameters fitted out of the residuals
// do not make B look smaller than it is.
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

#include "calib/noise.h"
#include "calib/observations.h"

namespace gyrocal {

// From the covariance's log-determinant and the whitened Jacobian and
// residuals (W J, W r with W S W' = I).
double RestrictedMinusTwoLogLikelihood(double log_det_S, const Eigen::MatrixXd& Jw, const Eigen::VectorXd& rw);

// B (deg/h) at the upper end of its 68% restricted-likelihood interval
// (where -2 l rises one above its minimum), with `held` giving every other
// term (its B ignored): the plug-in estimate's own uncertainty is carried
// into the sigmas that rest on it. 0 when flicker lowers -2 l by less than
// 0.2: the data then give no sign of it.
double FlickerOfResiduals_deg_h(const std::vector<Bin>& bins, const NoiseTerms& held, const Eigen::MatrixXd& J,
                                const Eigen::VectorXd& r, const std::vector<std::string>& station_ids);

// The white noise N (deg/sqrt(h)) of the bins' own scatter: the median over
// bins of sqrt(sample variance / sample rate) / 60.
double WhiteNoiseOfBins_deg_rt_h(const std::vector<Bin>& bins, double sample_rate_hz);

}  // namespace gyrocal
