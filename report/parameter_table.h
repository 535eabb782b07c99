// parameter_table.h: the fitted parameters as the console table.
#pragma once

#include <string>

#include "calib/spec.h"

namespace gyrocal {

// The stdout table: parameter, value, 1-sigma, unit; then the undetermined
// ones by name. With a reference spec (e.g. the one a simulated run was made
// from), two more columns: its value and (value - reference) / sigma.
std::string ParameterTable(const Spec& spec, const Spec* reference = nullptr);

}  // namespace gyrocal
