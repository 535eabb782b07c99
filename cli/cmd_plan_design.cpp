// gyrocal plan design --spec NOMINAL --limits LIMITS --budget-h H [--equipment E.yaml] [--base PLAN.yaml]
//                     --out PLAN.yaml [--report design.md] [--format table|json]
#include <cstdio>

#include "calib/error.h"
#include "cli.h"
#include "io/atomic_file.h"
#include "pipeline/plan_design_files.h"
#include "report/plan_design_report.h"

namespace gyrocal::cli {

int RunPlanDesign(int argc, char** argv) {
  po::options_description desc("options");
  std::string limits_path, equipment_path, base_path, out_path, report_path, format = "table";
  double budget_h = 0, max_h = 100;
  DesignInputs in;
  NominalSpecOption nominal_option;
  nominal_option.AddTo(&desc, "nominal spec: the values the limits are judged at, and the noise");
  desc.add_options()
      ("limits", po::value(&limits_path)->required(), "limits file (gyrocal_limits: 1)")
      ("budget-h", po::value(&budget_h)->required(), "time the test may take, hours (moves and settling included)")
      ("equipment", po::value(&equipment_path), "the lab's table, chamber and site (YAML)")
      ("base", po::value(&base_path), "a plan whose stations are kept: only their durations are chosen")
      ("out", po::value(&out_path)->required(), "the designed plan (YAML)")
      ("report", po::value(&report_path), "the design report (Markdown)")
      ("format", po::value(&format)->default_value("table"), "table or json")
      ("sample-rate-hz", po::value(&in.sample_rate_hz)->default_value(100.0), "of a plan designed without --base")
      ("max-h", po::value(&max_h)->default_value(100.0), "needs_h is searched up to this time, hours")
      ("bin-s", po::value(&in.observations.bin_s)->default_value(60.0), "bin length, as for gyrocal fit");
  po::variables_map vm;
  if (!ParseOptions(argc, argv, "gyrocal plan design --spec NOMINAL --limits LIMITS --budget-h H --out PLAN.yaml", desc,
                    &vm))
    return 0;
  if (format != "table" && format != "json") throw Error("--format: '" + format + "' is not table or json");
  const std::string spec_path = nominal_option.Path();
  if (!(budget_h > 0 && budget_h <= 1e4)) throw Error("--budget-h: must lie in (0, 10000] h");
  if (!(max_h > 0 && max_h <= 1e4)) throw Error("--max-h: must lie in (0, 10000] h");
  if (!(in.sample_rate_hz > 0 && in.sample_rate_hz <= 1e5)) throw Error("--sample-rate-hz: must lie in (0, 1e5] Hz");
  PlanDesignRequest request;
  request.spec_path = spec_path;
  request.limits_path = limits_path;
  request.equipment_path = equipment_path;
  request.base_path = base_path;
  request.max_samples = PlanMaxSamples();
  in.budget_s = budget_h * 3600;
  in.max_s = max_h * 3600;
  request.inputs = in;
  const PlanDesignOutcome outcome = DesignPlanFiles(request);
  const PlanDesign& design = outcome.design;
  const Limits& limits = outcome.limits;
  WriteFileAtomic(out_path, CommentedPlanYaml(design));
  if (!report_path.empty()) WriteFileAtomic(report_path, PlanDesignMarkdown(design, limits, in.budget_s));
  std::fputs((format == "json" ? PlanDesignJson(design, limits, in.budget_s)
                               : PlanDesignMarkdown(design, limits, in.budget_s)).c_str(), stdout);
  SayWritten("gyrocal: wrote %s (%zu stations, %.4g h)\n", out_path.c_str(), design.plan.stations.size(),
             design.total_s / 3600);
  return 0;
}

}  // namespace gyrocal::cli
