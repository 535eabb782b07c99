// gyrocal fleet init --db D: the registry created, or migrated to this
// version's schema, and nothing else.
#include <cstdio>
#include <string>

#include "cli.h"
#include "fleet/registry.h"
#include "fleet_commands.h"

namespace gyrocal::cli {

// Creates the registry, or migrates it to this version's schema: what a
// writer checks before its work (calibrate_many before any fit).
int RunFleetInit(int argc, char** argv) {
  po::options_description desc("options");
  std::string db;
  desc.add_options()("db", po::value(&db)->required(), "the registry: sqlite:PATH or postgresql://...");
  po::variables_map vm;
  if (!ParseOptions(argc, argv, "gyrocal fleet init --db D", desc, &vm)) return 0;
  fleet::RefuseNonDatabase(db);
  const fleet::Registry registry(db, true);
  std::printf("registry %s at schema version %d\n", db.c_str(), registry.SchemaVersion());
  return 0;
}

}  // namespace gyrocal::cli
