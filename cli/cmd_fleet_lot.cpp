// gyrocal fleet lot --db D --lot L --limits LIMITS [--rule every-unit|variables] [--aql PCT] [--report lot.html]
//                   [--format table|json]
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>

#include "calib/error.h"
#include "cli.h"
#include "fleet/lot.h"
#include "fleet_commands.h"
#include "io/atomic_file.h"
#include "io/limits_io.h"
#include "io/sha256.h"

namespace gyrocal::cli {

int RunFleetLot(int argc, char** argv) {
  po::options_description desc("options");
  std::string db, lot, limits_path, format = "table", rule = "every-unit", report;
  fleet::LotRuleOptions options;
  double aql_pct = 100 * options.aql;
  desc.add_options()
      ("db", po::value(&db)->required(), "the registry: sqlite:PATH")
      ("lot", po::value(&lot)->required(), "the lot")
      ("limits", po::value(&limits_path)->required(), "procurement limits (gyrocal_limits: 1)")
      ("rule", po::value(&rule), "the lot's acceptance: every-unit (each unit PASS) or variables (a Z1.9-like plan)")
      ("aql", po::value(&aql_pct), "the variables plan's AQL, percent nonconforming (default 1)")
      ("report", po::value(&report), "the lot's page (HTML): the table and each parameter's control charts")
      ("format", po::value(&format), "table or json");
  po::variables_map vm;
  if (!ParseOptions(argc, argv,
                    "gyrocal fleet lot --db D --lot L --limits LIMITS [--rule every-unit|variables] [--aql PCT] "
                    "[--report lot.html] [--format table|json]",
                    desc, &vm))
    return 0;
  if (format != "table" && format != "json") BadOptionValue("--format", format, "table or json");
  if (rule != "every-unit" && rule != "variables") BadOptionValue("--rule", rule, "every-unit or variables");
  if (!(aql_pct > 0 && aql_pct < 50)) BadOptionValue("--aql", MessageNumber(aql_pct), "a percentage in (0, 50)");
  RefuseEmptyValues(vm, {"lot"});
  RefuseOutputsOverDatabase(db, vm);
  options.rule = rule == "variables" ? fleet::LotRule::kVariables : fleet::LotRule::kEveryUnit;
  options.aql = aql_pct / 100;
  const Limits limits = ReadLimits(limits_path);
  // Opened first: a report that cannot be written stops the run before the
  // lot's results are recorded.
  std::optional<AtomicOutput> page;
  if (!report.empty()) page.emplace(report);
  fleet::Registry registry(db, false);
  const fleet::LotReport r = fleet::EvaluateLot(&registry, lot, limits, options, Sha256OfFile(limits_path), NowUtc());
  if (page) {
    page->Write(LotPage(r, registry));
    page->Commit();
    SayWritten("gyrocal: wrote %s\n", report.c_str());
  }
  if (format == "json") std::cout << fleet::LotToJson(r).dump(2) << "\n";
  else PrintLotTable(r);
  return ExitCodeOf(r.verdict);
}

}  // namespace gyrocal::cli
