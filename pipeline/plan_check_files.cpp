#include "pipeline/plan_check_files.h"

#include <algorithm>

#include "calib/error.h"
#include "calib/simulate.h"
#include "calib/triad.h"
#include "io/calibration_io.h"
#include "io/imu_io.h"
#include "io/plan_io.h"
#include "io/spec_io.h"
#include "pipeline/fit_files.h"

namespace gyrocal {

namespace {

// An IMU session's check simulates and fits sessions of the plan's shape
// with the plan's own terms and pose statistics: a term setting or a bin
// length it would not use is refused, not dropped without a word.
void RefuseSettingsAnImuCheckIgnores(const PlanCheckRequest& r) {
  const std::string& o = r.option_prefix;
  const char* why = ": an IMU session's check (sensor: imu) takes the terms of its plan; set them there";
  if (!r.fix.empty()) throw Error(r.plan_path, 0, o + "fix " + r.fix[0] + why);
  if (!r.free.empty()) throw Error(r.plan_path, 0, o + "free " + r.free[0] + why);
  if (r.observations.bin_s != ObservationOptions{}.bin_s)
    throw Error(r.plan_path, 0, o + "bin-s: an IMU session's check (sensor: imu) bins no stations; leave it out");
}

}  // namespace

PlanCheckOutcome CheckPlanFiles(const PlanCheckRequest& r) {
  PlanCheckOutcome out;
  if (IsImuPlanFile(r.plan_path)) {  // sensor: imu: sessions simulated from the nominal and fitted
    RefuseSettingsAnImuCheckIgnores(r);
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
    const Spec nominal = ReadSpec(r.spec_path);
    RequireNoise(nominal, r.spec_path, -1);
    out.gyros.push_back(CheckPlan(plan, nominal, r.observations, &terms));
    return out;
  }
  // A triad: each gyro's check with its plan (a triad's spec, or one gyro's for all three).
  const TriadSpec triad = ReadTriadOrGyroSpec(r.spec_path);
  const std::array<TermSettings, kTriadAxes> terms = MergedTriadTerms(plan, r.fix, r.free, r.option_prefix);
  for (int i = 0; i < kTriadAxes; ++i) {
    RequireNoise(triad.axes[i], r.spec_path, i);
    out.gyros.push_back(CheckPlan(GyroPlan(plan, i), triad.axes[i], r.observations, &terms[i]));
  }
  return out;
}

}  // namespace gyrocal
