// fitted_taus.h: the taus of an Allan curve the noise terms are fitted to
// (noise_fit.h NoiseFitOptions): thinned to octaves, past a leading bend no
// sum of terms makes, and past the sensor filter's region, first from the
// white line of the octaves above it and then from the model chosen
// without them. Internal to the noise fit's sources: not installed.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "estimators/allan.h"
#include "estimators/allan_term_fit.h"
#include "estimators/noise_fit.h"

namespace gyrocal::noise_fit_detail {

// The points the terms are fitted to, why the shorter ones are left out,
// and whether the filter's mark is to be fitted.
std::vector<AdevPoint> FittedPoints(const std::vector<AdevPoint>& adev, const NoiseFitOptions& options,
                                    std::string* why, bool* model_filter);

// The white line's test stops where a filter's mark falls under 5% (or 3%
// and three standard deviations, without a filter); the model fitted to
// the points above the shortest remaining one (with any flicker the line
// could not know of, and the filter's mark) then judges it: while it lies
// below that model by more than three of its standard deviations and 1%,
// it goes too (at most two more).
// Returns the choice for the points kept; out's points, fitted taus and,
// where points went, excluded_why and alternative say what was fitted.
Fit DropFilteredPoints(double rate_to_deg_h, bool model_filter, Fit best, Eigen::MatrixXd rho,
                       std::vector<AdevPoint>* pts, NoiseFitResult* out);

}  // namespace gyrocal::noise_fit_detail
