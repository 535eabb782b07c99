// spec_io.h: the spec file (YAML, or the same tree as JSON): reading,
// writing, and the generic JSON-to-YAML emitter every YAML output uses.
#pragma once

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <string>
#include <vector>

#include "calib/spec.h"
#include "calib/triad.h"

namespace gyrocal {

enum class SpecFormat { kYaml, kJson };

// Throws Error(file, line, what) on any problem, and for a triad's spec.
Spec ReadSpec(const std::string& path);
// The spec of a YAML tree read from path (for the messages), without the
// version check, its parameters under `keys` (calib/triad.h: one gyro's
// by default, a triad's gyro's own).
Spec SpecFromYaml(const YAML::Node& root, const std::string& path, const ParamKeys& keys = {});
// Each number of an estimate is range-checked: value and held_at in range,
// sigma, bound_95 and upper_bound in [0, 100 times its magnitude]. The
// first form takes the range of a parameter or noise key (LoadRangeOfKey).
Estimate ReadEstimate(const YAML::Node& node, const std::string& key, const std::string& path);
Estimate ReadEstimate(const YAML::Node& node, const std::string& key, const NumberRange& range,
                      const std::string& path);
// A spec's top-level `warnings:` list, written by every spec writer (one
// gyro's, a triad's, an IMU's) and read by every reader: a list of strings.
// Put into j when there are any (a spec without warnings has no key).
std::vector<std::string> ReadWarnings(const YAML::Node& node, const std::string& path);
void PutWarnings(const std::vector<std::string>& warnings, nlohmann::ordered_json* j);
// The load range of a parameter or noise key (calib/params.h); an unknown
// key is a programming error (std::logic_error).
NumberRange LoadRangeOfKey(const std::string& key);
nlohmann::ordered_json SpecToJson(const Spec& spec);
// A section of a spec file as JSON (any tree; an alias bomb is refused).
nlohmann::ordered_json SectionToJson(const YAML::Node& node, const std::string& path);
std::string SpecToText(const Spec& spec, SpecFormat format);
// Atomic write.
void WriteSpec(const Spec& spec, const std::string& path, SpecFormat format);

// The spec's provenance section as entries, in file order: a data file (with
// its SHA-256 and rows) or any other key with its value as text. Shared by the
// acceptance report and the spec sheet, which only format them.
struct ProvenanceEntry {
  std::string key;
  std::string text;  // the value (strings as they are, others as JSON)
  bool is_data = false;
  std::string file, sha256;
  int64_t rows = 0;
};
std::vector<ProvenanceEntry> ProvenanceEntries(const Spec& spec);

// Generic JSON tree -> YAML text (block style), used for every YAML output.
std::string JsonToYaml(const nlohmann::ordered_json& tree);

}  // namespace gyrocal
