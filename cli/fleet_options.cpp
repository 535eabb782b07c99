// The fleet commands' shared refusals of their options (fleet_commands.h).
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include "calib/error.h"
#include "cli.h"
#include "fleet/registry.h"
#include "fleet_commands.h"
#include "io/atomic_file.h"

namespace gyrocal::cli {

void RefuseOutputsOverDatabase(const std::string& db, const po::variables_map& vm) {
  const fleet::DbUrl u = fleet::ParseDbUrl(db);
  if (u.postgres) return;
  const std::vector<NamedPath> outputs = NamedPaths(vm, {"out", "report", "plot", "spec-out"});
  RefuseOutputsThatAreInputs(outputs, {{"--db", u.target}});
  // SQLite's files beside it, by name: they come and go while it is open.
  const auto resolved = [](const std::string& path) {
    std::error_code ec;
    const auto p = std::filesystem::weakly_canonical(std::filesystem::absolute(path, ec), ec);
    return ec ? path : p.string();
  };
  const std::string db_file = resolved(u.target);
  for (const NamedPath& o : outputs)
    for (const char* suffix : {"-wal", "-shm", "-journal"})
      if (!o.path.empty() && resolved(o.path) == db_file + suffix)
        throw Error(o.path, 0, o.option + " names the fleet database's own " + (suffix + 1) + " file beside --db " +
                                   u.target + ": give another output name. Nothing written");
}

void RefuseEmptyValues(const po::variables_map& vm, const std::vector<std::string>& names) {
  for (const std::string& name : names)
    if (vm.count(name) && vm[name].as<std::string>().empty())
      throw Error("--" + name + ": an empty value (an unset variable?); give one, or leave the option out");
}

void BadOptionValue(const std::string& option, const std::string& value, const std::string& must) {
  throw Error(option + " " + (value.empty() ? "''" : value) + ": must be " + must);
}

}  // namespace gyrocal::cli
