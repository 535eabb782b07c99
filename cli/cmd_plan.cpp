// gyrocal plan check --plan P --spec S [--format table|json] [--bin-s S]
#include <cstdio>

#include "calib/error.h"
#include "calib/plan.h"
#include "calib/spec.h"
#include "cli.h"
#include "estimators/fit.h"
#include "io/plan_io.h"
#include "io/spec_io.h"

namespace gyrocal::cli {

int RunPlan(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) != "check") {
    if (argc >= 2 && (std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h")) {
      std::printf("usage: gyrocal plan <subcommand> [options]   (gyrocal plan <subcommand> --help)\n\n"
                  "subcommands:\n"
                  "  check   predicted 1-sigma of every parameter from the plan and a nominal spec,\n"
                  "          and the parameters the plan leaves undetermined\n");
      return 0;
    }
    throw Error("usage: gyrocal plan check --plan P --spec S [--format table|json]");
  }
  po::options_description desc("options");
  std::string plan_path, spec_path, format = "table";
  ObservationOptions obs_options;
  desc.add_options()
      ("plan", po::value(&plan_path)->required(), "test plan (YAML)")
      ("spec", po::value(&spec_path)->required(), "nominal spec: parameter values and noise terms")
      ("format", po::value(&format)->default_value("table"), "table or json")
      ("bin-s", po::value(&obs_options.bin_s)->default_value(60.0), "bin length, as for gyrocal fit");
  po::variables_map vm;
  if (!ParseOptions(argc - 1, argv + 1, "gyrocal plan check --plan P --spec S [--format table|json]", desc, &vm))
    return 0;
  if (format != "table" && format != "json") throw Error("--format: '" + format + "' is not table or json");
  const Plan plan = ReadPlan(plan_path);
  const Spec spec = ReadSpec(spec_path);
  const PlanCheck check = CheckPlan(plan, spec, obs_options);
  if (format == "json") {
    nlohmann::ordered_json j;
    j["plan"] = plan_path;
    j["spec"] = spec_path;
    j["bins"] = check.bins;
    auto& p = j["parameters"] = nlohmann::ordered_json::object();
    for (size_t k = 0; k < kParams.size(); ++k) {
      if (check.sigma[k])
        p[kParams[k].key] = {{"sigma", *check.sigma[k]}};
      else
        p[kParams[k].key] = {{"undetermined", true}};
    }
    std::printf("%s\n", j.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace).c_str());
    return 0;
  }
  std::printf("%-27s %14s  %s\n", "parameter", "1-sigma", "unit");
  std::string undetermined;
  for (size_t k = 0; k < kParams.size(); ++k) {
    if (!check.sigma[k]) {
      undetermined += std::string(undetermined.empty() ? "" : ", ") + kParams[k].key;
      continue;
    }
    std::printf("%-27s %14.4g  %s\n", kParams[k].key, *check.sigma[k], kParams[k].unit);
  }
  if (!undetermined.empty()) std::printf("undetermined by this plan: %s\n", undetermined.c_str());
  return 0;
}

}  // namespace gyrocal::cli
