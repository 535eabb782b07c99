// yaml_util.h: reading YAML files with errors that name the file and line.
#pragma once

#include <yaml-cpp/yaml.h>

#include <optional>
#include <string_view>
#include <string>

namespace gyrocal {

struct NumberRange;

// Loads a YAML (or JSON) file. Throws Error for a missing file, an empty file,
// malformed YAML (with the line yaml-cpp reports) or a key given twice in
// one map (CheckNoDuplicateKeys).
YAML::Node LoadYamlFile(const std::string& path);

// Whether text is well-formed UTF-8 (specs are also written as JSON, which
// must be).
bool IsValidUtf8(std::string_view text);

// Throws Error naming both lines for a key given twice in a map anywhere
// under root (yaml-cpp keeps both pairs; a lookup would take the first, a
// loop both).
void CheckNoDuplicateKeys(const YAML::Node& root, const std::string& path);

// 1-based line of a node (0 when unknown).
int LineOf(const YAML::Node& node);

// Checks the kind/version key ("gyrocal_plan: 1"): present, a version
// "MAJOR" or "MAJOR.MINOR", MAJOR <= supported_major.
void CheckVersion(const YAML::Node& root, const std::string& kind_key, int supported_major,
                  const std::string& path);

// A finite number at node; Error naming what, file and line otherwise.
double ReadNumber(const YAML::Node& node, const std::string& what, const std::string& path);
// ReadNumber, and within range (calib/params.h kInputRanges, ParamLoadRange):
// Error naming what, the value and the range otherwise.
double ReadNumberIn(const YAML::Node& node, const std::string& what, const NumberRange& range,
                    const std::string& path);
std::string ReadString(const YAML::Node& node, const std::string& what, const std::string& path);
bool ReadBool(const YAML::Node& node, const std::string& what, const std::string& path);

// Optional finite number under key of map.
std::optional<double> ReadOptionalNumber(const YAML::Node& map, const std::string& key,
                                         const std::string& path);

// The file's `sensor`: "single" when absent, else single, triad or imu; any
// other value is an Error naming it and the known ones (never read as single).
std::string ReadSensorKind(const YAML::Node& root, const std::string& path);

// Error naming the id unless IsSafeStationId (calib/plan.h).
void CheckStationId(const std::string& id, const std::string& path, int line);

// A spec's top-level sections are extensible (an unknown one is carried
// through unchanged), so a misspelt one would be carried silently: a key
// within two edits of a section gyrocal reads ("nosie", "paramters") is an
// Error naming the one meant.
void RefuseMisspeltSection(const std::string& key, const YAML::Node& node, const std::string& path);

// The node must be a map; every key must be one of allowed (a misspelt key is
// an error, not silently ignored).
void RequireMap(const YAML::Node& node, const std::string& what, const std::string& path);
void CheckKeys(const YAML::Node& map, std::initializer_list<const char*> allowed,
               const std::string& what, const std::string& path);

}  // namespace gyrocal
