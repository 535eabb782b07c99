// allan_read_outs.h: what an Allan curve says of the noise terms without
// the fit: IEEE 952 Annex C's read-outs (N and K from their slope lines, B
// from the floor) and how large each term can be. They fill the cross-checks
// and bounds of NoiseFitResult (noise_fit.h). Internal to the noise fit's
// sources: not installed.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "estimators/allan.h"
#include "estimators/noise_fit.h"

namespace gyrocal::noise_fit_detail {

// Annex C read-outs: N and K from their slope lines, B from the minimum / 0.664.
// Their sigmas under the points' correlation rho.
void AnnexCReadOuts(const std::vector<AdevPoint>& pts, double rate_to_deg_h, const Eigen::MatrixXd& rho,
                    NoiseFitResult* out);

// Each power-law term alone under the upper bound of every point.
// Under a fitted sensor filter (out->filter_T_s) the white term's line bends.
void UpperBounds(const std::vector<AdevPoint>& pts, double rate_to_deg_h, NoiseFitResult* out);

}  // namespace gyrocal::noise_fit_detail
