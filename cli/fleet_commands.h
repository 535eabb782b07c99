// fleet_commands.h: gyrocal fleet add|list|history|lot|chart|calibrate|add-failure, one
// short file each over fleet/ (docs/fleet.md).
#pragma once

#include <string>
#include <vector>

#include "cli.h"
#include "fleet/lot.h"

namespace gyrocal::cli {

// The database (its file, for SQLite) is an input of every fleet command: an
// output option (--out) naming it, by any spelling or link, is refused.
void RefuseOutputsOverDatabase(const std::string& db, const po::variables_map& vm);
// An empty --serial or --lot would mean "all" (or "none"): refused, naming
// the option.
void RefuseEmptyValues(const po::variables_map& vm, const std::vector<std::string>& names);
// "--aql 0: must be a percentage in (0, 50)", as an Error (exit 2).
[[noreturn]] void BadOptionValue(const std::string& option, const std::string& value, const std::string& must);

// The control charts of a parameter (inline SVG): a section, and a page of it.
std::string ChartSection(const fleet::ParameterChart& chart);
std::string ChartPage(const fleet::ParameterChart& chart);
// The lot's page: its verdict and rule, the table of `fleet lot`, the units'
// reasons, and each judged parameter's charts over the lot.
std::string LotPage(const fleet::LotReport& report, const fleet::Registry& registry);
// The lot's table on stdout, as `fleet lot` prints it.
void PrintLotTable(const fleet::LotReport& report);

// fit --db D [--lot L]: the spec a fit writes goes to the registry once it
// is in place (AfterOutputs), as `fleet add` would add it.
struct FleetRegistration {
  std::string db, lot;
  void AddTo(po::options_description* desc);
  // Before the fit: the database and lot checked (a bad --db costs no fit).
  // After the outputs: out_path registered; an Error then says the spec is
  // written but not registered.
  void Schedule(const po::variables_map& vm, const std::string& out_path);
};

// A fleet command that writes the registry, run so that a refusal (an
// Error or a bad option) that finds the registry unchanged says "nothing
// written", as every refusal of gyrocal does.
int RunFleetWriter(int (*run)(int, char**), int argc, char** argv);

int RunFleetAdd(int argc, char** argv);
int RunFleetAddFailure(int argc, char** argv);
int RunFleetInit(int argc, char** argv);
int RunFleetList(int argc, char** argv);
int RunFleetHistory(int argc, char** argv);
int RunFleetLot(int argc, char** argv);
int RunFleetCalibrate(int argc, char** argv);
int RunFleetChart(int argc, char** argv);

}  // namespace gyrocal::cli
