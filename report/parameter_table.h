// parameter_table.h: the fitted parameters as the console table.
#pragma once

#include <functional>
#include <string>

#include "calib/spec.h"

namespace gyrocal {

// The stdout table: parameter, value, 1-sigma, unit; then the undetermined
// ones by name. With a reference spec (e.g. the one a simulated run was made
// from), two more columns: its value and (value - reference) / sigma.
// key_of: the file's name of each parameter (a triad's gyro names its own:
// TriadKey); none for one gyro's spec.
std::string ParameterTable(const Spec& spec, const Spec* reference = nullptr,
                           const std::function<std::string(int)>* key_of = nullptr);

}  // namespace gyrocal
