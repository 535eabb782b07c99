// import_summary.h: what `gyrocal import` found, per station: its span,
// samples, missing samples, measured and commanded table rate, temperature;
// then the plateaus that matched no station.
#pragma once

#include <string>

#include "io/log_import.h"

namespace gyrocal {

std::string ImportSummaryText(const Plan& plan, const ImportResult& result);
std::string ImportSummaryMarkdown(const Plan& plan, const ImportResult& result);

}  // namespace gyrocal
