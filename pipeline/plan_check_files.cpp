#include "pipeline/plan_check_files.h"

#include "calib/triad.h"
#include "io/calibration_io.h"
#include "io/imu_io.h"
#include "io/plan_io.h"
#include "io/spec_io.h"
#include "pipeline/fit_files.h"

namespace gyrocal {

PlanCheckOutcome CheckPlanFiles(const PlanCheckRequest& r) {
  PlanCheckOutcome out;
  if (IsImuPlanFile(r.plan_path)) {  // sensor: imu: sessions simulated from the nominal and fitted
    out.sensor = Sensor::kImu;
    out.imu_plan = ReadImuPlan(r.plan_path);
    out.imu = CheckImuPlan(out.imu_plan, ReadTriadOrGyroSpec(r.spec_path));
    return out;
  }
  out.plan = ReadPlan(r.plan_path, r.max_samples);
  const Plan& plan = out.plan;
  out.sensor = plan.sensor;
  if (plan.sensor == Sensor::kSingle) {
    const TermSettings terms = MergedTerms(plan, r.fix, r.free, r.option_prefix);
    out.gyros.push_back(CheckPlan(plan, ReadSpec(r.spec_path), r.observations, &terms));
    return out;
  }
  // A triad: each gyro's check with its plan (a triad's spec, or one gyro's for all three).
  const TriadSpec triad = ReadTriadOrGyroSpec(r.spec_path);
  const std::array<TermSettings, kTriadAxes> terms = MergedTriadTerms(plan, r.fix, r.free, r.option_prefix);
  for (int i = 0; i < kTriadAxes; ++i)
    out.gyros.push_back(CheckPlan(GyroPlan(plan, i), triad.axes[i], r.observations, &terms[i]));
  return out;
}

}  // namespace gyrocal
