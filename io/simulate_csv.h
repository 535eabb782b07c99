// simulate_csv.h: a simulated run written as a gyro data CSV.
#pragma once

#include <string>

#include "calib/output_kind.h"
#include "io/atomic_file.h"

namespace gyrocal {

// The CSV a simulated run is written as, row by row, atomically: time_s,
// station, the output column (one gyro's, or a triad's per gyro:
// rate_x_deg_h, ...), temp_C, and temp_chamber_C when `chamber`. Throws
// Error.
class SimulatedCsv {
 public:
  SimulatedCsv(const std::string& out_path, const std::string& provenance_comment, OutputKind output, int gyros,
               bool chamber);
  // output: the gyros' values, in the output kind's unit.
  void Row(double t_s, const std::string& station, const double* output, double temp_C, double chamber_C);
  void Commit();

 private:
  AtomicOutput out_;
  std::string buf_;
  int gyros_;
  bool chamber_;
};

}  // namespace gyrocal
