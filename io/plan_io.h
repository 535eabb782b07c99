// plan_io.h: the test plan file (YAML): reading, checking, writing.
#pragma once

#include <string>

#include "calib/plan.h"

namespace gyrocal {

// Throws Error(file, line, what) on any problem: among them a number outside
// its range (calib/params.h kInputRanges), a key given twice, an unsafe
// station id, and a plan of more than max_samples samples (CheckPlanSize).
Plan ReadPlan(const std::string& path, double max_samples = kDefaultMaxSamples);
// The plan as YAML text (mounts as IRA/IRX directions), and an atomic write.
std::string PlanToYaml(const Plan& plan);
void WritePlan(const Plan& plan, const std::string& path);

}  // namespace gyrocal
