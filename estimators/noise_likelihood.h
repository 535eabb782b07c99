// noise_likelihood.h: the flicker and random walk a campaign's own bins show.
//
// Without a nominal spec, the fit knows the white noise (from the plan's
// Allan station, or from the scatter inside the bins) but not always the
// flicker or the random walk: a short Allan station may never reach its
// floor, nor the taus where a walk K rises above the white line. Both
// correlate every bin, so they show in how the bins' residuals scatter about
// the fitted model. Each (v = B or K) is estimated by restricted maximum
// likelihood (REML) of those residuals with the other noise terms held:
//   -2 l(v) = log det S + log det (J' S^-1 J) + r' P r,
//   P = S^-1 - S^-1 J (J' S^-1 J)^-1 J' S^-1,
// with S(v) the bin covariance (noise_model.h CovarianceOfBins, the one
// home of every term's covariance), J the Jacobian of the bin predictions
// over the estimated parameters and r the residuals. REML rather than plain
// likelihood, so that the parameters fitted out of the residuals do not make
// v look smaller than it is.
#pragma once

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

#include "calib/noise.h"
#include "calib/observations.h"

namespace gyrocal {

// From the covariance's log-determinant and the whitened Jacobian and
// residuals (W J, W r with W S W' = I). With `restricted` false, the plain
// (profile) likelihood, log det S + r' P r: the one two models of different
// Jacobians compare by (REML's log det (J' S^-1 J) differs between them).
double RestrictedMinusTwoLogLikelihood(double log_det_S, const Eigen::MatrixXd& Jw, const Eigen::VectorXd& rw,
                                        bool restricted = true);

// What the bins' residuals show of one term that correlates the campaign
// (flicker B or a rate random walk K, file units), with `held` giving every
// other term (its own value ignored), by REML over the term's value.
struct ResidualNoiseTerm {
  double gain = 0;      // drop of -2 l from the term at 0 to its best value
  double best = 0;      // the REML estimate (0 when 0 fits best)
  // The upper end of its 68% interval (-2 l one above the minimum), 0 when
  // 0 fits best: a sigma resting on the plug-in value would be too small.
  double upper = 0;
  // -2 l at `best` (at 0 when 0 fits best): comparable between two models
  // of the same parameters, as the thermal lag's diagnosis compares them.
  double minus_two_l = 0;
};
ResidualNoiseTerm CorrelatedTermOfResiduals(const std::vector<Bin>& bins, const NoiseTerms& held, NoiseIndex term,
                                            const Eigen::MatrixXd& J, const Eigen::VectorXd& r,
                                            const std::vector<std::string>& station_ids, bool restricted = true);

// The terms the residual search holds: the given ones (a fit's noise_model),
// with N from the bins' own scatter when none is given. None when N is not
// positive, or when B and K are both given (nothing is left to search).
std::optional<NoiseTerms> HeldForResidualSearch(const std::vector<Bin>& bins, double sample_rate_hz,
                                                const std::optional<NoiseTerms>& given);

// The white noise N (deg/sqrt(h)) of the bins' own scatter: the median over
// bins of sqrt(sample variance / sample rate) / 60.
double WhiteNoiseOfBins_deg_rt_h(const std::vector<Bin>& bins, double sample_rate_hz);

// The largest flicker B (deg/h) or random walk K (deg/h/sqrt(h)) the bins'
// own scatter allows: such a term shows inside every bin too, its share of
// a bin's sample variance at least (B^2 / pi) ln(fs T / 4) (flicker, whose
// one-sided PSD is B^2 / (pi f); the ln is a lower bound of the integral
// over the bin's high-pass, 20% short of it at 30 s and 200 Hz) or K^2 T / 6
// (a random walk about its mean over T, in hours). The median over bins of
// the term that alone would make up the bin's whole sample variance; none
// for other terms, or bins too short to tell.
std::optional<double> TermTheBinsScatterAllows(const std::vector<Bin>& bins, double sample_rate_hz, NoiseIndex term);

}  // namespace gyrocal
