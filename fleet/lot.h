// lot.h: a lot's capability and acceptance against a limits file, and a
// unit's history with its drift and recalibration date (docs/fleet.md).
#pragma once

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

#include "calib/accept.h"
#include "fleet/registry.h"
#include "fleet/statistics.h"

namespace gyrocal::fleet {

// How a lot is accepted: every unit PASS (each at its latest calibration,
// by the limits' rule), or the variables plan of statistics.h
// (VariablesPlanK) on each judged quantity at the stated AQL.
enum class LotRule { kEveryUnit, kVariables };
struct LotRuleOptions {
  LotRule rule = LotRule::kEveryUnit;
  double aql = 0.01;  // a fraction nonconforming
  double producer_risk = 0.05;
};

struct LotParameter {
  std::string name, unit, limit_text;
  double lo = 0, hi = 0;
  Capability capability;                 // over the units that measured it
  std::vector<std::string> outside;      // serials whose acceptance of it FAILs
  std::vector<std::string> inconclusive; // ... is INCONCLUSIVE
  std::vector<std::string> outliers;     // more than 4 sd from the others
  std::vector<std::string> not_measured; // undetermined or held (--fix): not in the statistics
  // The variables plan: k for this quantity's n, the quality indices, and
  // its verdict (INCONCLUSIVE when fewer than 3 units measured it).
  std::optional<double> plan_k, q_upper, q_lower;
  Verdict plan_verdict = Verdict::kPass;
  std::string plan_reason;  // why no Q was computed (fewer than 3 units, sd 0), else empty
};

struct LotUnit {
  std::string serial, test_date;
  int64_t calibration_id = 0;
  Verdict verdict = Verdict::kPass;
  // Why the unit's verdict is not its rows' (its spec's warnings made a
  // PASS INCONCLUSIVE: Acceptance::overall_reason), else empty.
  std::string reason;
};

struct LotReport {
  std::string lot, rule;
  LotRuleOptions options;
  int n = 0;
  Verdict verdict = Verdict::kPass;
  std::vector<LotParameter> parameters;  // one per quantity the limits judge
  std::vector<LotUnit> units;
};

// The lot's units, each at its latest calibration, judged against the
// limits (calib/accept.h, the limits' own rule) with the result recorded
// in the registry. The lot's rule: PASS when every unit PASSes, FAIL when
// any FAILs, else INCONCLUSIVE. Throws Error for an empty lot or limits
// that do not fit its specs (nothing recorded then).
// With the variables plan the lot's verdict is the plan's: FAIL when a
// quantity's index falls short of k, INCONCLUSIVE when one lacks 3 units,
// else PASS; the units' verdicts are still given and recorded.
LotReport EvaluateLot(Registry* registry, const std::string& lot, const Limits& limits, const LotRuleOptions& rule,
                      const std::string& limits_sha256, const std::string& now_utc);
nlohmann::ordered_json LotToJson(const LotReport& report);

struct HistoryPoint {
  std::string test_date;
  int64_t calibration_id = 0;
  ParameterRow parameter;
};

struct ParameterHistory {
  std::string name, unit;
  std::vector<HistoryPoint> points;
  std::optional<Drift> drift;           // from the calibrations that measured it with a sigma
  std::optional<Limit> limit;           // the limits' key for it, where given
  std::optional<int64_t> recalibration_day;
  int measured = 0;        // calibrations that measured it with a sigma
  int measured_dates = 0;  // their distinct test dates (a drift needs two)
};

struct UnitHistory {
  std::string serial, model, sensor;
  std::vector<CalibrationRow> calibrations;
  std::vector<ParameterHistory> parameters;
  double coverage_k = 2;
  bool with_limits = false;  // judged against limits (else no recalibration dates)
  // The earliest of its parameters' recalibration days, and which.
  std::optional<int64_t> recalibration_day;
  std::string recalibration_parameter;
};

// One unit (serial and model): model none takes the serial's only unit.
// limits may be null (no recalibration dates then). Throws Error for a
// serial the registry does not hold, and for one that names several units
// (models) when no model is given, listing them.
UnitHistory HistoryOf(const Registry& registry, const std::string& serial, const std::optional<std::string>& model,
                      const Limits* limits);
nlohmann::ordered_json HistoryToJson(const UnitHistory& history);

// One parameter's control charts over the registry's calibrations (of a
// lot, or all), in test-date order: the measured values (value or
// not_significant) only. Throws Error when fewer than two are measured.
struct ParameterChart {
  std::string name, unit, lot;
  std::vector<Registry::ParameterPoint> points;
  ControlChart chart;
};
ParameterChart ChartOfParameter(const Registry& registry, const std::string& name, const std::string& lot);
nlohmann::ordered_json ChartToJson(const ParameterChart& chart);

// The limit that judges a parameter: its own key, all.<key> for a triad's
// x.<key>, inter_axis_angle_deg for its inter_axis_angle_xy_deg.
std::optional<Limit> LimitOfParameter(const Limits& limits, const std::string& name);

}  // namespace gyrocal::fleet
