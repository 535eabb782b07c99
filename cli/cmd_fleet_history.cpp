// gyrocal fleet history --db D --serial S [--model M] [--limits L] [--format table|json]
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "cli.h"
#include "fleet/lot.h"
#include "fleet_commands.h"
#include "io/limits_io.h"
#include "report/rounding.h"

namespace gyrocal::cli {

namespace {

std::string Text(const std::optional<double>& v, const std::optional<double>& s) {
  if (!v) return "not determined";
  if (!s) return RoundToSigma(*v, std::nullopt).value;
  const Rounded r = RoundToSigma(*v, *s);
  return r.value + " +/- " + r.sigma;
}

// When a parameter's drift band reaches its limit, or why there is no date.
std::string RecalibrateBy(const fleet::ParameterHistory& p) {
  if (p.recalibration_day) return fleet::IsoDateOfDays(*p.recalibration_day);
  if (p.drift) return "(not within 100 years)";
  const std::string calibrations =
      std::to_string(p.measured) + " calibration" + (p.measured == 1 ? "" : "s");
  if (p.measured >= 2)
    return "(no drift: measured in " + calibrations + " on " + std::to_string(p.measured_dates) + " test date" +
           (p.measured_dates == 1 ? "" : "s") + ", a drift needs two test dates)";
  return "(no drift: measured in " + calibrations + ", a drift needs two)";
}

void PrintTable(const fleet::UnitHistory& h) {
  std::printf("unit %s: %zu calibrations\n", h.serial.c_str(), h.calibrations.size());
  for (const fleet::ParameterHistory& p : h.parameters) {
    if (p.points.empty() || (p.points.size() == 1 && !p.points[0].parameter.value)) continue;
    std::printf("%s (%s)\n", p.name.c_str(), p.unit.c_str());
    for (const fleet::HistoryPoint& q : p.points)
      std::printf("  %s  %-28s %s\n", q.test_date.c_str(), Text(q.parameter.value, q.parameter.sigma).c_str(),
                  fleet::ParamStateName(q.parameter.state));
    if (p.drift)
      std::printf("  drift %s per year (chi2 %.2f, dof %d)\n",
                  Text(p.drift->rate_per_year, p.drift->rate_sigma_per_year).c_str(), p.drift->chi2, p.drift->dof);
    if (p.limit)
      std::printf("  limit %s: recalibrate by %s\n", p.limit->text.c_str(), RecalibrateBy(p).c_str());
  }
  if (!h.with_limits) {
    std::printf("recalibration: no limits given (--limits L gives a date from each parameter's drift)\n");
    return;
  }
  std::printf("recalibration (the first date the drift line's +/- %g sigma band reaches a limit): %s\n",
              h.coverage_k,
              h.recalibration_day ? (fleet::IsoDateOfDays(*h.recalibration_day) + ", by " + h.recalibration_parameter).c_str()
                                  : "none: no drift band reaches a limit within 100 years, or no limited parameter "
                                    "has two measured calibrations");
}

}  // namespace

int RunFleetHistory(int argc, char** argv) {
  po::options_description desc("options");
  std::string db, serial, limits_path, format = "table";
  desc.add_options()
      ("db", po::value(&db)->required(), "the registry: sqlite:PATH")
      ("serial", po::value(&serial)->required(), "the unit")
      ("model", po::value<std::string>(), "the unit's model, when its serial names several units (- for none)")
      ("limits", po::value(&limits_path), "procurement limits: a recalibration date from each parameter's drift")
      ("format", po::value(&format), "table or json");
  po::variables_map vm;
  if (!ParseOptions(argc, argv, "gyrocal fleet history --db D --serial S [--model M] [--limits L] [--format table|json]", desc, &vm))
    return 0;
  if (format != "table" && format != "json") BadOptionValue("--format", format, "table or json");
  RefuseEmptyValues(vm, {"serial", "model"});
  std::unique_ptr<Limits> limits;
  if (!limits_path.empty()) limits = std::make_unique<Limits>(ReadLimits(limits_path));
  std::optional<std::string> model;
  if (vm.count("model")) model = vm["model"].as<std::string>() == "-" ? "" : vm["model"].as<std::string>();
  const fleet::Registry registry(db, false);
  const fleet::UnitHistory h = fleet::HistoryOf(registry, serial, model, limits.get());
  if (format == "json") std::cout << fleet::HistoryToJson(h).dump(2) << "\n";
  else PrintTable(h);
  return 0;
}

}  // namespace gyrocal::cli
