// allan_table.h: the Allan deviation table that `gyrocal allan` writes
// (tau_s, adev_<unit>, adev_lo_<unit>, adev_hi_<unit>, clusters), read back
// in deg/h.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace gyrocal {

struct AllanTable {
  // tau in s; deviations and their 68% bounds in deg/h.
  std::vector<double> tau, adev, lo, hi;
};

// One row as `gyrocal allan` writes it, in the data's rate unit.
struct AllanTableRow {
  double tau_s = 0, adev = 0, adev_lo = 0, adev_hi = 0;  // 68% bounds
  int64_t clusters = 0;
  double edf = 0;
  int noise_alpha = 0;  // power-law noise type the edf assumed
};
// The table's text: header tau_s,adev_<unit>,adev_lo_<unit>,adev_hi_<unit>,
// clusters,edf,noise_alpha, numbers in shortest round-trip form.
std::string AllanTableCsv(const std::vector<AllanTableRow>& rows, const std::string& unit);

// Throws Error naming the file for a table without those columns or rows.
AllanTable ReadAllanTable(const std::string& path);

}  // namespace gyrocal
