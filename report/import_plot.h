// import_plot.h: `gyrocal import --plot`: the logs' measured table rate and
// gyro output over time, with the stations found shaded and labelled, to
// check by eye what the segmentation took (and what it left out).
#pragma once

#include <string>

#include "io/log_import.h"
#include "io/triad_import.h"

namespace gyrocal {

// One SVG: the table rate above (when the logs have one), the gyro output
// (deg/s) below, on the canonical file's time axis, at most about 2000
// points per curve (means of the scan's blocks).
std::string ImportPlotSvg(const Plan& plan, const ImportResult& result);

// A triad's import: the three gyros' rates (deg/s) over the log's time, with
// the stations found shaded, at most about 2000 points per curve (means of
// consecutive rows); the temperature below where the log has one.
std::string TriadImportPlotSvg(const Plan& triad_plan, const TriadImportResult& result);

}  // namespace gyrocal
