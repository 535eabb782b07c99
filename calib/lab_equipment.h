// lab_equipment.h: what a lab's test equipment can do, for plan design (the
// equipment file of docs/plan-design.md; io/equipment_io.h reads it). Not
// the plan's `equipment` key, which holds the equipment's uncertainties.
#pragma once

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

namespace gyrocal {

struct LabChamber {
  double min_C = 0, max_C = 0, ramp_C_per_min = 0, soak_min = 0;
};

struct LabEquipment {
  std::string path;  // the file it came from ("" for the defaults)
  // The rate table: its largest rate (0: no rate table, static positions
  // only), its number of axes, the directions the fixture lets the input
  // axis IRA point (empty: any), the time a move between stations takes
  // and the settling time a station starts with.
  double max_rate_deg_s = 300;
  int axes = 1;
  std::vector<std::string> positions;
  double move_s = 0;
  double settle_s = 5;
  std::optional<LabChamber> chamber;
  std::optional<double> latitude_deg;

  bool AllowsPosition(const std::string& ira_direction) const {
    return positions.empty() || std::find(positions.begin(), positions.end(), ira_direction) != positions.end();
  }
};

}  // namespace gyrocal
