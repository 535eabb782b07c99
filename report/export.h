// export.h: a spec in the formats of other tools (Kalibr, MATLAB, JSON).
#pragma once

#include <optional>
#include <string>

#include <Eigen/Core>

#include "calib/spec.h"
#include "calib/imu.h"
#include "calib/triad.h"

namespace gyrocal {

enum class ExportFormat { kKalibr, kMatlab, kJson };

struct ExportOptions {
  std::optional<double> update_rate_hz;  // Kalibr's update_rate (the spec does not hold it)
  std::string rostopic = "/imu0";
  // Kalibr's imu.yaml also needs the accelerometer's noise (not part of a gyro
  // spec), supplied by the user (--accelerometer-noise ND,RW, or
  // --accel-noise-density and --accel-random-walk): written with a comment
  // that they were supplied, not measured. Kalibr requires both: without
  // them any export is refused (an IMU's measured density stands in for the
  // first).
  std::optional<double> accel_noise_density;  // m/s^2/sqrt(Hz)
  std::optional<double> accel_random_walk;    // m/s^3/sqrt(Hz)
  // An undetermined K: Kalibr's random walk from its upper bound (with a
  // comment), unless strict, which refuses as for any undetermined value.
  // One rule for a gyro and each gyro of a triad (KalibrNoiseTerm).
  bool strict = false;
  // An IMU's accelerometers (a spec with `accelerometer`): Kalibr's
  // lower-triangular M (raw = M f + b, relative to the nominal scale) and
  // bias, and its noise density when accel_noise_density is not given.
  std::optional<ImuCalibration> imu;
};

// Kalibr's two accelerometer fields, with the comment lines that say where
// they come from (KalibrAccelerometerNoise in export.cpp): one gyro's,
// a triad's and an IMU's export alike. Throws Error naming the option.
std::string KalibrAccelerometerNoise(const ExportOptions& o, const std::string& path);

// Kalibr's options: an update rate, and each rate or noise given a finite
// number above 0; throws Error naming the option.
void CheckKalibrOptions(const ExportOptions& options);

// --accelerometer-noise "ND,RW": the accelerometers' noise density
// (m/s^2/sqrt(Hz)) and random walk (m/s^3/sqrt(Hz)), each a finite number
// above 0, into options; throws Error naming the option otherwise.
void ParseAccelerometerNoise(const std::string& text, ExportOptions* options);

// A noise term Kalibr needs, in the spec's unit (N_deg_rt_h, K_deg_h_rt_h):
// its value. An undetermined K gives its upper bound (*from_bound set),
// unless options.strict; any other undetermined term throws Error naming
// `key` (as the spec names it: "K_deg_h_rt_h", "y.K_deg_h_rt_h").
double KalibrNoiseTerm(const Estimate& e, NoiseIndex n, const std::string& key, const std::string& spec_path,
                       const ExportOptions& options, bool* from_bound);

// Throws Error naming the spec key when the target needs a value the spec
// does not hold (undetermined), or a required option is missing.
std::string ExportSpec(const Spec& spec, const std::string& spec_path, ExportFormat format,
                       const ExportOptions& options);

// A triad's linear model in Kalibr's scale-misalignment form (its
// ScaledMisalignedImu): the gyros measure
//   w_m = M C_gyro_i w_i + A f_i + b      (rad/s; f_i in m/s^2)
// with w_i, f_i in the unit's axes, M lower-triangular, C_gyro_i a rotation.
// From gyrocal's model: row i of M C_gyro_i is a_i / (1 + 1e-6 eps_K_i)
// (split by a QR decomposition), A's row i the g-terms g_<J> / (1 + eps_K_i)
// and b_i the bias / (1 + eps_K_i). The asymmetry, nonlinearity, quadratic
// g and temperature terms have no place in it.
struct KalibrGyroModel {
  Eigen::Matrix3d M, C_gyro_i, A;
  Eigen::Vector3d b_rad_s;
};
KalibrGyroModel KalibrGyros(const TriadSpec& spec);

// A triad's spec for Kalibr (imu.yaml with the scale-misalignment
// intrinsics and every field Kalibr requires), MATLAB (gyroparams: the 3x3
// AxesMisalignment 100 M C_gyro_i, whose diagonal carries the scale
// factors, ConstantBias b, AccelerationBias A's diagonal and the noise
// terms, each left out one named) or JSON. Throws Error as ExportSpec, and
// for Kalibr when the accelerometer noise is neither supplied nor measured.
std::string ExportTriadSpec(const TriadSpec& spec, const std::string& spec_path, ExportFormat format,
                            const ExportOptions& options);

// A spec of any sensor, named by its path: ExportSpec, or ExportTriadSpec
// (an IMU's with its accelerometers: options.imu is the calibration's).
struct Calibration;
std::string ExportCalibration(const Calibration& calibration, ExportFormat format, ExportOptions options);

}  // namespace gyrocal
