// gyrocal import --plan P --in RAW [--in RAW2 ...] --out D.csv [--columns MAP]
//                [--scale rate=K:UNIT[:ZERO]] [--decimal .|,] [--skip-lines N]
//                [--delimiter auto|,|;|tab|space] [--report R.md] [--plot S.svg]
#include <cstdio>
#include <string>
#include <vector>

#include "calib/error.h"
#include "cli.h"
#include "io/atomic_file.h"
#include "io/imu_io.h"
#include "io/log_import.h"
#include "io/plan_io.h"
#include "io/raw_log.h"
#include "io/triad_import.h"
#include "report/import_plot.h"
#include "report/import_summary.h"

namespace gyrocal::cli {

int RunImport(int argc, char** argv) {
  po::options_description desc("options");
  std::string plan_path, out_path, columns, delimiter = "auto", report_path, plot_path;
  std::vector<std::string> in_paths, scales;
  std::string decimal = ".";
  int skip_lines = -1;
  desc.add_options()
      ("plan", po::value(&plan_path)->required(), "test plan (YAML)")
      ("in", po::value(&in_paths)->required(), "a lab log; repeat for several, in plan order")
      ("out", po::value(&out_path)->required(), "canonical data CSV, with a station column")
      ("columns", po::value(&columns), "canonical=source names, comma separated; -source negates")
      ("delimiter", po::value(&delimiter)->default_value("auto"), "auto, ',', ';', tab or space")
      ("scale", po::value(&scales), "rate=K:UNIT[:ZERO]: an analog or count output, e.g. rate=10:mV/(deg/s)")
      ("decimal", po::value(&decimal)->default_value("."), "the decimal mark: '.' or ','")
      ("skip-lines", po::value(&skip_lines), "lines before the header (default: found)")
      ("report", po::value(&report_path), "write the summary as Markdown here")
      ("plot", po::value(&plot_path), "SVG of the table rate and gyro output, the stations shaded");
  po::variables_map vm;
  if (!ParseOptions(argc, argv,
                    "gyrocal import --plan P --in RAW [--in RAW2 ...] --out D.csv [--columns MAP] [--scale rate=K:UNIT] "
                    "[--decimal ,] [--skip-lines N] [--report R.md] [--plot S.svg]",
                    desc, &vm))
    return 0;
  if (IsImuPlanFile(plan_path))
    throw Error(plan_path, 0,
                "an IMU session (sensor: imu) is not cut into stations by import: fit reads its log as it is "
                "(gyrocal fit --plan " + plan_path + " --data LOG; docs/imu.md)");
  const Plan plan = ReadCommandPlan(plan_path);
  std::vector<ColumnMapping> mapping = ParseColumnMap(columns);
  ApplyScales(scales, &mapping);
  const LogSyntax syntax = ParseLogSyntax(delimiter, decimal, skip_lines);
  if (plan.sensor == Sensor::kTriad) {  // one log of three gyro columns
    if (in_paths.size() != 1) throw Error("--in: a triad's import takes one log");
    const TriadImportResult r = ImportTriadLog(plan, in_paths[0], mapping, syntax);
    const std::string csv = TriadCanonicalCsv(plan, r, ProvenanceLine(argc, argv));
    const std::string md = report_path.empty() ? "" : TriadImportSummaryMarkdown(plan, r);
    const std::string svg = plot_path.empty() ? "" : TriadImportPlotSvg(plan, r);
    WriteFileAtomic(out_path, csv);
    if (!report_path.empty()) WriteFileAtomic(report_path, md);
    if (!plot_path.empty()) WriteFileAtomic(plot_path, svg);
    std::fputs(TriadImportSummaryText(plan, r).c_str(), stdout);
    return 0;
  }
  const ImportResult result = ImportLogs(plan, in_paths, mapping, syntax);
  AtomicOutput csv(out_path);
  WriteCanonicalCsv(plan, result, ProvenanceLine(argc, argv), [&](std::string_view piece) { csv.Write(piece); });
  const std::string md = report_path.empty() ? "" : ImportSummaryMarkdown(plan, result);
  const std::string svg = plot_path.empty() ? "" : ImportPlotSvg(plan, result);
  csv.Commit();
  if (!report_path.empty()) WriteFileAtomic(report_path, md);
  if (!plot_path.empty()) WriteFileAtomic(plot_path, svg);
  std::fputs(ImportSummaryText(plan, result).c_str(), stdout);
  SayWritten("gyrocal: wrote %s: %zu stations\n", out_path.c_str(), result.stations.size());
  return 0;
}

}  // namespace gyrocal::cli
