// spec_sheet.h: the spec sheet (HTML, IEEE 952 layout) of a spec.
#pragma once

#include <string>
#include <vector>

#include "calib/spec.h"
#include "io/allan_table.h"

namespace gyrocal {

// spec_path is named on the sheet; table (optional) adds the measured Allan
// deviation to the noise plot.
std::string SpecSheetHtml(const Spec& spec, const std::string& spec_path, const AllanTable* table);

// A triad's sheet: the inter-axis angles and the matrix, then each gyro's
// parameters (in the triad's names), g-sensitivity with its bounds, noise
// and Allan plot. tables: none, or one per gyro (x, y, z), each drawn with
// its gyro's noise lines.
struct TriadSpec;
std::string TriadSheetHtml(const TriadSpec& spec, const std::string& spec_path,
                           const std::vector<AllanTable>& tables = {});

// The sheet of a spec of any sensor (an IMU's: its gyros'), named by its
// path. tables: none, or one per gyro (calibration.Gyros(), x y z), else
// Error naming how many the spec wants.
struct Calibration;
std::string SheetHtml(const Calibration& calibration, const std::vector<AllanTable>& tables);

}  // namespace gyrocal
