#include "pipeline/plan_design_files.h"

#include <algorithm>

#include "io/calibration_io.h"
#include "io/equipment_io.h"
#include "io/limits_io.h"
#include "io/plan_io.h"

namespace gyrocal {

namespace {

// Whether the limits judge a triad: every key a triad's (x., all., the
// triad's own); a mix is one gyro's design, which names the triad's key.
bool TriadLimits(const Limits& limits) {
  return !limits.limits.empty() && std::all_of(limits.limits.begin(), limits.limits.end(),
                     [](const Limit& l) { return IsTriadLimitKey(l.key); });
}

}  // namespace

PlanDesignOutcome DesignPlanFiles(const PlanDesignRequest& r) {
  PlanDesignOutcome out;
  const Calibration nominal = ReadCalibration(r.spec_path);
  out.limits = ReadLimits(r.limits_path);
  std::optional<Plan> base;
  if (!r.base_path.empty()) base = ReadPlan(r.base_path, r.max_samples);
  DesignInputs in = r.inputs;
  if (!r.equipment_path.empty()) in.equipment = ReadLabEquipment(r.equipment_path);
  std::optional<TriadSpec> triad;
  if (nominal.sensor != Sensor::kSingle || TriadLimits(out.limits)) triad = GyrosAsTriad(nominal);
  in.nominal = triad ? &triad->axes[0] : &nominal.gyro;
  in.triad = triad ? &*triad : nullptr;
  in.limits = &out.limits;
  in.nominal_path = r.spec_path;
  in.base = base ? &*base : nullptr;
  out.design = DesignPlan(in);
  return out;
}

}  // namespace gyrocal
