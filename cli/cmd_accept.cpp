// gyrocal accept --spec S --limits L [--report R.md] [--require-sigma]
#include <cstdio>

#include "calib/accept.h"
#include "io/atomic_file.h"
#include "cli.h"
#include "io/calibration_io.h"
#include "io/limits_io.h"
#include "report/acceptance_report.h"
#include "report/rounding.h"

namespace gyrocal::cli {

int RunAccept(int argc, char** argv) {
  po::options_description desc("options");
  std::string spec_path, limits_path, report_path;
  desc.add_options()
      ("spec", po::value(&spec_path)->required(), "fitted spec")
      ("limits", po::value(&limits_path)->required(), "procurement limits (gyrocal_limits: 1)")
      ("report", po::value(&report_path), "write a Markdown report here")
      ("require-sigma", "a value without an uncertainty is INCONCLUSIVE, not judged on the value");
  po::variables_map vm;
  if (!ParseOptions(argc, argv, "gyrocal accept --spec S --limits L [--report R.md] [--require-sigma]", desc, &vm))
    return 0;
  Limits limits = ReadLimits(limits_path);
  limits.require_sigma = vm.count("require-sigma") > 0;
  const Calibration spec = ReadCalibration(spec_path);
  const Acceptance acc = Judge(spec, limits);
  if (!report_path.empty()) WriteFileAtomic(report_path, AcceptanceReport(spec.Identity(), spec_path, limits, acc));
  for (const auto& r : acc.results) {
    const Rounded v = RoundToSigma(r.value, r.sigma);
    const std::string value = (r.determined ? v.value : "not determined") + ValueInDegHPerG(r);
    std::printf("%-26s %-24s value %-14s sigma %-10s %-12s%s\n", r.limit.key.c_str(), r.limit.text.c_str(),
                value.c_str(), r.determined && !v.sigma.empty() ? v.sigma.c_str() : "none", VerdictName(r.verdict),
                r.basis.empty() ? "" : ("  (" + r.basis + ")").c_str());
  }
  for (const std::string& w : acc.warnings) std::printf("spec warning: %s\n", w.c_str());
  std::printf("%s\n", DecisionRuleText(limits).c_str());
  const std::string& why = acc.overall_reason.empty() ? acc.overall_note : acc.overall_reason;
  std::printf("overall: %s%s\n", VerdictName(acc.overall), why.empty() ? "" : ("  (" + why + ")").c_str());
  return ExitCodeOf(acc.overall);
}

}  // namespace gyrocal::cli
