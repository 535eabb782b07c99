// gyrocal report --spec S [--allan A.csv] --out sheet.html
#include <cstdio>
#include <optional>

#include "io/allan_table.h"
#include "io/atomic_file.h"
#include "io/spec_io.h"
#include "io/triad_spec_io.h"
#include "cli.h"
#include "report/spec_sheet.h"

namespace gyrocal::cli {

int RunReport(int argc, char** argv) {
  po::options_description desc("options");
  std::string spec_path, allan_path, out_path;
  desc.add_options()
      ("spec", po::value(&spec_path)->required(), "spec (fitted, or nominal)")
      ("allan", po::value(&allan_path), "Allan deviation table from gyrocal allan")
      ("out", po::value(&out_path)->required(), "spec sheet (HTML)");
  po::variables_map vm;
  if (!ParseOptions(argc, argv, "gyrocal report --spec S [--allan A.csv] --out sheet.html", desc, &vm)) return 0;
  std::optional<AllanTable> table;
  if (!allan_path.empty()) table = ReadAllanTable(allan_path);
  WriteFileAtomic(out_path, IsTriadSpecFile(spec_path)
                                ? TriadSheetHtml(ReadTriadSpec(spec_path), spec_path)
                                : SpecSheetHtml(ReadSpec(spec_path), spec_path, table ? &*table : nullptr));
  SayWritten("gyrocal: wrote %s\n", out_path.c_str());
  return 0;
}

}  // namespace gyrocal::cli
