// spec_sheet.h: the spec sheet (HTML, IEEE 952 layout) of a spec.
#pragma once

#include <string>

#include "calib/spec.h"
#include "io/allan_table.h"

namespace gyrocal {

// spec_path is named on the sheet; table (optional) adds the measured Allan
// deviation to the noise plot.
std::string SpecSheetHtml(const Spec& spec, const std::string& spec_path, const AllanTable* table);

}  // namespace gyrocal
