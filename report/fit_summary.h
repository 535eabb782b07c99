// fit_summary.h: the lines `gyrocal fit` prints under the parameter table:
// chi^2/dof (or the runs' repeatability), the noise terms of the Allan
// station, and the stations a robust loss down-weighted.
#pragma once

#include <string>

#include "estimators/campaign.h"

namespace gyrocal {

// "noise terms from SOURCE (Allan analysis): N_deg_rt_h = v +/- s deg/sqrt(h); ...",
// the determined terms (or "none detected"), one line.
std::string NoiseLine(const std::string& source, const std::array<Estimate, kNoiseSize>& terms);
// triad_axis >= 0: one gyro of a triad, its terms in the triad's names.
std::string FitSummaryText(const CampaignFit& campaign, const FitOptions& options, int triad_axis = -1);

}  // namespace gyrocal
