// imu_commands.h: `gyrocal fit` and `gyrocal compensate` for an IMU
// calibrated without a table (a plan with sensor: imu; docs/imu.md).
#pragma once

#include <string>

#include "io/spec_io.h"
#include "pipeline/fit_files.h"

namespace gyrocal::cli {

struct ImuWriteRequest {
  std::string plan_path;
  std::string out_path;
  SpecFormat format = SpecFormat::kYaml;
  std::string model, serial, provenance;
  std::string plot_path;  // an SVG of the poses and turns, when given
  std::string test_date;  // --test-date, for the spec's provenance
  std::string lot;        // fit --db D --lot L, for the spec's provenance
};

// An IMU session's fit (pipeline/fit_files.h FitFiles): writes the spec (and
// the plot) and prints the poses, rotations, tables and notes.
int WriteImuFit(const FitOutcome& fit, const ImuWriteRequest& request);

}  // namespace gyrocal::cli
