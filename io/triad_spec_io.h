// triad_spec_io.h: a triad's spec file (sensor: triad; docs/formats.md).
//
//   gyrocal_spec: 1
//   sensor: triad
//   gyro: {model, serial}
//   T_ref_C: 25
//   warnings: ["gyro x: ...", ...]   (TriadWarnings; absent without any)
//   axes:
//     x: {parameters: {eps_K_ppm, bias_deg_h, ia_Y_mrad, ia_Z_mrad, g_X_deg_h_per_g, ...},
//         noise: {...}, fit: ..., ieee952: ...}
//     y: ...
//     z: ...
//   inter_axis_angles_deg: {xy: {value, sigma}, xz: ..., yz: ...}
//   scale_misalignment_matrix: [[...], [...], [...]]
//   covariance: {parameters: [x.eps_K_ppm, ...], matrix: [...]}
//   provenance: ...
//
// Each axis holds the v1 keys with the triad's names (calib/triad.h).
#pragma once

#include <string>

#include "calib/triad.h"
#include "io/spec_io.h"

namespace gyrocal {

// Throws Error(file, line, what). The axes' theta_x/theta_y come from their
// ia angles; an axis's own covariance is not read back (the top-level one
// and the inter-axis angles are what a file gives).
TriadSpec ReadTriadSpec(const std::string& path);
// The same from the file's parsed tree (version and sensor checked).
TriadSpec TriadSpecFromYaml(const YAML::Node& root, const std::string& path);

nlohmann::ordered_json TriadSpecToJson(const TriadSpec& spec);
void WriteTriadSpec(const TriadSpec& spec, const std::string& path, SpecFormat format);

}  // namespace gyrocal
