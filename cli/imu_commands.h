// imu_commands.h: `gyrocal fit` and `gyrocal compensate` for an IMU
// calibrated without a table (a plan with sensor: imu; docs/imu.md).
#pragma once

#include <string>
#include <vector>

#include "io/spec_io.h"

namespace gyrocal::cli {

struct ImuFitRequest {
  std::string plan_path;
  std::vector<std::string> data_paths;  // one session: one log
  std::string out_path;
  SpecFormat format = SpecFormat::kYaml;
  std::string model, serial, provenance;
  bool select_terms = true;
  std::string plot_path;  // an SVG of the poses and turns, when given
  std::string test_date;  // --test-date, for the spec's provenance
  std::string lot;        // fit --db D --lot L, for the spec's provenance
};

// Reads the plan and the log, fits, writes the spec and prints the poses,
// rotations, tables and notes.
int FitImuAndWrite(const ImuFitRequest& request);

}  // namespace gyrocal::cli
