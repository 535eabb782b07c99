// plan_design_files.h: a plan design from files, as `gyrocal plan design`
// and Python's gyrocal.plan_design both run it. One dispatch on the sensor:
// a triad's design for a triad's (or an IMU's) nominal, or for one gyro's
// nominal against limits all of whose keys are a triad's (three gyros of
// that nominal); one gyro's otherwise.
#pragma once

#include <optional>
#include <string>

#include "calib/accept.h"
#include "calib/plan.h"
#include "calib/triad.h"
#include "estimators/plan_design.h"

namespace gyrocal {

struct PlanDesignRequest {
  std::string spec_path, limits_path, equipment_path, base_path;  // the last two may be empty
  double max_samples = kDefaultMaxSamples;                        // of the base plan
  DesignInputs inputs;  // budget, ceiling, rate and bins; the files' parts are filled from the paths
};

struct PlanDesignOutcome {
  Limits limits;
  PlanDesign design;
};

// Reads the nominal, the limits, the equipment and the base plan, and
// designs. Throws Error for input problems.
PlanDesignOutcome DesignPlanFiles(const PlanDesignRequest& request);

}  // namespace gyrocal
