// fleet_commands.h: gyrocal fleet add|list|history|lot|chart|calibrate|add-failure, one
// short file each over fleet/ (docs/fleet.md).
#pragma once

#include <string>

#include "fleet/lot.h"

namespace gyrocal::cli {

// Both control charts of a parameter in one HTML page (inline SVG).
std::string ChartPage(const fleet::ParameterChart& chart);

int RunFleetAdd(int argc, char** argv);
int RunFleetAddFailure(int argc, char** argv);
int RunFleetList(int argc, char** argv);
int RunFleetHistory(int argc, char** argv);
int RunFleetLot(int argc, char** argv);
int RunFleetCalibrate(int argc, char** argv);
int RunFleetChart(int argc, char** argv);

}  // namespace gyrocal::cli
