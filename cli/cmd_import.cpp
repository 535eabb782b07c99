// gyrocal import --plan P --in RAW [--in RAW2 ...] --out D.csv [--columns MAP]
//                [--scale rate=K:UNIT[:ZERO]] [--decimal .|,] [--skip-lines N]
//                [--delimiter auto|,|;|tab|space] [--report R.md] [--plot S.svg]
#include <cstdio>
#include <string>
#include <vector>

#include "calib/error.h"
#include "cli.h"
#include "io/atomic_file.h"
#include "io/log_import.h"
#include "io/triad_import.h"
#include "pipeline/import_files.h"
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
  ImportRequest request;
  request.plan_path = plan_path, request.in_paths = in_paths, request.max_samples = PlanMaxSamples();
  request.columns = columns, request.scales = scales;
  request.delimiter = delimiter, request.decimal = decimal, request.skip_lines = skip_lines;
  const ImportOutcome imported = ImportFiles(request);
  const Plan& plan = imported.plan;
  if (imported.sensor == Sensor::kTriad) {  // one log of three gyro columns
    const TriadImportResult& r = imported.triad;
    const std::string csv = TriadCanonicalCsv(plan, r, ProvenanceLine(argc, argv));
    const std::string md = report_path.empty() ? "" : TriadImportSummaryMarkdown(plan, r);
    const std::string svg = plot_path.empty() ? "" : TriadImportPlotSvg(plan, r);
    WriteFileAtomic(out_path, csv);
    if (!report_path.empty()) WriteFileAtomic(report_path, md);
    if (!plot_path.empty()) WriteFileAtomic(plot_path, svg);
    std::fputs(TriadImportSummaryText(plan, r).c_str(), stdout);
    return 0;
  }
  const ImportResult& result = imported.gyro;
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
