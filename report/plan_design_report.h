// plan_design_report.h: what `gyrocal plan design` writes: the report (a
// Markdown table, or JSON) and the designed plan commented with the reason
// for each station.
#pragma once

#include <string>

#include "estimators/plan_design.h"

namespace gyrocal {

std::string PlanDesignMarkdown(const PlanDesign& design, const Limits& limits, double budget_s);
// {total_h, budget_h, needs_all_h, coverage_k, limits: [{name, nominal,
// limit, sigma, margin, ratio, decided, verdict, needs_h, needs_why,
// base_ratio}], stations: [{id, mount, table_rate_deg_s, duration_s, allan,
// reason}], notes}.
std::string PlanDesignJson(const PlanDesign& design, const Limits& limits, double budget_s);
// The plan (io/plan_io.h PlanToYaml) with a comment before each station.
std::string CommentedPlanYaml(const PlanDesign& design);

}  // namespace gyrocal
