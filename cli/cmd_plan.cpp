// gyrocal plan check --plan P --spec S [--format table|json] [--bin-s S]
#include <cstdio>

#include "calib/error.h"
#include "calib/plan.h"
#include "calib/spec.h"
#include "cli.h"
#include "estimators/fit.h"
#include "io/imu_io.h"
#include "io/plan_io.h"
#include "io/spec_io.h"
#include "io/calibration_io.h"
#include "io/triad_spec_io.h"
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
  std::string plan_path, spec_path, format = "table";
  ObservationOptions obs_options;
  TermOptions term_options;
  desc.add_options()
      ("plan", po::value(&plan_path)->required(), "test plan (YAML)")
      ("spec", po::value(&spec_path)->required(), "nominal spec: parameter values and noise terms")
      ("format", po::value(&format)->default_value("table"), "table or json")
      ("bin-s", po::value(&obs_options.bin_s)->default_value(60.0), "bin length, as for gyrocal fit");
  term_options.AddTo(&desc);
  po::variables_map vm;
  if (!ParseOptions(argc - 1, argv + 1, "gyrocal plan check --plan P --spec S [--format table|json] [--fix NAME[=V]] [--free NAME]", desc, &vm))
    return 0;
  if (format != "table" && format != "json") throw Error("--format: '" + format + "' is not table or json");
  if (IsImuPlanFile(plan_path)) {  // sensor: imu: sessions simulated from the nominal and fitted
    const ImuPlan imu = ReadImuPlan(plan_path);
    std::fputs(ImuPlanCheckTable(CheckImuPlan(imu, ReadTriadOrGyroSpec(spec_path)), imu).c_str(), stdout);
    return 0;
  }
  const Plan plan = ReadCommandPlan(plan_path);
  const TermSettings terms = term_options.Merged(plan);
  if (plan.sensor == Sensor::kSingle) {
    const PlanCheck check = CheckPlan(plan, ReadSpec(spec_path), obs_options, &terms);
    std::fputs(format == "json" ? PlanCheckJson(check, plan_path, spec_path).c_str() : PlanCheckTable(check).c_str(),
               stdout);
    return 0;
  }
  // A triad: each gyro's check with its plan (a triad's spec, or one gyro's for all three).
  const TriadSpec triad = ReadTriadOrGyroSpec(spec_path);
  const std::array<TermSettings, 3> axis_terms = term_options.MergedTriad(plan);
  for (int i = 0; i < kTriadAxes; ++i) {
    const PlanCheck check = CheckPlan(GyroPlan(plan, i), triad.axes[i], obs_options, &axis_terms[i]);
    if (format == "json")
      std::printf("%s", PlanCheckJson(check, plan_path, spec_path, i).c_str());
    else
      std::printf("== gyro %s (input axis %s)\n%s", kTriadAxisNames[i], kUnitAxisNames[i], PlanCheckTable(check, i).c_str());
  }
  return 0;
}

}  // namespace gyrocal::cli
