// import_summary.h: what `gyrocal import` found, per station: its span,
// samples, missing samples, measured and commanded table rate, temperature;
// then the plateaus that matched no station.
#pragma once

#include <string>

#include "io/log_import.h"
#include "io/triad_import.h"

namespace gyrocal {

std::string ImportSummaryText(const Plan& plan, const ImportResult& result);
std::string ImportSummaryMarkdown(const Plan& plan, const ImportResult& result);

// A triad's import as Markdown: the log, how the stations were found, per
// station its span, rows, the three gyros' mean rates and the table rate the
// plan commands; then each saturated station and column.
std::string TriadImportSummaryMarkdown(const Plan& triad_plan, const TriadImportResult& result);

}  // namespace gyrocal
