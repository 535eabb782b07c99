// own_logs.h: a plan's allan station read from its own static log (the
// station's `data: FILE`), beside the main log that holds the other stations.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "calib/observations.h"
#include "calib/plan.h"
#include "io/atomic_file.h"

namespace gyrocal {

// The plan with each own log located, and the data paths left as runs. A
// data path whose file name is a station's `data:` file name is that
// station's log (the command line's --data then says where it is); the
// others are runs of the plan. Throws Error for two data paths naming one
// station's log, and for no run left.
struct PlanLogs {
  Plan plan;
  std::vector<std::string> runs;
};
PlanLogs LocateOwnLogs(const Plan& plan, const std::vector<std::string>& data_paths);

// Each own log as an input a command must not overwrite ("the plan's data
// (station ID)", its path).
std::vector<NamedPath> OwnLogInputs(const Plan& plan);

// A log must hold this share of its station's duration_s: an overnight log
// cut short is not fitted as if it were the night.
inline constexpr double kOwnLogMinShare = 0.9;

// The runs of the plan (ReadObservations of each), and each station's own
// log read with the same reader and checks against that station alone and
// joined to the first run: its samples for the Allan analysis, its faults
// and dropped samples (its bins are not fitted: another power-on, another
// clock). Throws Error naming the plan's line and the path for an own log
// that cannot be read, one that holds under kOwnLogMinShare of the
// station's duration_s, and one whose rate is not the gyro at rest (a
// minute's mean farther from the plan's rate along the input axis than the
// grade's plausible bias and g-terms allow: the table was turning).
std::vector<Observations> ReadPlanRuns(const Plan& plan, const std::vector<std::string>& runs,
                                       const ObservationOptions& options);

}  // namespace gyrocal
