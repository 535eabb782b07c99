// gyrocal report --spec S [--allan A.csv (a triad: three, x y z)] --out sheet.html
#include <cstdio>
#include <string>
#include <vector>

#include "calib/error.h"
#include "io/allan_table.h"
#include "io/atomic_file.h"
#include "io/calibration_io.h"
#include "cli.h"
#include "report/spec_sheet.h"

namespace gyrocal::cli {

int RunReport(int argc, char** argv) {
  po::options_description desc("options");
  std::string spec_path, out_path;
  std::vector<std::string> allan_paths;
  desc.add_options()
      ("spec", po::value(&spec_path)->required(), "spec (fitted, or nominal)")
      ("allan", po::value(&allan_paths)->composing(),
       "Allan deviation table from gyrocal allan; a triad's: three, gyro x, y, z in that order (allan --gyro)")
      ("out", po::value(&out_path)->required(), "spec sheet (HTML)");
  po::variables_map vm;
  if (!ParseOptions(argc, argv, "gyrocal report --spec S [--allan A.csv] --out sheet.html", desc, &vm)) return 0;
  const Calibration spec = ReadCalibration(spec_path);
  for (size_t i = 0; i < allan_paths.size(); ++i)
    for (size_t j = 0; j < i; ++j)
      if (allan_paths[i] == allan_paths[j])
        throw Error("--allan " + allan_paths[i] + ": given twice (one table per gyro, x y z); nothing written");
  std::vector<AllanTable> tables;
  for (const std::string& p : allan_paths) tables.push_back(ReadAllanTable(p));
  WriteFileAtomic(out_path, SheetHtml(spec, tables));
  SayWritten("gyrocal: wrote %s\n", out_path.c_str());
  return 0;
}

}  // namespace gyrocal::cli
