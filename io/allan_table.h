// allan_table.h: the Allan deviation table that `gyrocal allan` writes
// (tau_s, adev_<unit>, adev_lo_<unit>, adev_hi_<unit>, clusters), read back
// in deg/h.
#pragma once

#include <string>
#include <vector>

namespace gyrocal {

struct AllanTable {
  // tau in s; deviations and their 68% bounds in deg/h.
  std::vector<double> tau, adev, lo, hi;
};

// Throws Error naming the file for a table without those columns or rows.
AllanTable ReadAllanTable(const std::string& path);

}  // namespace gyrocal
