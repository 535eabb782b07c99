// triad_commands.h: the parts of `gyrocal fit` and `gyrocal compensate` for
// a triad (sensor: triad).
#pragma once

#include <string>

#include "io/spec_io.h"
#include "pipeline/fit_files.h"

namespace gyrocal::cli {

struct TriadWriteRequest {
  std::string out_path;
  SpecFormat format = SpecFormat::kYaml;
  std::string model, serial;  // the spec's, when given (else the nominal's)
};

// A triad's fit (pipeline/fit_files.h FitFiles): writes the triad's spec and
// prints each gyro's table, the inter-axis angles and the notes.
int WriteTriadFit(FitOutcome fit, const TriadWriteRequest& request);

}  // namespace gyrocal::cli
