#include "io/equipment_io.h"

#include <cmath>

#include "calib/error.h"
#include "calib/frames.h"
#include "calib/params.h"
#include "io/number.h"
#include "io/yaml_util.h"

namespace gyrocal {

namespace {

double ReadIn(const YAML::Node& map, const char* key, const std::string& what, double lo, double hi, bool lo_open,
              const char* unit, const std::string& path) {
  return ReadNumberIn(map[key], what + "." + key, NumberRange{key, lo, hi, lo_open, unit}, path);
}

void ReadPositions(const YAML::Node& p, const std::string& path, LabEquipment* out) {
  if (p.IsScalar() && p.Scalar() == "any") return;
  if (!p.IsSequence() || p.size() == 0)
    throw Error(path, LineOf(p), "'table.positions' must be any or a non-empty list of directions of IRA "
                                 "(up, down, north, south, east, west)");
  for (const YAML::Node& d : p) {
    const std::string name = ReadString(d, "'table.positions'", path);
    if (!DirectionInL(name))
      throw Error(path, LineOf(d), "'table.positions': " + QuotedField(name) +
                                       " is not up, down, north, south, east or west");
    if (out->AllowsPosition(name) && !out->positions.empty())
      throw Error(path, LineOf(d), "'table.positions': " + QuotedField(name) + " is given twice");
    out->positions.push_back(name);
  }
}

void ReadTable(const YAML::Node& t, const std::string& path, LabEquipment* out) {
  RequireMap(t, "'table'", path);
  CheckKeys(t, {"max_rate_deg_s", "axes", "positions", "move_s", "settle_s"}, "'table'", path);
  if (!t["max_rate_deg_s"]) throw Error(path, LineOf(t), "'table' needs max_rate_deg_s (0 for no rate table)");
  out->max_rate_deg_s = ReadIn(t, "max_rate_deg_s", "table", 0, 1e5, false, "deg/s", path);
  if (t["axes"]) {
    const double a = ReadIn(t, "axes", "table", 1, 3, false, "", path);
    if (a != std::floor(a)) throw Error(path, LineOf(t["axes"]), "'table.axes' must be 1, 2 or 3");
    out->axes = static_cast<int>(a);
  }
  if (t["positions"]) ReadPositions(t["positions"], path, out);
  if (t["move_s"]) out->move_s = ReadIn(t, "move_s", "table", 0, 86400, false, "s", path);
  if (t["settle_s"]) out->settle_s = ReadIn(t, "settle_s", "table", 0, 3600, false, "s", path);
}

void ReadChamber(const YAML::Node& c, const std::string& path, LabEquipment* out) {
  RequireMap(c, "'chamber'", path);
  CheckKeys(c, {"min_C", "max_C", "ramp_C_per_min", "soak_min"}, "'chamber'", path);
  for (const char* key : {"min_C", "max_C", "ramp_C_per_min", "soak_min"})
    if (!c[key]) throw Error(path, LineOf(c), std::string("'chamber' needs ") + key);
  LabChamber ch;
  ch.min_C = ReadIn(c, "min_C", "chamber", -273.15, 500, false, "degC", path);
  ch.max_C = ReadIn(c, "max_C", "chamber", -273.15, 500, false, "degC", path);
  ch.ramp_C_per_min = ReadIn(c, "ramp_C_per_min", "chamber", 0, 200, true, "degC/min", path);
  ch.soak_min = ReadIn(c, "soak_min", "chamber", 0, 10080, false, "min", path);
  if (!(ch.min_C < ch.max_C))
    throw Error(path, LineOf(c["max_C"]), "'chamber': max_C must be above min_C");
  out->chamber = ch;
}

}  // namespace

LabEquipment ReadLabEquipment(const std::string& path) {
  const YAML::Node root = LoadYamlFile(path);
  RequireMap(root, "equipment file", path);
  CheckKeys(root, {"gyrocal_equipment", "table", "chamber", "site"}, "equipment file", path);
  if (root["gyrocal_equipment"]) CheckVersion(root, "gyrocal_equipment", 1, path);
  LabEquipment out;
  out.path = path;
  if (!root["table"]) throw Error(path, 1, "equipment file: 'table' is missing");
  ReadTable(root["table"], path, &out);
  if (root["chamber"]) ReadChamber(root["chamber"], path, &out);
  if (const YAML::Node s = root["site"]) {
    RequireMap(s, "'site'", path);
    CheckKeys(s, {"latitude_deg"}, "'site'", path);
    if (!s["latitude_deg"]) throw Error(path, LineOf(s), "'site' needs latitude_deg");
    out.latitude_deg = ReadNumberIn(s["latitude_deg"], "'site.latitude_deg'", InputRange("latitude_deg"), path);
  }
  return out;
}

}  // namespace gyrocal
