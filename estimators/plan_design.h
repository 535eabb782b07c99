// plan_design.h: the shortest test of one gyro or a triad that decides
// acceptance (docs/plan-design.md). The evaluation is plan check's
// (CheckPlan, a triad's gyro by gyro): each limit's predicted sigma at the
// nominal, judged by the limits' own rule (calib/accept.h Judge, JudgeTriad).
#pragma once

#include <array>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "calib/accept.h"
#include "calib/lab_equipment.h"
#include "calib/observations.h"
#include "calib/plan.h"
#include "calib/spec.h"
#include "calib/triad.h"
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

// A row of the judgement: one per limit of a single gyro's limits; a
// triad's "all." limit gives a row per gyro and inter_axis_angle_deg one
// per pair of axes (JudgeTriad's rows), each named as accept names it.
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
// A triad's limits at its gyros' plan checks (x, y, z). The largest g-term
// (g_sensitivity_deg_s_per_g) is decided when every linear g-term is: its
// row is the term furthest from a decision.
LimitsAtPlan JudgeAtTriadPlan(const std::array<PlanCheck, kTriadAxes>& checks, const TriadSpec& nominal,
                              const Limits& limits);

// The time a plan takes: its stations back to back, and a table move
// between each two.
double PlanTime_s(const Plan& plan, const LabEquipment& equipment);

struct DesignInputs {
  const Spec* nominal = nullptr;
  // A triad's design (a plan of sensor: triad) when set: each gyro's
  // nominal; `nominal` is then gyro x's.
  const TriadSpec* triad = nullptr;
  std::string nominal_path;  // the nominal's file, for messages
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
  // Per row of at_budget (a limit of the file, or one of its gyros or
  // pairs): the least time at which the design decides it, or none
  // (needs_why says why).
  std::vector<std::optional<double>> needs_s;
  std::vector<std::string> needs_why;
  std::optional<double> needs_all_s;  // every designable limit decided
  std::optional<LimitsAtPlan> base;   // the base plan as given
  double base_total_s = 0;
  std::vector<std::string> notes;
};

// Throws Error when the budget is shorter than the smallest plan that
// determines the limits, or for a base plan of the other sensor.
PlanDesign DesignPlan(const DesignInputs& in);

}  // namespace gyrocal
