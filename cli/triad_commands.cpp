#include "triad_commands.h"

#include <cstdio>
#include <optional>

#include "calib/error.h"
#include "cli.h"
#include "estimators/triad_fit.h"
#include "io/number.h"
#include "calib/kinematics.h"
#include "io/compensate_csv.h"
#include "io/observations_io.h"
#include "io/calibration_io.h"
#include "io/triad_spec_io.h"
#include "report/fit_summary.h"
#include "report/parameter_table.h"
#include "report/triad_table.h"

namespace gyrocal::cli {

namespace {

std::optional<TriadSpec> ReadTriadNominal(const std::string& path, const Plan& plan) {
  if (path.empty()) return std::nullopt;
  const TriadSpec t = ReadTriadOrGyroSpec(path);
  if (t.T_ref_C != plan.T_ref_C)
    throw Error(path, 0, "T_ref_C " + MessageNumber(t.T_ref_C) + " differs from the plan's " +
                             MessageNumber(plan.T_ref_C));
  return t;
}

}  // namespace

int FitTriadAndWrite(const TriadFitRequest& request, CampaignInputs in) {
  const Plan& plan = *request.plan;
  const std::optional<TriadSpec> nominal = ReadTriadNominal(request.nominal_path, plan);
  std::array<const Spec*, kTriadAxes> nominal_axes{};
  for (int i = 0; i < kTriadAxes; ++i)
    if (nominal) nominal_axes[i] = &nominal->axes[i];
  TriadCampaignFit fit =
      FitTriadCampaign(in, nominal_axes, ReadTriadObservations(plan, request.data_paths, in.observation_options),
                       &request.terms);
  if (!fit.converged) {
    const CampaignFit& failed = fit.axes[fit.failed_axis];
    return NotConverged(std::string("gyro ") + kTriadAxisNames[fit.failed_axis] + ", " + failed.failed_data_path,
                        failed.solver_report);
  }
  if (!request.model.empty()) fit.spec.gyro_model = request.model;
  if (!request.serial.empty()) fit.spec.gyro_serial = request.serial;
  WriteTriadSpec(fit.spec, request.out_path, request.format);
  for (int i = 0; i < kTriadAxes; ++i) {
    std::printf("== gyro %s (input axis %s)\n", kTriadAxisNames[i], kUnitAxisNames[i]);
    std::fputs(TriadAxisTable(fit.spec, i).c_str(), stdout);
    std::fputs(FitSummaryText(fit.axes[i], in.options, i).c_str(), stdout);
    std::vector<std::string> notes;
    const std::string who = std::string("gyro ") + kTriadAxisNames[i] + ": ";
    for (const std::string& n : fit.spec.axes[i].fit->notes)
      notes.push_back(n.rfind("WARNING: ", 0) == 0 ? "WARNING: " + who + n.substr(9) : who + n);
    PrintNotes(notes);
  }
  std::fputs(TriadTermsTable(fit.spec).c_str(), stdout);
  SayWritten("gyrocal: wrote %s\n", request.out_path.c_str());
  return 0;
}

}  // namespace gyrocal::cli
