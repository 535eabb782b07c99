// simulate_csv.h: a simulated run written as a gyro data CSV.
#pragma once

#include <string>

#include "calib/simulate.h"

namespace gyrocal {

// Writes the run as CSV (time_s, station, <output>, temp_C) to out_path,
// atomically. Throws Error.
void SimulateToCsv(const Spec& spec, const Plan& plan, const SimulateOptions& options,
                   const std::string& out_path, const std::string& provenance_comment);

}  // namespace gyrocal
