// plan_check_table.h: what `gyrocal plan check` prints: the predicted
// 1-sigma of each parameter, as a table or as JSON.
#pragma once

#include <string>

#include "estimators/fit.h"

namespace gyrocal {

// sigma: the model a fit uses when the gyro shows no optional term;
// sigma_all_terms: every term the plan determines; what each term costs.
std::string PlanCheckTable(const PlanCheck& check);
// The same as JSON, naming the plan and spec files.
std::string PlanCheckJson(const PlanCheck& check, const std::string& plan_path, const std::string& spec_path);

}  // namespace gyrocal
