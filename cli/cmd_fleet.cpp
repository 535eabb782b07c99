// gyrocal fleet add|list|history|lot|add-failure: the fleet registry.
//   gyrocal fleet add --db D [--lot L] SPEC...
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "fleet/registry.h"
#include "fleet_commands.h"

namespace gyrocal::cli {

int RunFleetAdd(int argc, char** argv) {
  // SPEC... as --spec SPEC: every word that is not an option or its value.
  std::vector<std::string> words{argv[0]};
  for (int i = 1; i < argc; ++i) {
    const std::string before = i > 1 ? argv[i - 1] : "";  // --spec S too, as --help shows it
    if (argv[i][0] != '-' && before != "--db" && before != "--lot" && before != "--spec") words.push_back("--spec");
    words.push_back(argv[i]);
  }
  std::vector<char*> args;
  for (auto& w : words) args.push_back(w.data());
  po::options_description desc("options");
  std::string db, lot;
  std::vector<std::string> specs;
  desc.add_options()
      ("db", po::value(&db)->required(), "the registry: sqlite:PATH (made when new)")
      ("lot", po::value(&lot), "the units' lot (else each spec's provenance.lot)")
      ("spec", po::value(&specs)->multitoken()->required(), "fitted spec files (gyro, triad or IMU)");
  po::variables_map vm;
  if (!ParseOptions(static_cast<int>(args.size()), args.data(), "gyrocal fleet add --db D [--lot L] SPEC...", desc, &vm))
    return 0;
  RefuseEmptyValues(vm, {"lot"});  // "" is not "each spec's provenance.lot"
  // Every spec read and checked (its unit's lot) before anything is written: a bad one adds none.
  std::vector<fleet::SpecRecord> records;
  for (const auto& s : specs) records.push_back(fleet::ReadSpecRecord(s, lot));
  fleet::AddSpecs(db, records, NowUtc(), [](const fleet::SpecRecord& r, const fleet::AddResult& a) {
    if (a.outcome == fleet::AddOutcome::kAdded)
      std::printf("added %s: calibration #%lld of unit %s (lot %s, %s, %zu parameters)\n", r.path.c_str(),
                  static_cast<long long>(a.calibration_id), r.serial.c_str(), r.lot.empty() ? "none" : r.lot.c_str(),
                  r.test_date.c_str(), r.parameters.size());
    else
      std::printf("already registered %s: calibration #%lld (%s)\n", r.path.c_str(),
                  static_cast<long long>(a.calibration_id),
                  a.outcome == fleet::AddOutcome::kSameSpec ? "the same spec" : "the same unit and data files");
  });
  return 0;
}

int RunFleetAddFailure(int argc, char** argv) {
  po::options_description desc("options");
  fleet::FailedJob job;
  std::string db;
  desc.add_options()
      ("db", po::value(&db)->required(), "the registry: sqlite:PATH")
      ("serial", po::value(&job.serial)->required(), "the unit's serial")
      ("lot", po::value(&job.lot), "its lot")
      ("job-plan", po::value(&job.plan)->required(), "the job's plan")
      ("job-data", po::value(&job.data)->required(), "the job's data")
      ("error", po::value(&job.error)->required(), "what went wrong");
  po::variables_map vm;
  if (!ParseOptions(argc, argv, "gyrocal fleet add-failure --db D --serial S [--lot L] --job-plan P --job-data D --error E",
                    desc, &vm))
    return 0;
  RefuseEmptyValues(vm, {"serial", "lot"});
  job.time_utc = NowUtc();
  fleet::Registry(db, true).RecordFailure(job);
  return 0;
}

int RunFleet(int argc, char** argv) {
  struct Sub {
    const char* name;
    int (*run)(int, char**);
    bool writes;  // a refusal that leaves the registry as it was says "nothing written"
  };
  static const Sub kSubs[] = {{"add", RunFleetAdd, true}, {"list", RunFleetList, false}, {"history", RunFleetHistory, false},
                              {"lot", RunFleetLot, true}, {"chart", RunFleetChart, false}, {"init", RunFleetInit, true},
                              {"calibrate", RunFleetCalibrate, true}, {"add-failure", RunFleetAddFailure, true}};
  if (argc >= 2)
    for (const Sub& s : kSubs)
      if (!std::strcmp(argv[1], s.name))
        return s.writes ? RunFleetWriter(s.run, argc - 1, argv + 1) : s.run(argc - 1, argv + 1);
  std::fprintf(argc >= 2 && !std::strcmp(argv[1], "--help") ? stdout : stderr,
               "usage: gyrocal fleet init|add|list|history|lot|chart|calibrate [options] (fleet CMD --help)\n");
  return argc >= 2 && !std::strcmp(argv[1], "--help") ? 0 : 2;
}

}  // namespace gyrocal::cli
