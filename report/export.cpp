#include "report/export.h"

#include "calib/calibration.h"
#include "calib/model.h"

#include <cmath>

#include "calib/error.h"
#include "io/number.h"
#include "calib/units.h"
#include "io/spec_io.h"
#include "report/escape.h"
#include "report/rounding.h"

namespace gyrocal {

// A consumer MEMS accelerometer is near 1e-3 m/s^2/sqrt(Hz) and 1e-4
// m/s^3/sqrt(Hz): past 1 it is a unit slip (ug/sqrt(Hz), a typo), which
// Kalibr would weigh every accelerometer sample by (1e300 was written).
constexpr double kBeyondAnyAccelerometerNoise = 1.0;

void CheckKalibrOptions(const ExportOptions& o) {
  if (!o.update_rate_hz)
    throw Error("kalibr export needs --update-rate-hz (the IMU's sample rate; a spec does not hold it)");
  // Kalibr's YAML reads "inf" or "nan" as a string, not a number: refused.
  const auto positive = [](const std::optional<double>& x, const char* option) {
    if (x && !(std::isfinite(*x) && *x > 0))
      throw Error(std::string(option) + " " + FormatDouble(*x) + ": not a finite number above 0");
  };
  positive(o.update_rate_hz, "--update-rate-hz");
  // An IMU samples at Hz to tens of kHz: a rate past 1 MHz is a unit slip
  // (a period in us, a count) that Kalibr would weigh every sample by.
  if (*o.update_rate_hz > 1e6)
    throw Error("--update-rate-hz " + FormatDouble(*o.update_rate_hz) +
                ": above 1 MHz, not an IMU's sample rate (a period or a count given as a rate?)");
  positive(o.accel_noise_density, "--accel-noise-density");
  positive(o.accel_random_walk, "--accel-random-walk");
  const auto plausible = [](const std::optional<double>& x, const char* option, const char* unit) {
    if (x && *x > kBeyondAnyAccelerometerNoise)
      throw Error(std::string(option) + " " + FormatDouble(*x) + ": above 1 " + unit +
                  ", not an accelerometer's (a MEMS part is near 1e-3; a value in ug or mg?)");
  };
  plausible(o.accel_noise_density, "--accel-noise-density", "m/s^2/sqrt(Hz)");
  plausible(o.accel_random_walk, "--accel-random-walk", "m/s^3/sqrt(Hz)");
}

namespace {

// A value the target needs; undetermined is an error naming the key.
double Need(const Estimate& e, const std::string& key, const std::string& spec_path, const char* target) {
  if (e.undetermined)
    throw Error(spec_path, 0, key + " is undetermined in the spec, and " + target + " needs it");
  return e.value;
}

}  // namespace

void ParseAccelerometerNoise(const std::string& text, ExportOptions* o) {
  const size_t comma = text.find(',');
  double nd = NAN, rw = NAN;
  const bool two = comma != std::string::npos && ParseDouble(text.substr(0, comma), &nd) &&
                   ParseDouble(text.substr(comma + 1), &rw);
  if (!two || !(std::isfinite(nd) && nd > 0 && std::isfinite(rw) && rw > 0))
    throw Error("--accelerometer-noise " + QuotedField(text) +
                ": give ND,RW, the accelerometers' noise density in m/s^2/sqrt(Hz) and random walk in "
                "m/s^3/sqrt(Hz), each a finite number above 0");
  if (nd > kBeyondAnyAccelerometerNoise || rw > kBeyondAnyAccelerometerNoise)
    throw Error("--accelerometer-noise " + QuotedField(text) + ": " +
                (nd > kBeyondAnyAccelerometerNoise ? "ND" : "RW") +
                " above 1, not an accelerometer's (a MEMS part is near 1e-3; a value in ug or mg?)");
  o->accel_noise_density = nd;
  o->accel_random_walk = rw;
}

double KalibrNoiseTerm(const Estimate& e, NoiseIndex n, const std::string& key, const std::string& path,
                       const ExportOptions& o, bool* from_bound) {
  *from_bound = n == kK_deg_h_rt_h && e.undetermined && e.upper_bound && !o.strict;
  if (*from_bound) return *e.upper_bound;
  const char* target = n == kK_deg_h_rt_h ? "Kalibr's gyroscope_random_walk" : "Kalibr's gyroscope_noise_density";
  if (n == kK_deg_h_rt_h && e.undetermined && e.upper_bound)  // --strict: a bound is no measured value
    throw Error(path, 0, key + " is undetermined in the spec (at most " + FormatDouble(*e.upper_bound) +
                             "), and --strict refuses its upper bound for " + target);
  return Need(e, key, path, target);
}

// Kalibr's two accelerometer noise fields, which it requires: as the user
// supplied them (said so: they are not gyrocal's measurement), else an IMU
// spec's measured noise density (the largest of the three, from the
// session's initial still interval). A field neither gives is refused,
// naming the option that supplies it: no number is invented.
std::string KalibrAccelerometerNoise(const ExportOptions& o, const std::string& path) {
  std::optional<double> density = o.accel_noise_density;
  const bool density_measured = !density && o.imu;
  if (density_measured) {
    const auto& d = o.imu->acc_noise_density_m_s2_rt_hz;
    const double largest = *std::max_element(d.begin(), d.end());
    if (largest > 0) density = largest;
  }
  std::string missing;
  if (!density) missing = "accelerometer_noise_density (m/s^2/sqrt(Hz))";
  if (!o.accel_random_walk)
    missing += (missing.empty() ? "" : " and ") + std::string("accelerometer_random_walk (m/s^3/sqrt(Hz))");
  if (!missing.empty())
    throw Error(path, 0, "Kalibr's imu.yaml requires " + missing + ", which " +
                             (o.imu ? "this IMU spec does not hold" : "a gyro's or a gyro triad's spec does not hold") +
                             ": give " + (density ? "--accel-random-walk RW" : "--accelerometer-noise ND,RW") +
                             " (from the accelerometers' own calibration); nothing written");
  std::string s;
  if (density_measured)
    s += "# accelerometer_noise_density: measured, the largest of the IMU session's three (its initial still "
         "interval)\n";
  s += std::string("# accelerometer_") +
       (density_measured ? "random_walk" : "noise_density and accelerometer_random_walk") +
       ": SUPPLIED by the user (--accelerometer-noise), not measured by gyrocal\n";
  s += "accelerometer_noise_density: " + FormatDouble(*density) + "\n";
  s += "accelerometer_random_walk: " + FormatDouble(*o.accel_random_walk) + "\n";
  return s;
}

namespace {

std::string Kalibr(const Spec& spec, const std::string& path, const ExportOptions& o) {
  CheckKalibrOptions(o);
  bool n_from_bound = false, k_from_bound = false;
  const double n = KalibrNoiseTerm(spec.noise[kN_deg_rt_h], kN_deg_rt_h, "N_deg_rt_h", path, o, &n_from_bound);
  const double k = KalibrNoiseTerm(spec.noise[kK_deg_h_rt_h], kK_deg_h_rt_h, "K_deg_h_rt_h", path, o, &k_from_bound);
  std::string s;
  s += "# Kalibr IMU noise model (imu.yaml) from gyrocal spec " + YamlQuoted(path) + "\n";
  s += "# gyro: model " + YamlQuoted(spec.gyro_model) + ", serial " + YamlQuoted(spec.gyro_serial) + "\n";
  s += "# gyroscope_noise_density = N_deg_rt_h * 60 * pi/180 / 3600   [rad/s/sqrt(Hz)]  (N = " + FormatDouble(n) +
       " deg/sqrt(h))\n";
  s += "# gyroscope_random_walk   = K_deg_h_rt_h / 60 * pi/180 / 3600  [rad/s^2/sqrt(Hz)] (K = " + FormatDouble(k) +
       " deg/h/sqrt(h))\n";
  if (k_from_bound)
    s += "# K is undetermined in the spec (the data show no rate random walk): gyroscope_random_walk is its\n"
         "# upper bound, the +1/2 line through the Allan deviation's 68% upper bounds (--strict refuses instead)\n";
  s += KalibrAccelerometerNoise(o, path);
  s += "rostopic: " + YamlQuoted(o.rostopic) + "\n";
  s += "update_rate: " + FormatDouble(*o.update_rate_hz) + "\n";
  s += "gyroscope_noise_density: " + FormatDouble(units::ArwDegRtHToRadSRtHz(n)) + "\n";
  s += "gyroscope_random_walk: " + FormatDouble(units::RrwDegHRtHToRadS2RtHz(k)) + "\n";
  return s;
}

std::string Matlab(const Spec& spec, const std::string& path) {
  std::string s;
  s += "% gyroparams (MATLAB Sensor Fusion and Tracking / Navigation Toolbox) from gyrocal spec " + MatlabString(path) +
       "\n";
  s += "% gyro: model " + MatlabString(spec.gyro_model) + ", serial " + MatlabString(spec.gyro_serial) + "\n";
  s += "% A single-axis gyro: its input axis is the sensor z axis; x and y are zero.\n";
  s += "% Undetermined spec entries are left out (gyroparams default 0) and named below.\n";
  std::string props, left_out;
  auto add = [&](const char* name, const Estimate& e, const char* key, double factor, const char* unit) {
    if (e.undetermined) {  // a bound is no measured value: gyroparams would take it as one (the triad's alike)
      left_out += std::string("%   ") + key + " (" + name + ")" +
                  (e.upper_bound ? ": undetermined, at most " + FormatDouble(*e.upper_bound) : "") + "\n";
      return;
    }
    props += std::string("    '") + name + "', [0 0 " + FormatDouble(e.value * factor) + "], ...  % " + unit +
             ", from " + key + " = " + FormatDouble(e.value) + "\n";
  };
  const double deg_h_to_rad_s = units::DegHToRadS(1.0);
  add("ConstantBias", spec.Param("bias_deg_h"), "bias_deg_h", deg_h_to_rad_s, "rad/s");
  add("NoiseDensity", spec.noise[kN_deg_rt_h], "N_deg_rt_h", units::ArwDegRtHToRadSRtHz(1.0), "(rad/s)/sqrt(Hz)");
  add("BiasInstability", spec.noise[kB_deg_h], "B_deg_h", deg_h_to_rad_s, "rad/s");
  add("RandomWalk", spec.noise[kK_deg_h_rt_h], "K_deg_h_rt_h", units::RrwDegHRtHToRadS2RtHz(1.0), "(rad/s)*sqrt(Hz)");
  add("TemperatureBias", spec.Param("bias_T1_deg_h_per_C"), "bias_T1_deg_h_per_C", deg_h_to_rad_s, "(rad/s)/degC");
  // A positive eps_K makes the output smaller: output = input (1 - 1e-6 eps_K),
  // while gyroparams scales the output by (1 + TemperatureScaleFactor/100 dT).
  add("TemperatureScaleFactor", spec.Param("eps_K_T1_ppm_per_C"), "eps_K_T1_ppm_per_C", -1e-4,
      "%/degC (sign flipped: gyrocal's eps_K reduces the output)");
  const Estimate& tx = spec.Param("theta_x_mrad");
  const Estimate& ty = spec.Param("theta_y_mrad");
  if (tx.undetermined || ty.undetermined) {
    left_out += "%   theta_x_mrad, theta_y_mrad (AxesMisalignment)\n";
  } else {
    // Row 3: the share of the x and y rates the input axis sees, in percent
    // (the input axis in RA, calib/model.h).
    const Eigen::Vector3d a_RA = InputAxis_RA(spec.Blocks().mis);
    props += "    'AxesMisalignment', [100 0 0; 0 100 0; " + FormatDouble(100 * a_RA(0)) + " " +
             FormatDouble(100 * a_RA(1)) + " 100], ...  % percent, from theta_x_mrad = " +
             FormatDouble(tx.value) + ", theta_y_mrad = " + FormatDouble(ty.value) + "\n";
  }
  const Estimate& eps = spec.Param("eps_K_ppm");
  s += "% Not representable in gyroparams: eps_K_ppm = " +
       (eps.undetermined ? std::string("undetermined")
                         : FormatDouble(eps.value) + " (" + ScaleFactorErrorWords(eps.value, eps.sigma) + ")") +
       " (constant scale-factor error), and the asymmetry, nonlinearity and other temperature terms.\n";
  // gyroparams takes the gyro's own temperature: the lag behind a chamber
  // has no place there, so it is named as dropped.
  if (spec.thermal_lag)
    s += "% Not representable in gyroparams: thermal_lag_s = " +
         (spec.thermal_lag->undetermined ? std::string("undetermined") : FormatDouble(spec.thermal_lag->value) + " s") +
         " (the gyro's first-order lag behind the chamber; its temperature inputs are the gyro's own).\n";
  if (!left_out.empty()) s += "% Undetermined in the spec, left out:\n" + left_out;
  s += "params = gyroparams( ...\n" + props;
  s += spec.full_scale_deg_s
           ? "    'MeasurementRange', " + FormatDouble(units::DegToRad(*spec.full_scale_deg_s)) +
                 ");  % rad/s, from full_scale_deg_s = " + FormatDouble(*spec.full_scale_deg_s) + "\n"
           : "    'MeasurementRange', Inf);  % no full_scale_deg_s in the spec\n";
  return s;
}

}  // namespace

std::string ExportSpec(const Spec& spec, const std::string& spec_path, ExportFormat format,
                       const ExportOptions& options) {
  switch (format) {
    case ExportFormat::kKalibr: return Kalibr(spec, spec_path, options);
    case ExportFormat::kMatlab: return Matlab(spec, spec_path);
    case ExportFormat::kJson: return SpecToText(spec, SpecFormat::kJson);
  }
  return "";
}

std::string ExportCalibration(const Calibration& c, ExportFormat format, ExportOptions options) {
  if (c.sensor == Sensor::kSingle) return ExportSpec(c.gyro, c.path, format, options);
  options.imu = c.imu;
  return ExportTriadSpec(c.triad, c.path, format, options);
}

}  // namespace gyrocal
