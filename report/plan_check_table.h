// plan_check_table.h: what `gyrocal plan check` prints: the predicted
// 1-sigma of each parameter, as a table or as JSON.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "estimators/fit.h"

namespace gyrocal {

// sigma: the model a fit uses when the gyro shows no optional term;
// sigma_all_terms: every term the plan determines; what each term costs.
// triad_axis >= 0: one gyro of a triad, its keys in the triad's names.
std::string PlanCheckTable(const PlanCheck& check, int triad_axis = -1);
// The same as JSON, naming the plan and spec files.
std::string PlanCheckJson(const PlanCheck& check, const std::string& plan_path, const std::string& spec_path,
                          int triad_axis = -1);
nlohmann::ordered_json PlanCheckJsonObject(const PlanCheck& check, const std::string& plan_path,
                                           const std::string& spec_path, int triad_axis = -1);
// A triad's three checks as one document, {"x": ..., "y": ..., "z": ...},
// each gyro's as PlanCheckJson gives it (three documents back to back were
// no JSON a reader takes).
std::string TriadPlanCheckJson(const std::vector<PlanCheck>& gyros, const std::string& plan_path,
                               const std::string& spec_path);

}  // namespace gyrocal
