// import_files.h: lab logs cut into the plan's stations, as `gyrocal import`
// runs it. One dispatch on the plan's sensor (one gyro's logs, or a triad's
// one log of three columns) and its refusals (an IMU session's plan, a
// triad's several logs); the caller parses the options and writes the
// canonical file, the summary and the plot.
#pragma once

#include <string>
#include <vector>

#include "calib/plan.h"
#include "io/log_import.h"
#include "io/raw_log.h"
#include "io/triad_import.h"

namespace gyrocal {

struct ImportRequest {
  std::string plan_path;
  std::vector<std::string> in_paths;  // the lab logs, in plan order
  // As given (io/raw_log.h ParseColumnMap, ApplyScales, ParseLogSyntax),
  // read after the plan: canonical=source names; rate=K:UNIT[:ZERO] each;
  // the delimiter, decimal mark and the lines before the header (-1: found).
  std::string columns;
  std::vector<std::string> scales;
  std::string delimiter = "auto", decimal = ".";
  int skip_lines = -1;
  // The callers' names for their arguments in messages: "--" for the program (--in).
  std::string option_prefix = "--";
  double max_samples = kDefaultMaxSamples;  // a plan implying more samples is refused
};

struct ImportOutcome {
  Sensor sensor = Sensor::kSingle;  // kSingle or kTriad
  Plan plan;
  ImportResult gyro;         // kSingle: the logs' stations (the rows stay in the files)
  TriadImportResult triad;   // kTriad: the log's stations and rows
};

// Reads the plan and finds its stations in the logs. Throws Error for an
// IMU session's plan (fit reads its log as it is), a triad's plan with
// other than one log, and the readers' refusals.
ImportOutcome ImportFiles(const ImportRequest& request);

}  // namespace gyrocal
