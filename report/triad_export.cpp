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
    const double gain = 1.0 / units::OnePlusPpm(b.sf[kEpsK0_ppm]);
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

// The largest value of a noise term over the three gyros (Kalibr holds one),
// each by the single gyro's rule (KalibrNoiseTerm); the gyros whose value
// is an upper bound are added to *from_bound ("x", "x, z").
double LargestNoise(const TriadSpec& spec, NoiseIndex n, const std::string& path, const ExportOptions& o,
                    std::string* from_bound) {
  double v = 0;
  for (int i = 0; i < kTriadAxes; ++i) {
    bool bound = false;
    const std::string key = std::string(kTriadAxisNames[i]) + "." + kNoise[n].key;
    v = std::max(v, KalibrNoiseTerm(spec.axes[i].noise[n], n, key, path, o, &bound));
    if (bound) *from_bound += (from_bound->empty() ? "" : ", ") + std::string(kTriadAxisNames[i]);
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
  // b / k0 is Kalibr's b: raw / k0 = M f + b / k0, the offset of the output
  // (output-referred), not the input-referred b / k.
  return "# accelerometers: a_m = M f + b (m/s^2; a_m the output over the nominal scale k0); bias_m_s2 is Kalibr's b,\n"
         "# the output's offset b_raw / k0 (output-referred, not the input-referred b_raw / k)\n"
         "accelerometers:\n" + Matrix("M", M) + "    bias_m_s2: [" + FormatDouble(p[3] / k0) + ", " +
         FormatDouble(p[4] / k0) + ", " + FormatDouble(p[5] / k0) + "]\n";
}

std::string KalibrTriad(const TriadSpec& spec, const std::string& path, const ExportOptions& o) {
  CheckKalibrOptions(o);
  std::string n_bound, k_bound;
  const double n = LargestNoise(spec, kN_deg_rt_h, path, o, &n_bound);
  const double k = LargestNoise(spec, kK_deg_h_rt_h, path, o, &k_bound);
  const std::string accel_noise = KalibrAccelerometerNoise(o, path);
  const KalibrGyroModel m = KalibrGyros(spec);
  std::string s = "# Kalibr IMU (imu.yaml, scale-misalignment intrinsics) from gyrocal triad spec " + YamlQuoted(path) + "\n";
  s += "# gyros: w_m = M C_gyro_i w_i + A f_i + b (rad/s; f_i in m/s^2, unit axes; b the gyros' bias)\n";
  s += "# noise: the largest of the three gyros' N and K\n";
  if (!k_bound.empty())
    s += "# K is undetermined for gyro " + k_bound + " (the data show no rate random walk): gyroscope_random_walk\n"
         "# counts its upper bound, the +1/2 line through the Allan deviation's 68% upper bounds (--strict refuses "
         "instead)\n";
  s += "# not representable here: asymmetry, nonlinearity, quadratic g and temperature terms\n";
  s += "rostopic: " + YamlQuoted(o.rostopic) + "\n";
  s += "update_rate: " + FormatDouble(*o.update_rate_hz) + "\n";
  s += accel_noise;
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

// "[a b c]" of three numbers.
std::string MatlabVector(const Eigen::Vector3d& v) {
  return "[" + FormatDouble(v(0) + 0.0) + " " + FormatDouble(v(1) + 0.0) + " " + FormatDouble(v(2) + 0.0) + "]";
}

// A noise term of the three gyros in gyroparams' unit (factor per file
// unit): 0 for a gyro where it is undetermined, named in *left_out with its
// bound (gyroparams would take a bound as a measured value).
Eigen::Vector3d MatlabNoise(const TriadSpec& spec, NoiseIndex n, double factor, const char* name,
                            std::string* left_out) {
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  for (int i = 0; i < kTriadAxes; ++i) {
    const Estimate& e = spec.axes[i].noise[n];
    if (!e.undetermined) {
      v(i) = factor * e.value;
      continue;
    }
    *left_out += std::string("%   ") + kTriadAxisNames[i] + "." + kNoise[n].key + " (" + name + "): undetermined" +
                 (e.upper_bound ? ", at most " + FormatDouble(*e.upper_bound) + " " + kNoise[n].unit : "") +
                 "; 0 here\n";
  }
  return v;
}

// What gyroparams cannot hold, or the spec did not determine, one line each:
// the cross-axis g-terms (AccelerationBias is one per axis, along it), and
// each parameter undetermined or not shown by the data (held).
std::string MatlabLeftOutParameters(const TriadSpec& spec) {
  std::string s;
  for (int i = 0; i < kTriadAxes; ++i) {
    const std::string axis = std::string(kTriadAxisNames[i]) + ".";
    for (const char* g : {"g_IRX_deg_h_per_g", "g_IRY_deg_h_per_g"}) {
      const int k = ParamIndex(g);
      const Estimate& e = spec.axes[i].parameters[k];
      if (!TermAbsent(k, e) && e.value != 0.0)
        s += "%   " + axis + TriadKey(i, k) + " = " + FormatDouble(e.value) + " deg/h/g (cross-axis: no place in "
             "AccelerationBias)\n";
    }
    for (int k = 0; k < static_cast<int>(kParams.size()); ++k) {
      const Estimate& e = spec.axes[i].parameters[k];
      if (e.undetermined || e.not_significant)
        s += "%   " + axis + TriadKey(i, k) + ": " + (e.undetermined ? "undetermined" : "not shown by the data") +
             ", held at " + FormatDouble(e.value) + "\n";
    }
  }
  return s;
}

std::string MatlabTriad(const TriadSpec& spec, const std::string& path) {
  const KalibrGyroModel k = KalibrGyros(spec);  // w_m = M C w + A f + b: gyroparams' (AxesMisalignment/100) w + ...
  const Eigen::Matrix3d mis = 100.0 * k.M * k.C_gyro_i;
  std::string left_out;
  const Eigen::Vector3d nd = MatlabNoise(spec, kN_deg_rt_h, units::ArwDegRtHToRadSRtHz(1.0), "NoiseDensity", &left_out);
  const Eigen::Vector3d bi = MatlabNoise(spec, kB_deg_h, units::DegHToRadS(1.0), "BiasInstability", &left_out);
  const Eigen::Vector3d rw = MatlabNoise(spec, kK_deg_h_rt_h, units::RrwDegHRtHToRadS2RtHz(1.0), "RandomWalk", &left_out);
  left_out += MatlabLeftOutParameters(spec);
  std::string s = "% gyroparams (MATLAB) from gyrocal triad spec " + MatlabString(path) + "\n";
  s += "% gyroparams measures (AxesMisalignment/100) w + ConstantBias + AccelerationBias .* f (rad/s; w, f in unit\n";
  s += "% axes, f the specific force in m/s^2): AxesMisalignment row i = 100 x gyro i's input axis / (1 + 1e-6 eps_K_i)\n";
  s += "% (percent; the diagonal carries the scale factors), ConstantBias and AccelerationBias (each gyro's g-term\n";
  s += "% along its own axis) over the same (1 + 1e-6 eps_K_i). Not representable: asymmetry, nonlinearity and\n";
  s += "% quadratic g terms. Not written for a triad: the temperature terms (TemperatureBias, TemperatureScaleFactor).\n";
  if (!left_out.empty()) s += "% Left out (0 in the call) or held:\n" + left_out;
  s += "params = gyroparams( ...\n";
  s += "    'ConstantBias', " + MatlabVector(k.b_rad_s) + ", ...  % rad/s\n";
  s += "    'AccelerationBias', " + MatlabVector(k.A.diagonal()) + ", ...  % (rad/s)/(m/s^2)\n";
  s += "    'NoiseDensity', " + MatlabVector(nd) + ", ...  % (rad/s)/sqrt(Hz), from N_deg_rt_h\n";
  s += "    'BiasInstability', " + MatlabVector(bi) + ", ...  % rad/s, from B_deg_h\n";
  s += "    'RandomWalk', " + MatlabVector(rw) + ", ...  % (rad/s)*sqrt(Hz), from K_deg_h_rt_h\n";
  s += "    'AxesMisalignment', [";
  for (int r = 0; r < 3; ++r)
    s += FormatDouble(mis(r, 0) + 0.0) + " " + FormatDouble(mis(r, 1) + 0.0) + " " + FormatDouble(mis(r, 2) + 0.0) +
         (r < 2 ? "; " : "");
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
