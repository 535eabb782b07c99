// limits_io.h: the procurement limits file (gyrocal_limits: 1).
#pragma once

#include <string>

#include "calib/accept.h"

namespace gyrocal {

// Throws Error(file, line, what): malformed file, unknown key, a bound that is
// not a number, an empty interval.
Limits ReadLimits(const std::string& path);

}  // namespace gyrocal
