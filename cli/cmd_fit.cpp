// gyrocal fit --plan P --data D [--data D2 ...] --out S.yaml [--nominal N.yaml] [--db D [--lot L]] [options: --help]
#include <cstdio>
#include <utility>
#include "calib/error.h"
#include "cli.h"
#include "fleet_commands.h"
#include "imu_commands.h"
#include "triad_commands.h"
#include "io/spec_io.h"
#include "pipeline/fit_files.h"
#include "report/fit_summary.h"
#include "report/parameter_table.h"

namespace gyrocal::cli {

int RunFit(int argc, char** argv) {
  po::options_description desc("options");
  std::string plan_path, out_path, format = "yaml", nominal_path, loss = "none", model, serial, test_date, plot;
  std::vector<std::string> data_paths;
  FitOptions options;
  TermOptions term_options;
  DataOptions data_options;
  double bin_s = 60.0;
  bool accept_misfit = false;
  FleetRegistration fleet;
  desc.add_options()
      ("plan", po::value(&plan_path)->required(), "test plan (YAML)")
      ("data", po::value(&data_paths)->required(), "data CSV; repeat for several runs of the plan")
      ("out", po::value(&out_path)->required(), "fitted spec")
      ("format", po::value(&format)->default_value("yaml"), "yaml or json")
      ("nominal", po::value(&nominal_path),
       "nominal spec: start values, values of undetermined parameters, and the noise model")
      ("loss", po::value(&loss)->default_value("none"), "robust loss: none, huber or cauchy")
      ("loss-scale", po::value(&options.loss_scale)->default_value(3.0), "where the robust loss starts, in sigmas")
      ("bin-s", po::value(&bin_s)->default_value(60.0), "bin length for stations whose temperature moves, s")
      ("plot", po::value(&plot), "an IMU session (sensor: imu): an SVG of the poses and turns found")
      ("reference", po::value<std::string>(),
       "spec to compare with in the printed table (e.g. the one a simulated run came from)")
      ("max-iterations", po::value(&options.max_iterations)->default_value(200), "solver iterations at most")
      ("model", po::value(&model), "the gyro's model, for the spec and its sheet (else the nominal's)")
      ("serial", po::value(&serial), "the gyro's serial number (else the nominal's)")
      ("test-date", po::value(&test_date),
       "when the data were taken (e.g. 2026-12-14), used when time_s is not absolute (Unix) time")
      ("accept-misfit", po::bool_switch(&accept_misfit), "write the spec despite a misfit the fit refuses (it warns)")
      ("all-terms", po::bool_switch(),
       "estimate every term the plan determines, without testing whether the data show the optional ones");
  term_options.AddTo(&desc), data_options.AddTo(&desc), fleet.AddTo(&desc);
  po::variables_map vm;
  if (!ParseOptions(argc, argv, "gyrocal fit --plan P --data D [--data D2 ...] --out S.yaml", desc, &vm)) return 0;
  if (format != "yaml" && format != "json") throw Error("--format: '" + format + "' is not yaml or json");
  options.loss = ParseLoss(loss), fleet.Schedule(vm, out_path);
  const SpecFormat spec_format = format == "json" ? SpecFormat::kJson : SpecFormat::kYaml;
  const std::optional<Spec> reference =
      vm.count("reference") ? std::optional<Spec>(ReadSpec(vm["reference"].as<std::string>())) : std::nullopt;
  FitRequest request{plan_path, data_paths, nominal_path, out_path, "--", PlanMaxSamples(), options,
                     !vm["all-terms"].as<bool>(), term_options.fix, term_options.free, data_options.Clip(),
                     data_options.exclude, bin_s, accept_misfit,
                     Provenance{plan_path, nominal_path, ProvenanceLine(argc, argv, {"--reference"}), NowUtc(),
                                test_date, fleet.lot}};
  FitOutcome fit = FitFiles(request);  // one gyro, a triad (triad_commands.h) or an IMU (imu_commands.h)
  if (fit.kind == FitKind::kImu)
    return WriteImuFit(fit, {plan_path, out_path, spec_format, model, serial, ProvenanceLine(argc, argv), plot,
                             test_date, fleet.lot});
  if (fit.kind == FitKind::kTriad) return WriteTriadFit(std::move(fit), {out_path, spec_format, model, serial});
  if (!fit.converged) return NotConverged(fit.failed_where, fit.solver_report);
  const CampaignFit& campaign = fit.campaign;
  Spec spec = campaign.spec;
  spec.gyro_model = model.empty() ? spec.gyro_model : model, spec.gyro_serial = serial.empty() ? spec.gyro_serial : serial;
  WriteSpec(spec, out_path, spec_format);
  std::fputs(ParameterTable(spec, reference ? &*reference : nullptr).c_str(), stdout);
  std::fputs(FitSummaryText(campaign, fit.options).c_str(), stdout);
  PrintNotes(spec.fit->notes);
  SayWritten("gyrocal: wrote %s\n", out_path.c_str());
  return 0;
}

}  // namespace gyrocal::cli
