// gyrocal accept --spec S --limits L [--report R.md]
#include <cstdio>

#include "calib/accept.h"
#include "io/atomic_file.h"
#include "calib/spec.h"
#include "cli.h"
#include "io/spec_io.h"
#include "io/limits_io.h"
#include "report/acceptance_report.h"

namespace gyrocal::cli {

int RunAccept(int argc, char** argv) {
  po::options_description desc("options");
  std::string spec_path, limits_path, report_path;
  desc.add_options()
      ("spec", po::value(&spec_path)->required(), "fitted spec")
      ("limits", po::value(&limits_path)->required(), "procurement limits (gyrocal_limits: 1)")
      ("report", po::value(&report_path), "write a Markdown report here");
  po::variables_map vm;
  if (!ParseOptions(argc, argv, "gyrocal accept --spec S --limits L [--report R.md]", desc, &vm)) return 0;
  const Spec spec = ReadSpec(spec_path);
  const Limits limits = ReadLimits(limits_path);
  const Acceptance acc = Judge(spec, limits);
  if (!report_path.empty()) WriteFileAtomic(report_path, AcceptanceReport(spec, spec_path, limits, acc));
  for (const auto& r : acc.results)
    std::printf("%-26s %-24s value %-12.6g sigma %-10s %s\n", r.limit.key.c_str(), r.limit.text.c_str(), r.value,
                r.sigma ? std::to_string(*r.sigma).c_str() : "none", VerdictName(r.verdict));
  std::printf("overall: %s\n", VerdictName(acc.overall));
  return ExitCodeOf(acc.overall);
}

}  // namespace gyrocal::cli
