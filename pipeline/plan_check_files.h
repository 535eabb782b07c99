// plan_check_files.h: a plan check from files, as `gyrocal plan check` and
// Python's gyrocal.plan_check both run it. One dispatch on the plan's sensor
// (one gyro, a triad, an IMU session), the plan and the nominal each read
// once; the callers parse their arguments and print or return the sigmas.
#pragma once

#include <string>
#include <vector>

#include "calib/imu.h"
#include "calib/observations.h"
#include "calib/plan.h"
#include "estimators/fit.h"
#include "estimators/imu_plan_check.h"

namespace gyrocal {

struct PlanCheckRequest {
  std::string plan_path;
  std::string spec_path;  // the nominal: one gyro's spec; a triad's or one gyro's for a triad or an IMU session
  // The callers' names for their arguments in messages: "--" for the
  // program (--fix, --free), "" for Python.
  std::string option_prefix = "--";
  double max_samples = kDefaultMaxSamples;  // a plan implying more samples is refused
  // The fit's term settings over the plan's, as FitRequest's (a triad's:
  // x.KEY, all.KEY or KEY); an IMU session's check takes its plan's alone.
  std::vector<std::string> fix, free;
  ObservationOptions observations;  // the bin length, as for the fit
};

struct PlanCheckOutcome {
  Sensor sensor = Sensor::kSingle;
  Plan plan;                     // kSingle, kTriad
  std::vector<PlanCheck> gyros;  // kSingle: the gyro's; kTriad: gyro x's, y's and z's, each with its GyroPlan
  ImuPlan imu_plan;              // kImu: the session's plan and its check
  ImuPlanCheck imu;
};

// Reads the plan (an IMU session's when it says sensor: imu) and the
// nominal, merges the term settings and predicts each gyro's sigmas (an IMU
// session: sessions of its shape simulated from the nominal and fitted).
// Throws Error for input problems.
PlanCheckOutcome CheckPlanFiles(const PlanCheckRequest& request);

}  // namespace gyrocal
