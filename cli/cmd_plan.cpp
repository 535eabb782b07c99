// gyrocal plan check --plan P --spec S [--format table|json] [--bin-s S]
#include <cstdio>

#include "calib/error.h"
#include "calib/observations.h"
#include "calib/plan.h"
#include "calib/triad.h"
#include "cli.h"
#include "pipeline/plan_check_files.h"
#include "report/imu_table.h"
#include "report/plan_check_table.h"

namespace gyrocal::cli {

int RunPlan(int argc, char** argv) {
  if (argc >= 2 && std::string(argv[1]) == "design") return RunPlanDesign(argc - 1, argv + 1);
  if (argc < 2 || std::string(argv[1]) != "check") {
    if (argc >= 2 && (std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h")) {
      std::printf("usage: gyrocal plan <subcommand> [options]   (gyrocal plan <subcommand> --help)\n\n"
                  "subcommands:\n"
                  "  check   predicted 1-sigma of every parameter from the plan and a nominal spec,\n"
                  "          and the parameters the plan leaves undetermined\n"
                  "  design  the shortest plan that decides a limits file at a nominal, within a budget\n");
      return 0;
    }
    throw Error("usage: gyrocal plan check --plan P --spec S [--format table|json]");
  }
  po::options_description desc("options");
  std::string plan_path, format = "table";
  ObservationOptions obs_options;
  TermOptions term_options;
  NominalSpecOption nominal;
  desc.add_options()("plan", po::value(&plan_path)->required(), "test plan (YAML)");
  nominal.AddTo(&desc, "nominal spec: parameter values and noise terms");
  desc.add_options()("format", po::value(&format)->default_value("table"), "table or json")
      ("bin-s", po::value(&obs_options.bin_s)->default_value(60.0), "bin length, as for gyrocal fit");
  term_options.AddTo(&desc);
  po::variables_map vm;
  if (!ParseOptions(argc - 1, argv + 1, "gyrocal plan check --plan P --spec S [--format table|json] [--fix NAME[=V]] [--free NAME]", desc, &vm))
    return 0;
  if (format != "table" && format != "json") throw Error("--format: '" + format + "' is not table or json");
  const std::string spec_path = nominal.Path();
  PlanCheckRequest request;
  request.plan_path = plan_path, request.spec_path = spec_path, request.max_samples = PlanMaxSamples();
  request.fix = term_options.fix, request.free = term_options.free, request.observations = obs_options;
  const PlanCheckOutcome check = CheckPlanFiles(request);
  if (check.sensor == Sensor::kImu) {
    std::fputs(format == "json" ? (ImuPlanCheckJson(check.imu).dump(2) + "\n").c_str()
                                : ImuPlanCheckTable(check.imu, check.imu_plan).c_str(),
               stdout);
    return 0;
  }
  if (format == "json") {
    std::fputs((check.sensor == Sensor::kTriad ? TriadPlanCheckJson(check.gyros, plan_path, spec_path)
                                               : PlanCheckJson(check.gyros[0], plan_path, spec_path))
                   .c_str(),
               stdout);
    return 0;
  }
  for (size_t i = 0; i < check.gyros.size(); ++i) {
    const int axis = check.sensor == Sensor::kTriad ? static_cast<int>(i) : -1;  // a triad's gyro names its keys
    if (axis >= 0) std::printf("== gyro %s (input axis %s)\n", kTriadAxisNames[axis], kUnitAxisNames[axis]);
    std::fputs(PlanCheckTable(check.gyros[i], axis).c_str(), stdout);
  }
  return 0;
}

}  // namespace gyrocal::cli
