// data_faults.h: what a campaign's data hold that its result must not rest
// on silently (outliers, gaps, exclusions, station by station), as the
// spec's notes and its provenance's record of every change to the data.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "calib/observations.h"
#include "calib/plan.h"

namespace gyrocal {

// One note per station with a fault, per run. Outliers left in are a
// "WARNING:" note (the result rests on them); clipped ones, gaps and
// exclusions are plain notes. Runs are named when there are several.
std::vector<std::string> StationFaultNotes(const Plan& plan, const std::vector<const Observations*>& runs);

// The stations whose data hold outliers left in (not clipped), by id.
std::vector<std::string> StationsWithOutliers(const Plan& plan, const std::vector<const Observations*>& runs);

// The provenance's record: the clip setting and each exclusion, then each
// station's clipped samples.
std::vector<std::string> DataEdits(const Plan& plan, const ObservationOptions& options,
                                   const std::vector<const Observations*>& runs);

}  // namespace gyrocal
