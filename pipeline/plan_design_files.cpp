#include "pipeline/plan_design_files.h"

#include <algorithm>
#include <string>
#include <vector>

#include "calib/error.h"
#include "calib/params.h"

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

// A fitted spec as the nominal bounds the flicker its data did not show (B
// under 19 deg/h from a 40 s still start): designed at zero, the plan's
// bias sigma came out white noise's, 0.33 deg/h, where a B of 10 gives 3.9.
// B, which sets the bias's floor, is designed at its bound, with a note
// (gyro: "" for one gyro's). K's and the Markov terms' bounds from a short
// record are far above any part's (K under 580 deg/h/sqrt(h) from 40 s),
// and are left at zero, as plan check leaves them.
void BoundForUnshownFlicker(Spec* gyro, const std::string& gyro_name, std::vector<std::string>* notes) {
  Estimate& e = gyro->noise[kB_deg_h];
  if (!e.undetermined || !e.upper_bound || !(*e.upper_bound > 0) || e.value > 0) return;
  e.value = *e.upper_bound;
  notes->push_back(gyro_name + "the nominal's B_deg_h is not determined (its data bound it): the plan is designed "
                   "at its bound, " + MessageNumber(*e.upper_bound) + " deg/h");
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
  Spec gyro = nominal.gyro;
  std::vector<std::string> notes;
  if (nominal.sensor != Sensor::kSingle || TriadLimits(out.limits)) {
    triad = GyrosAsTriad(nominal);
    for (int i = 0; i < kTriadAxes; ++i)
      BoundForUnshownFlicker(&triad->axes[i], std::string("gyro ") + kTriadAxisNames[i] + ": ", &notes);
  } else {
    BoundForUnshownFlicker(&gyro, "", &notes);
  }
  in.nominal = triad ? &triad->axes[0] : &gyro;
  in.triad = triad ? &*triad : nullptr;
  in.limits = &out.limits;
  in.nominal_path = r.spec_path;
  in.base = base ? &*base : nullptr;
  out.design = DesignPlan(in);
  out.design.notes.insert(out.design.notes.begin(), notes.begin(), notes.end());
  return out;
}

}  // namespace gyrocal
