// gyrocal fleet list --db D [--lot L] [--serial S]
#include <cstdio>
#include <string>

#include "cli.h"
#include "fleet/registry.h"
#include "fleet_commands.h"

namespace gyrocal::cli {

int RunFleetList(int argc, char** argv) {
  po::options_description desc("options");
  std::string db, lot, serial;
  desc.add_options()
      ("db", po::value(&db)->required(), "the registry: sqlite:PATH")
      ("lot", po::value(&lot), "only this lot's units")
      ("serial", po::value(&serial), "only this unit");
  po::variables_map vm;
  if (!ParseOptions(argc, argv, "gyrocal fleet list --db D [--lot L] [--serial S]", desc, &vm)) return 0;
  RefuseEmptyValues(vm, {"lot", "serial"});
  const fleet::Registry registry(db, false);
  std::printf("%-6s %-14s %-12s %-10s %-6s %-10s %-6s %s\n", "id", "serial", "model", "lot", "sensor", "test_date",
              "params", "spec_sha256");
  for (const fleet::CalibrationRow& c : registry.Calibrations(lot, serial))
    std::printf("%-6lld %-14s %-12s %-10s %-6s %-10s %-6lld %.12s\n", static_cast<long long>(c.id), c.serial.c_str(),
                c.model.empty() ? "-" : c.model.c_str(), c.lot.empty() ? "-" : c.lot.c_str(), c.sensor.c_str(),
                c.test_date.c_str(), static_cast<long long>(c.parameters), c.spec_sha256.c_str());
  for (const fleet::FailedJob& f : registry.Failures())
    if ((lot.empty() || f.lot == lot) && (serial.empty() || f.serial == serial))
      std::printf("failed job: %s (lot %s) %s %s: %s\n", f.serial.c_str(), f.lot.empty() ? "-" : f.lot.c_str(),
                  f.plan.c_str(), f.data.c_str(), f.error.c_str());
  return 0;
}

}  // namespace gyrocal::cli
