// spec.h: the gyro spec file (DESIGN §4), YAML or the same tree as JSON.
#pragma once


#include <array>
#include <optional>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "calib/params.h"
#include "calib/spec_sections.h"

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
  // thermal_lag_s (kThermalLag): none when the spec does not give it.
  std::optional<Estimate> thermal_lag;
  double ThermalLag_s() const { return thermal_lag ? thermal_lag->value : 0.0; }
  // The sections of a fitted spec (none in a nominal one).
  std::optional<FitSection> fit;
  std::optional<CovarianceSection> covariance;
  std::optional<Ieee952Section> ieee952;
  std::optional<ProvenanceSection> provenance;
  // The file's top-level `warnings:` as read (SpecWarnings gives every
  // warning of the spec, these and its fit's).
  std::vector<std::string> warnings;
  // Any further top-level section, carried through unchanged: its key and
  // its tree as JSON text, in file order (io/spec_io reads and writes them).
  std::vector<std::pair<std::string, std::string>> extra;

  Estimate& Param(const std::string& key);
  const Estimate& Param(const std::string& key) const;
  // The parameter or noise term of this key, or nullptr for an unknown key.
  const Estimate* Find(const std::string& key) const;
  ModelBlocks Blocks() const;                 // model units
  void SetBlocks(const ModelBlocks& blocks);  // values only; sigmas kept
  double FullScale_deg_h() const;             // 1 when no nonlinearity is used
  double Noise(NoiseIndex i) const { return noise[i].value; }
};

// A fit's note that is a warning begins with this; the warning is the rest.
inline constexpr const char* kWarningPrefix = "WARNING: ";

// Every warning of the spec, once each, in order: its `warnings:` list, then
// its fit's notes that are warnings (so a spec written before the list
// existed still carries them). The spec file's `warnings:` is this.
std::vector<std::string> SpecWarnings(const Spec& spec);

// `list` with each of `more` that it lacks appended.
void AppendWarnings(const std::vector<std::string>& more, std::vector<std::string>* list);

}  // namespace gyrocal
