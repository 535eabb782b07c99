// fit_summary.h: the lines `gyrocal fit` prints under the parameter table:
// chi^2/dof (or the runs' repeatability), the noise terms of the Allan
// station, and the stations a robust loss down-weighted.
#pragma once

#include <string>

#include "estimators/campaign.h"

namespace gyrocal {

std::string FitSummaryText(const CampaignFit& campaign, const FitOptions& options);

}  // namespace gyrocal
