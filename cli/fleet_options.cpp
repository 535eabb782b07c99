// The fleet commands' shared refusals of their options (fleet_commands.h).
#include <unistd.h>

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <system_error>
#include <vector>

#include "calib/error.h"
#include "cli.h"
#include "fleet/registry.h"
#include "fleet/spec_record.h"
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
      throw Error("--" + name + ": an empty value (an unset variable?); give one, or leave the option out; nothing written");
}

void FleetRegistration::AddTo(po::options_description* desc) {
  desc->add_options()
      ("db", po::value(&db), "add the fitted spec to this fleet registry (sqlite:PATH, made when new)")
      ("lot", po::value(&lot), "with --db: the unit's lot");
}

void FleetRegistration::Schedule(const po::variables_map& vm, const std::string& out_path) {
  if (vm.count("lot") && !vm.count("db"))
    throw Error("--lot: only with --db (the registry the spec goes to); nothing written");
  if (!vm.count("db")) return;
  RefuseEmptyValues(vm, {"db", "lot"});
  fleet::RefuseNonDatabase(db);
  RefuseOutputsOverDatabase(db, vm);
  const fleet::DbUrl u = fleet::ParseDbUrl(db);
  if (!u.postgres && !std::filesystem::exists(u.target)) {  // made after the fit: its folder must take it
    const std::filesystem::path folder = std::filesystem::absolute(u.target).parent_path();
    std::error_code ec;
    if (!std::filesystem::is_directory(folder, ec) || ::access(folder.c_str(), W_OK) != 0)
      throw Error(u.target, 0, "--db: the folder " + folder.string() + " does not exist or cannot be written: the "
                                   "registry could not be made there; nothing written");
  }
  // The spec records the lot (provenance.lot) whether or not the registry
  // then takes it: the outputs are in place before the registration.
  AfterOutputs([db = db, lot = lot, out_path] {
    std::string hint = "; nothing was added to the registry";
    try {
      const fleet::SpecRecord record = fleet::ReadSpecRecord(out_path, lot);
      fleet::Registry registry(db, true);
      const std::optional<fleet::Registry::Unit> unit = registry.UnitOf(record.serial, record.model);
      if (unit && !unit->lot.empty() && !lot.empty() && unit->lot != lot)
        hint += " (its provenance.lot is " + QuotedField(lot) + "; if the unit's lot is " + QuotedField(unit->lot) +
                ", fit again with --lot " + unit->lot + ")";
      const fleet::AddResult a = registry.Add(record, NowUtc());
      std::printf("%s %s: calibration #%lld of unit %s in %s\n",
                  a.outcome == fleet::AddOutcome::kAdded ? "registered" : "already registered", out_path.c_str(),
                  static_cast<long long>(a.calibration_id), record.serial.c_str(), db.c_str());
    } catch (const Error& e) {
      // What registers it then: a serial first, where the spec has none.
      const bool no_serial = std::string(e.what()).find("names no serial") != std::string::npos;
      throw Error(out_path + " is written but not registered in " + db + ": " + e.what() +
                  (no_serial ? "; fit again with --serial S (or set gyro.serial in the spec, then gyrocal fleet add)"
                             : hint));
    }
  });
}

namespace {

bool SaysNothingWritten(std::string what) {
  for (char& c : what) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return what.find("nothing written") != std::string::npos;
}

}  // namespace

int RunFleetWriter(int (*run)(int, char**), int argc, char** argv) {
  const int64_t changes = fleet::Registry::ChangesCommitted();
  const auto unchanged = [changes](const char* what) {
    return fleet::Registry::ChangesCommitted() == changes && !SaysNothingWritten(what);
  };
  try {
    return run(argc, argv);
  } catch (const Error& e) {
    if (!unchanged(e.what())) throw;
    throw Error(e.file(), e.line(), e.problem() + "; nothing written");
  } catch (const po::error& e) {
    if (!unchanged(e.what())) throw;
    throw po::error(std::string(e.what()) + "; nothing written");
  }
}

void BadOptionValue(const std::string& option, const std::string& value, const std::string& must) {
  throw Error(option + " " + (value.empty() ? "''" : value) + ": must be " + must);
}

}  // namespace gyrocal::cli
