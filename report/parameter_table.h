// parameter_table.h: the fitted parameters as the console table.
#pragma once

#include <string>

#include "calib/spec.h"
#include "calib/triad.h"

namespace gyrocal {

// The stdout table: parameter, value, 1-sigma, unit; then the undetermined
// ones by name. With a reference spec (e.g. the one a simulated run was made
// from), two more columns: its value and (value - reference) / sigma.
// keys: the file's name of each parameter (calib/triad.h; a triad's gyro
// names its own).
std::string ParameterTable(const Spec& spec, const Spec* reference = nullptr, const ParamKeys& keys = {});

}  // namespace gyrocal
