// fleet_commands.h: gyrocal fleet add|list|history|lot|add-failure, one
// short file each over fleet/ (docs/fleet.md).
#pragma once

namespace gyrocal::cli {

int RunFleetAdd(int argc, char** argv);
int RunFleetAddFailure(int argc, char** argv);
int RunFleetList(int argc, char** argv);
int RunFleetHistory(int argc, char** argv);
int RunFleetLot(int argc, char** argv);

}  // namespace gyrocal::cli
