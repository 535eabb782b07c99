// plan_io.h: the test plan file (YAML): reading, checking, writing.
#pragma once

#include <string>

#include "calib/plan.h"

namespace gyrocal {

// Throws Error(file, line, what) on any problem.
Plan ReadPlan(const std::string& path);
// The plan as YAML text (mounts as IRA/IRX directions), and an atomic write.
std::string PlanToYaml(const Plan& plan);
void WritePlan(const Plan& plan, const std::string& path);

}  // namespace gyrocal
