// acceptance_report.h: the Markdown acceptance report.
#pragma once

#include <string>

#include "calib/accept.h"

namespace gyrocal {

// The decision rule in words, as the report states it.
std::string DecisionRuleText(const Limits& limits);

// A g_sensitivity_deg_s_per_g row's value (deg/s/g) in deg/h/g too, the
// unit of the gyros' g-terms and of data sheets: " (1.73 +/- 0.05 deg/h/g)";
// "" for any other key.
std::string ValueInDegHPerG(const LimitResult& result);

// One limit's Markdown row: key, limit, value and sigma rounded to the
// sigma, margin, margin in sigmas, the probability of lying outside the
// limit, verdict, how it was judged.
std::string AcceptanceRow(const LimitResult& result);

// The Markdown report: a row per limit, the overall verdict, the spec's
// provenance.
std::string AcceptanceReport(const Spec& spec, const std::string& spec_path, const Limits& limits,
                             const Acceptance& acceptance);

}  // namespace gyrocal
