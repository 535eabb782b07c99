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

namespace {

std::string FormatG(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", x);
  return b;
}

nlohmann::ordered_json ParameterJson(const PlanCheck& check, size_t k) {
  if (check.fixed[k]) return {{"fixed", true}};
  if (!check.sigma_all_terms[k]) return {{"undetermined", true}};
  nlohmann::ordered_json p = nlohmann::ordered_json::object();
  if (check.sigma[k])
    p["sigma"] = *check.sigma[k];
  else
    p["sigma"] = nullptr;  // not in the model a fit uses when the gyro shows no optional term
  p["sigma_all_terms"] = *check.sigma_all_terms[k];
  return p;
}

// sigma: the model a fit uses when the gyro shows no optional term;
// sigma_all_terms: every term the plan determines; what each term costs.
std::string PlanCheckTable(const PlanCheck& check) {
  char line[160];
  std::snprintf(line, sizeof line, "%-27s %14s %16s  %s\n", "parameter", "1-sigma", "1-sigma all terms", "unit");
  std::string out = line, undetermined, fixed;
  for (size_t k = 0; k < kParams.size(); ++k) {
    if (check.fixed[k]) fixed += std::string(fixed.empty() ? "" : ", ") + kParams[k].key;
    if (check.fixed[k] || !check.sigma_all_terms[k]) {
      if (!check.fixed[k]) undetermined += std::string(undetermined.empty() ? "" : ", ") + kParams[k].key;
      continue;
    }
    const std::string sigma = check.sigma[k] ? FormatG(*check.sigma[k]) : std::string("(optional)");
    std::snprintf(line, sizeof line, "%-27s %14s %16s  %s\n", kParams[k].key, sigma.c_str(),
                  FormatG(*check.sigma_all_terms[k]).c_str(), kParams[k].unit);
    out += line;
  }
  out += "1-sigma: the core terms, the --free ones and those non-zero in the spec; all terms: every term the plan "
         "determines\n";
  if (!fixed.empty()) out += "held (--fix): " + fixed + "\n";
  if (!undetermined.empty()) out += "undetermined by this plan: " + undetermined + "\n";
  return out;
}

}  // namespace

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
  const Plan plan = ReadPlan(plan_path);
  const Spec spec = ReadSpec(spec_path);
  const TermSettings terms = term_options.Merged(plan);
  const PlanCheck check = CheckPlan(plan, spec, obs_options, &terms);
  if (format == "json") {
    nlohmann::ordered_json j;
    j["plan"] = plan_path;
    j["spec"] = spec_path;
    j["bins"] = check.bins;
    auto& p = j["parameters"] = nlohmann::ordered_json::object();
    for (size_t k = 0; k < kParams.size(); ++k) p[kParams[k].key] = ParameterJson(check, k);
    std::printf("%s\n", j.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace).c_str());
    return 0;
  }
  std::fputs(PlanCheckTable(check).c_str(), stdout);
  return 0;
}

}  // namespace gyrocal::cli
