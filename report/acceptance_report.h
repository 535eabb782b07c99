// acceptance_report.h: the Markdown acceptance report.
#pragma once

#include <string>

#include "calib/accept.h"

namespace gyrocal {

// The Markdown report: a row per limit, the overall verdict, the spec's
// provenance.
std::string AcceptanceReport(const Spec& spec, const std::string& spec_path, const Limits& limits,
                             const Acceptance& acceptance);

}  // namespace gyrocal
