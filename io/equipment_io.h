// equipment_io.h: the lab's equipment file for plan design
// (docs/plan-design.md "The equipment file").
#pragma once

#include <string>

#include "calib/lab_equipment.h"

namespace gyrocal {

// Throws Error(file, line, what): malformed file, unknown key, a number out
// of its range, an unknown position, a chamber whose range is empty.
LabEquipment ReadLabEquipment(const std::string& path);

}  // namespace gyrocal
