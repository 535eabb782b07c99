#include <Eigen/QR>

#include <algorithm>

#include "calib/error.h"
#include "calib/kinematics.h"
#include "calib/units.h"
#include "io/number.h"
#include "io/triad_spec_io.h"
#include "report/escape.h"
#include "report/export.h"

namespace gyrocal {

KalibrGyroModel KalibrGyros(const TriadSpec& spec) {
  KalibrGyroModel k;
  Eigen::Matrix3d S;
  const double per_g = units::DegHToRadS(1.0) / kStandardGravity_m_s2;  // deg/h/g -> (rad/s)/(m/s^2)
  for (int i = 0; i < kTriadAxes; ++i) {
    const ModelBlocks b = spec.axes[i].Blocks();
    const double gain = 1.0 / (1.0 + 1e-6 * b.sf[kEpsK0_ppm]);
    S.row(i) = gain * InputAxis_U(i, b.mis).transpose();
    k.b_rad_s(i) = gain * units::DegHToRadS(b.bias[kBias_deg_h]);
    const auto c = GyroCaseAxes(i);  // g_IRX, g_IRY, g_IRA along unit axes c[0], c[1], c[2]
    k.A(i, c[0]) = gain * per_g * b.bias[kG_IRX_deg_h_per_g];
    k.A(i, c[1]) = gain * per_g * b.bias[kG_IRY_deg_h_per_g];
    k.A(i, c[2]) = gain * per_g * b.bias[kG_IRA_deg_h_per_g];
  }
  // S = M C with M lower-triangular: S^T = Q R, so C = Q^T and M = R^T, with
  // signs making M's diagonal positive (C then stays near the identity).
  const Eigen::HouseholderQR<Eigen::Matrix3d> qr(S.transpose());
  Eigen::Matrix3d Q = qr.householderQ(), R = qr.matrixQR().triangularView<Eigen::Upper>();
  for (int i = 0; i < 3; ++i)
    if (R(i, i) < 0) {
      R.row(i) *= -1;
      Q.col(i) *= -1;
    }
  k.M = R.transpose();
  k.C_gyro_i = Q.transpose();
  return k;
}

namespace {

std::string Row(const Eigen::Matrix3d& m, int r) {
  return "[" + FormatDouble(m(r, 0) + 0.0) + ", " + FormatDouble(m(r, 1) + 0.0) + ", " + FormatDouble(m(r, 2) + 0.0) + "]";
}

std::string Matrix(const char* key, const Eigen::Matrix3d& m) {
  return std::string("    ") + key + ": [" + Row(m, 0) + ", " + Row(m, 1) + ", " + Row(m, 2) + "]\n";
}

// The largest value of a noise term over the three gyros (Kalibr holds one);
// an undetermined one is an error naming it.
double LargestNoise(const TriadSpec& spec, NoiseIndex n, const std::string& path) {
  double v = 0;
  for (int i = 0; i < kTriadAxes; ++i) {
    const Estimate& e = spec.axes[i].noise[n];
    const bool bound = e.undetermined && e.upper_bound;
    if (e.undetermined && !bound)
      throw Error(path, 0, std::string("gyro ") + kTriadAxisNames[i] + ": " + kNoise[n].key +
                               " is undetermined in the spec, and Kalibr needs it");
    v = std::max(v, bound ? *e.upper_bound : e.value);
  }
  return v;
}

// An IMU's accelerometers in Kalibr's form: a_m = M f + b (m/s^2), M lower
// triangular. Ours is raw = diag(k) A f + b with A's rows the sensing axes
// (lower triangular by the frame's definition), so M = diag(k / k0) A and
// b / k0, k0 the scale the data's unit gives (the mean k for counts).
std::string KalibrAccelerometers(const ImuCalibration& c) {
  const double* p = c.accel.data();
  double k0 = c.acc_unit == AccelUnit::kMS2 ? 1.0 : c.acc_unit == AccelUnit::kG ? 1.0 / kStandardGravity_m_s2
                                                                                 : (p[0] + p[1] + p[2]) / 3.0;
  const Eigen::Matrix3d M = Eigen::Vector3d(p[0] / k0, p[1] / k0, p[2] / k0).asDiagonal() * AccelAxes(p);
  return "accelerometers:\n" + Matrix("M", M) + "    bias_m_s2: [" + FormatDouble(p[3] / k0) + ", " +
         FormatDouble(p[4] / k0) + ", " + FormatDouble(p[5] / k0) + "]\n";
}

std::string KalibrTriad(const TriadSpec& spec, const std::string& path, const ExportOptions& o) {
  CheckKalibrOptions(o);
  const double n = LargestNoise(spec, kN_deg_rt_h, path), k = LargestNoise(spec, kK_deg_h_rt_h, path);
  const KalibrGyroModel m = KalibrGyros(spec);
  std::string s = "# Kalibr IMU (imu.yaml, scale-misalignment intrinsics) from gyrocal triad spec " + YamlQuoted(path) + "\n";
  s += "# gyros: w_m = M C_gyro_i w_i + A f_i + b (rad/s; f_i in m/s^2, unit axes; b the gyros' bias)\n";
  s += "# noise: the largest of the three gyros' N and K (an undetermined K: its upper bound)\n";
  s += "# not representable here: asymmetry, nonlinearity, quadratic g and temperature terms\n";
  s += "rostopic: " + YamlQuoted(o.rostopic) + "\n";
  s += "update_rate: " + FormatDouble(*o.update_rate_hz) + "\n";
  std::optional<double> acc_density = o.accel_noise_density;
  if (!acc_density && o.imu)  // the largest of the three, from the session's initial interval
    acc_density = *std::max_element(o.imu->acc_noise_density_m_s2_rt_hz.begin(), o.imu->acc_noise_density_m_s2_rt_hz.end());
  if (acc_density && *acc_density > 0) s += "accelerometer_noise_density: " + FormatDouble(*acc_density) + "\n";
  if (o.accel_random_walk) s += "accelerometer_random_walk: " + FormatDouble(*o.accel_random_walk) + "\n";
  s += "gyroscope_noise_density: " + FormatDouble(units::ArwDegRtHToRadSRtHz(n)) + "\n";
  s += "gyroscope_random_walk: " + FormatDouble(units::RrwDegHRtHToRadS2RtHz(k)) + "\n";
  s += "model: scale-misalignment\n";
  s += "gyroscopes:\n";
  s += Matrix("M", m.M) + Matrix("A", m.A) + Matrix("C_gyro_i", m.C_gyro_i);
  s += "    bias_rad_s: [" + FormatDouble(m.b_rad_s(0)) + ", " + FormatDouble(m.b_rad_s(1)) + ", " +
       FormatDouble(m.b_rad_s(2)) + "]\n";
  if (o.imu) s += KalibrAccelerometers(*o.imu);
  return s;
}

std::string MatlabTriad(const TriadSpec& spec, const std::string& path) {
  std::string s = "% gyroparams (MATLAB) from gyrocal triad spec " + MatlabString(path) + "\n";
  s += "% AxesMisalignment: row i = 100 x gyro i's input axis in unit axes (percent), diagonal 100;\n";
  s += "% AccelerationBias: each gyro's g-term along its own axis. Not representable: eps_K, the\n";
  s += "% cross-axis g-terms, asymmetry, nonlinearity and the quadratic g terms.\n";
  Eigen::Matrix3d mis = Eigen::Matrix3d::Identity() * 100;
  std::string bias, accel;
  const double per_g = units::DegHToRadS(1.0) / kStandardGravity_m_s2;
  for (int i = 0; i < kTriadAxes; ++i) {
    const ModelBlocks b = spec.axes[i].Blocks();
    const Eigen::Vector3d a = InputAxis_U(i, b.mis);
    for (int j = 0; j < 3; ++j)
      if (j != i) mis(i, j) = 100 * a(j);
    bias += (i ? " " : "") + FormatDouble(units::DegHToRadS(b.bias[kBias_deg_h]));
    accel += (i ? " " : "") + FormatDouble(per_g * b.bias[kG_IRA_deg_h_per_g]);
  }
  s += "params = gyroparams( ...\n";
  s += "    'ConstantBias', [" + bias + "], ...  % rad/s\n";
  s += "    'AccelerationBias', [" + accel + "], ...  % (rad/s)/(m/s^2)\n";
  s += "    'AxesMisalignment', [";
  for (int r = 0; r < 3; ++r)
    s += FormatDouble(mis(r, 0)) + " " + FormatDouble(mis(r, 1)) + " " + FormatDouble(mis(r, 2)) + (r < 2 ? "; " : "");
  s += "]);  % percent\n";
  return s;
}

}  // namespace

std::string ExportTriadSpec(const TriadSpec& spec, const std::string& spec_path, ExportFormat format,
                            const ExportOptions& options) {
  switch (format) {
    case ExportFormat::kKalibr: return KalibrTriad(spec, spec_path, options);
    case ExportFormat::kMatlab: return MatlabTriad(spec, spec_path);
    case ExportFormat::kJson:
      return JsonText(TriadSpecToJson(spec));
  }
  return "";
}

}  // namespace gyrocal
