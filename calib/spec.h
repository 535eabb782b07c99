// spec.h: the gyro spec file (DESIGN §4), YAML or the same tree as JSON.
#pragma once

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include <array>
#include <optional>
#include <cstdint>
#include <string>
#include <vector>

#include "calib/params.h"

namespace gyrocal {

inline constexpr int kSpecMajorVersion = 1;

struct Spec {
  std::string gyro_model;
  std::string gyro_serial;
  double T_ref_C = 25.0;
  // I_fs of the nonlinearity polynomial; required when a nonlinearity
  // coefficient is non-zero.
  std::optional<double> full_scale_deg_s;
  std::array<Estimate, kParams.size()> parameters{};  // indexed like kParams
  std::array<Estimate, kNoiseSize> noise{};           // indexed like kNoise
  // Further top-level sections (fit, covariance, ieee952, provenance, ...),
  // carried through unchanged.
  nlohmann::ordered_json extra = nlohmann::ordered_json::object();

  Estimate& Param(const std::string& key);
  const Estimate& Param(const std::string& key) const;
  ModelBlocks Blocks() const;                 // model units
  void SetBlocks(const ModelBlocks& blocks);  // values only; sigmas kept
  double FullScale_deg_h() const;             // 1 when no nonlinearity is used
  double Noise(NoiseIndex i) const { return noise[i].value; }
};

enum class SpecFormat { kYaml, kJson };

// Throws Error(file, line, what) on any problem.
Spec ReadSpec(const std::string& path);
nlohmann::ordered_json SpecToJson(const Spec& spec);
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
