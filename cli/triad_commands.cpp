#include "triad_commands.h"

#include <cstdio>

#include "cli.h"
#include "io/triad_spec_io.h"
#include "report/fit_summary.h"
#include "report/triad_table.h"

namespace gyrocal::cli {

int WriteTriadFit(FitOutcome fit, const TriadWriteRequest& request) {
  if (!fit.converged) return NotConverged(fit.failed_where, fit.solver_report);
  TriadSpec& spec = fit.triad.spec;
  if (!request.model.empty()) spec.gyro_model = request.model;
  if (!request.serial.empty()) spec.gyro_serial = request.serial;
  WriteTriadSpec(spec, request.out_path, request.format);
  for (int i = 0; i < kTriadAxes; ++i) {
    std::printf("== gyro %s (input axis %s)\n", kTriadAxisNames[i], kUnitAxisNames[i]);
    std::fputs(TriadAxisTable(spec, i).c_str(), stdout);
    std::fputs(FitSummaryText(fit.triad.axes[i], fit.options, i).c_str(), stdout);
    PrintNotes(TriadAxisNotes(spec, i));
  }
  std::fputs(TriadTermsTable(spec).c_str(), stdout);
  SayWritten("gyrocal: wrote %s\n", request.out_path.c_str());
  return 0;
}

}  // namespace gyrocal::cli
