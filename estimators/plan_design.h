// plan_design.h: the shortest single-gyro test that decides acceptance
// (docs/plan-design.md). The evaluation is plan check's (CheckPlan): each
// limit's predicted sigma at the nominal, judged by the limits' own rule
// (calib/accept.h Judge).
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "calib/accept.h"
#include "calib/lab_equipment.h"
#include "calib/observations.h"
#include "calib/plan.h"
#include "calib/spec.h"
#include "estimators/fit.h"

namespace gyrocal {

// One limit at a plan: the nominal's value, the predicted sigma (none:
// undetermined), the distance to the nearest bound (negative outside),
// ratio = k sigma / |margin| (the design's criterion; infinite when
// undetermined), and the verdict the limits' rule gives.
struct LimitPrediction {
  Limit limit;
  double nominal = 0;
  std::optional<double> sigma;
  double margin = 0;
  double ratio = std::numeric_limits<double>::infinity();
  bool designable = true;  // false: no plan the design may write decides it (why)
  bool decided = false;    // PASS or FAIL at the predicted sigma
  Verdict verdict = Verdict::kInconclusive;
  std::string why;
};

struct LimitsAtPlan {
  std::vector<LimitPrediction> limits;
  int undetermined = 0;  // designable limits without a sigma
  double worst = 0;      // largest ratio over the designable limits with one
  int Decided() const;
};

// The limits judged at a plan check's sigmas (a parameter's `sigma`, or its
// `sigma_all_terms` when the term is optional and zero in the spec; a noise
// term's from the Allan station's prediction).
LimitsAtPlan JudgeAtPlan(const PlanCheck& check, const Spec& nominal, const Limits& limits);

// The time a plan takes: its stations back to back, and a table move
// between each two.
double PlanTime_s(const Plan& plan, const LabEquipment& equipment);

struct DesignInputs {
  const Spec* nominal = nullptr;
  const Limits* limits = nullptr;
  LabEquipment equipment;
  double budget_s = 0;
  const Plan* base = nullptr;     // only its stations' durations are chosen
  double sample_rate_hz = 100;    // of a plan designed without a base
  double max_s = 100 * 3600.0;    // needs_h is searched up to this time
  ObservationOptions observations;
};

struct PlanDesign {
  Plan plan;                        // at the budget
  std::vector<std::string> reasons;  // per station of plan
  double total_s = 0;
  LimitsAtPlan at_budget;           // CheckPlan of `plan`
  // Per limit (as in the limits file): the least time at which the design
  // decides it, or none (needs_why says why).
  std::vector<std::optional<double>> needs_s;
  std::vector<std::string> needs_why;
  std::optional<double> needs_all_s;  // every designable limit decided
  std::optional<LimitsAtPlan> base;   // the base plan as given
  double base_total_s = 0;
  std::vector<std::string> notes;
};

// Throws Error when the budget is shorter than the smallest plan that
// determines the limits, or for a triad.
PlanDesign DesignPlan(const DesignInputs& in);

}  // namespace gyrocal
