// The IMU spec: a triad's spec (io/triad_spec_io.h) for the gyros, plus
// `accelerometer` and `imu_session` (docs/formats.md).
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>

#include "calib/error.h"
#include "calib/units.h"
#include "io/atomic_file.h"
#include "io/finite_tree.h"
#include "io/imu_io.h"
#include "io/spec_sections_json.h"
#include "io/triad_spec_io.h"
#include "io/yaml_util.h"

namespace gyrocal {

namespace {

using J = nlohmann::ordered_json;

J Quantity(double value, double sigma, const std::string& unit) {
  return J{{"value", value}, {"sigma", sigma}, {"unit", unit}};
}

// The angle (deg) between accelerometers i and j, and its sigma by the
// gradient over the three angle parameters.
std::pair<double, double> AccelAngle(const AccelTriadFit& a, int i, int j) {
  auto angle = [&](const std::array<double, kAccelParams>& p) {
    const Eigen::Matrix3d ax = AccelAxes(p.data());
    return units::RadToDeg(std::acos(std::clamp(ax.row(i).dot(ax.row(j)), -1.0, 1.0)));
  };
  Eigen::Matrix<double, 1, kAccelParams> grad = Eigen::Matrix<double, 1, kAccelParams>::Zero();
  for (int k = 6; k < kAccelParams; ++k) {
    auto up = a.p, down = a.p;
    up[k] += 1e-6, down[k] -= 1e-6;
    grad(k) = (angle(up) - angle(down)) / 2e-6;
  }
  return {angle(a.p), std::sqrt((grad * a.covariance * grad.transpose())(0, 0))};
}

J AccelerometerJson(const ImuFit& fit) {
  const AccelTriadFit& a = fit.accel;
  const AccelUnit unit = fit.calibration.acc_unit;
  const std::string du = AccelUnitText(unit);
  J axes = J::object();
  for (int i = 0; i < 3; ++i) {
    const double k = a.p[i], sk = std::sqrt(a.covariance(i, i)), b = a.p[3 + i], sb = std::sqrt(a.covariance(3 + i, 3 + i));
    J p = J::object();
    p["scale_factor"] = Quantity(k, sk, du + " per m/s^2");
    if (a.nominal_scale > 0)  // against the unit's or the plan's nominal
      p["scale_factor_error_ppm"] = J{{"value", 1e6 * (k / a.nominal_scale - 1.0)}, {"sigma", 1e6 * sk / a.nominal_scale}};
    p["bias_m_s2"] = J{{"value", b / k}, {"sigma", sb / k}};
    if (unit != AccelUnit::kMS2) p["bias"] = Quantity(b, sb, du);
    p["noise_density_m_s2_rt_hz"] = J{{"value", fit.calibration.acc_noise_density_m_s2_rt_hz[i]}};
    for (int m = 0; m < 3; ++m) {
      const std::string name = kAccelAngleNames[m];
      if (name[0] != kTriadAxisNames[i][0]) continue;
      p[std::string("ia_") + name.substr(5) + "_mrad"] =
          J{{"value", 1e3 * a.p[6 + m]}, {"sigma", 1e3 * std::sqrt(a.covariance(6 + m, 6 + m))}};
    }
    axes[kTriadAxisNames[i]] = J{{"parameters", p}};
  }
  J angles = J::object();
  const int pairs[3][2] = {{0, 1}, {0, 2}, {1, 2}};
  const char* names[3] = {"xy", "xz", "yz"};
  for (int q = 0; q < 3; ++q) {
    const auto [v, s] = AccelAngle(a, pairs[q][0], pairs[q][1]);
    angles[names[q]] = J{{"value", v}, {"sigma", s}};
  }
  J cov = J::array();
  for (int r = 0; r < kAccelParams; ++r) {
    J row = J::array();
    for (int c = 0; c < kAccelParams; ++c) row.push_back(a.covariance(r, c));
    cov.push_back(row);
  }
  return J{{"unit", AccelUnitSuffix(unit)},
           {"frame", "X along the x accelerometer, Y in the plane of x and y, Z = X x Y (right-handed)"},
           {"axes", axes},
           {"inter_axis_angles_deg", angles},
           {"covariance", J{{"parameters", {"x.k", "y.k", "z.k", "x.b", "y.b", "z.b", "y.ia_X", "z.ia_X", "z.ia_Y"}},
                            {"units", "data unit per m/s^2, data unit, rad"},
                            {"matrix", cov}}}};
}

J SessionJson(const ImuFit& fit, const ImuPlan& plan) {
  J poses = J::array();
  for (const StaticPose& p : fit.poses) {
    const Eigen::Vector3d up = AccelForce_m_s2(fit.calibration.accel.data(), p.acc_mean).normalized();
    poses.push_back(J{{"t_begin_s", p.t_begin_s}, {"t_end_s", p.t_end_s}, {"up", {up(0), up(1), up(2)}}});
  }
  J rotations = J::array();
  for (const ImuRotation& r : fit.rotations)
    rotations.push_back(J{{"t_begin_s", r.t_begin_s}, {"t_end_s", r.t_end_s}, {"angle_deg", r.angle_deg},
                          {"misfit_mrad", r.misfit_mrad}, {"left_out", r.left_out}});
  J session = {{"procedure", plan.procedure == ImuProcedure::kKnownRotations ? "known_rotations" : "free_rotation"},
               {"gravity_m_s2", plan.gravity_m_s2},
               {"gravity_source", plan.gravity_source},
               {"rate_unit", GyroUnitSuffix(fit.calibration.rate_unit)},
               {"rate_nominal_per_deg_s", fit.calibration.gyro_per_deg_h * units::kSecondsPerHour}};
  const std::array<double, 3>& zero = fit.calibration.gyro_zero_counts;
  if (zero != std::array<double, 3>{}) session["rate_zero_counts"] = {zero[0], zero[1], zero[2]};
  session.update(J{{"threshold", fit.threshold},
                   {"accelerometer_rms_m_s2", fit.accel.rms_m_s2},
                   {"gyro_rms_mrad", fit.gyro_rms_mrad},
                   {"notes", fit.notes},
                   {"poses", poses},
                   {"rotations", rotations}});
  return session;
}

// A gyro's scale factor in the data's unit per deg/s: K0 / (1 + eps_K), the
// output per input of the model's eps_K at the nominal K0.
double GyroScaleFactor(double k0_per_deg_s, double eps_K_ppm) { return k0_per_deg_s / units::OnePlusPpm(eps_K_ppm); }

TriadSpec GyrosWithScale(const ImuFit& fit) {
  TriadSpec t = fit.gyros;
  const double k0 = fit.calibration.gyro_per_deg_h * units::kSecondsPerHour;
  for (int i = 0; i < 3; ++i) {
    const Estimate& e = t.axes[i].Param("eps_K_ppm");
    const double d = units::OnePlusPpm(e.value);
    t.axes[i].extra.push_back(
        {"scale_factor", Quantity(GyroScaleFactor(k0, e.value), k0 * 1e-6 * e.sigma.value_or(0) / (d * d),
                                  std::string(GyroUnitText(fit.calibration.rate_unit)) + " per deg/s")
                             .dump()});
  }
  return t;
}

}  // namespace

J ImuSpecToJson(const ImuFit& fit, const ImuPlan& plan, const ImuSpecInfo& info) {
  TriadSpec gyros = GyrosWithScale(fit);
  gyros.gyro_model = info.model, gyros.gyro_serial = info.serial;
  gyros.extra = {{"accelerometer", AccelerometerJson(fit).dump()}, {"imu_session", SessionJson(fit, plan).dump()}};
  gyros.warnings = fit.warnings;  // the session's, with each gyro's (TriadWarnings)
  J j = TriadSpecToJson(gyros);
  j["provenance"] = J{{"plan", info.plan_path},
                      {"data", J::array({J{{"file", info.data_path}, {"sha256", info.data_sha256},
                                           {"rows", info.rows}}})},
                      {"command", info.command},
                      {"time_utc", info.time_utc}};
  if (!info.gyrocal_version.empty()) j["provenance"]["gyrocal_version"] = info.gyrocal_version;
  if (!info.test_date.empty()) {
    j["provenance"]["test_date"] = info.test_date;
    j["provenance"]["test_date_source"] = "given with --test-date";
  }
  if (!info.lot.empty()) j["provenance"]["lot"] = info.lot;
  return j;
}

void WriteImuSpec(const ImuFit& fit, const ImuPlan& plan, const ImuSpecInfo& info, const std::string& path,
                  SpecFormat format) {
  const J tree = ImuSpecToJson(fit, plan, info);
  RequireFiniteNumbers(tree, path);  // nlohmann would write NaN as null
  WriteFileAtomic(path, format == SpecFormat::kJson ? tree.dump(2, ' ', false, J::error_handler_t::replace) + "\n"
                                                    : JsonToYaml(tree));
}

bool IsImuSpecTree(const YAML::Node& root) { return root.IsMap() && root["accelerometer"] && root["imu_session"]; }

namespace {

// The map `key` of `parent` (named `where`), or Error naming the file and
// the line of the parent that lacks it.
YAML::Node MapIn(const YAML::Node& parent, const std::string& key, const std::string& where, const std::string& path) {
  const YAML::Node n = parent[key];
  if (!n) throw Error(path, LineOf(parent), "'" + where + "' has no '" + key + "'");
  RequireMap(n, "'" + where + "." + key + "'", path);
  return n;
}

// An estimate's value in its range: `key`.value of the parameters map.
double ValueIn(const YAML::Node& params, const std::string& key, const std::string& where, const NumberRange& range,
               const std::string& path) {
  return ReadNumberIn(MapIn(params, key, where, path)["value"], "'" + where + "." + key + "'", range, path);
}

// A scale factor's unit as written against the one its section's unit
// line gives: the unit line edited alone (accelerometer.unit: counts made
// m_s2) would read the scales, written in counts, as m/s^2 per m/s^2: an
// export 1670 times off. Refused by line.
void RefuseScaleUnitOtherThanSections(const YAML::Node& scale, const std::string& where, const std::string& unit,
                                      const std::string& unit_key, const std::string& path) {
  const YAML::Node u = scale && scale.IsMap() ? scale["unit"] : YAML::Node();
  if (!u) return;
  const std::string written = ReadString(u, where + ".unit", path);
  if (written == unit) return;
  throw Error(path, LineOf(u),
              where + ".unit is '" + written + "' where " + unit_key + " gives '" + unit +
                  "': the unit line or the scale edited alone? The scales are in the unit they were fitted in; "
                  "fit again, or restore the unit");
}

// The accelerometers' scales, biases, noise densities and angles.
void ReadAccelerometers(const YAML::Node& acc, const std::string& path, ImuCalibration* c) {
  const YAML::Node axes = MapIn(acc, "axes", "accelerometer", path);
  const NumberRange& kScale = InputRange("acc_per_m_s2");  // > 0: the axes are the accelerometers'
  constexpr NumberRange kBias{"bias_m_s2", -1e3, 1e3, false, "m/s^2"};
  constexpr NumberRange kDensity{"noise_density_m_s2_rt_hz", 0, 1e3, false, "m/s^2/sqrt(Hz)"};
  constexpr NumberRange kAngle{"ia_mrad", -1000, 1000, true, "mrad"};  // a sine
  YAML::Node params[3];
  for (int i = 0; i < 3; ++i) {
    const std::string where = std::string("accelerometer.axes.") + kTriadAxisNames[i];
    params[i] = MapIn(MapIn(axes, kTriadAxisNames[i], "accelerometer.axes", path), "parameters", where, path);
    c->accel[i] = ValueIn(params[i], "scale_factor", where + ".parameters", kScale, path);
    RefuseScaleUnitOtherThanSections(params[i]["scale_factor"], where + ".parameters.scale_factor",
                                     std::string(AccelUnitText(c->acc_unit)) + " per m/s^2", "'accelerometer.unit'",
                                     path);
    c->accel[3 + i] = ValueIn(params[i], "bias_m_s2", where + ".parameters", kBias, path) * c->accel[i];
    if (params[i]["noise_density_m_s2_rt_hz"])
      c->acc_noise_density_m_s2_rt_hz[i] =
          ValueIn(params[i], "noise_density_m_s2_rt_hz", where + ".parameters", kDensity, path);
  }
  c->accel[6] = 1e-3 * ValueIn(params[1], "ia_X_mrad", "accelerometer.axes.y.parameters", kAngle, path);
  c->accel[7] = 1e-3 * ValueIn(params[2], "ia_X_mrad", "accelerometer.axes.z.parameters", kAngle, path);
  c->accel[8] = 1e-3 * ValueIn(params[2], "ia_Y_mrad", "accelerometer.axes.z.parameters", kAngle, path);
  if (!(c->accel[7] * c->accel[7] + c->accel[8] * c->accel[8] < 1.0))
    throw Error(path, LineOf(params[2]), "'accelerometer.axes.z': ia_X_mrad and ia_Y_mrad are no axis's (the sum of "
                                         "their squares is not under 1e6 mrad^2)");
}

// Each gyro's scale_factor is derived from its eps_K and the session's
// rate_nominal_per_deg_s, which are what is read: one edited by hand (a
// sign flipped, a value from a datasheet) would be ignored without a word.
void RefuseGyroScaleOtherThanDerived(const YAML::Node& root, const ImuCalibration& c, const std::string& path) {
  const YAML::Node axes = root["axes"];
  for (int i = 0; i < 3 && axes && axes.IsMap(); ++i) {
    const YAML::Node k = axes[kTriadAxisNames[i]] ? axes[kTriadAxisNames[i]]["scale_factor"] : YAML::Node();
    if (!k) continue;
    const std::string where = std::string("'axes.") + kTriadAxisNames[i] + ".scale_factor'";
    RequireMap(k, where, path);
    RefuseScaleUnitOtherThanSections(k, std::string("axes.") + kTriadAxisNames[i] + ".scale_factor",
                                     std::string(GyroUnitText(c.rate_unit)) + " per deg/s", "'imu_session.rate_unit'",
                                     path);
    const double written = ReadNumber(k["value"], where, path);
    const double derived = GyroScaleFactor(c.gyro_per_deg_h * units::kSecondsPerHour, c.gyro[3 * i]);
    if (std::abs(written - derived) <= 1e-9 * std::abs(derived)) continue;
    throw Error(path, LineOf(k["value"]),
                where + " is " + MessageNumber(written) + " where 'imu_session.rate_nominal_per_deg_s' / (1 + eps_K) "
                "gives " + MessageNumber(derived) + ": the scale factor is derived from gyro " + kTriadAxisNames[i] +
                "'s eps_K_ppm, which is what is read; edit eps_K_ppm (a gyro counting the other way is refitted "
                "with its column negated), or remove scale_factor");
  }
}

}  // namespace

ImuCalibration ImuCalibrationFromYaml(const YAML::Node& root, const std::string& path, const TriadSpec& gyros) {
  RequireMap(root["accelerometer"], "'accelerometer'", path);
  RequireMap(root["imu_session"], "'imu_session'", path);
  const YAML::Node acc = root["accelerometer"], session = root["imu_session"];
  ImuCalibration c;
  const std::string au = ReadString(acc["unit"], "'accelerometer.unit'", path);
  const std::optional<AccelUnit> acc_unit = AccelUnitOfSuffix(au);
  if (!acc_unit)
    throw Error(path, LineOf(acc["unit"]), "'accelerometer.unit' is " + QuotedField(au) + ": not m_s2, g or counts");
  c.acc_unit = *acc_unit;
  const std::string ru = ReadString(session["rate_unit"], "'imu_session.rate_unit'", path);
  const std::optional<GyroUnit> rate_unit = GyroUnitOfSuffix(ru);
  if (!rate_unit)
    throw Error(path, LineOf(session["rate_unit"]),
                "'imu_session.rate_unit' is " + QuotedField(ru) + ": not deg_s, rad_s, deg_h or counts");
  c.rate_unit = *rate_unit;
  c.gyro_per_deg_h = ReadNumberIn(session["rate_nominal_per_deg_s"], "'imu_session.rate_nominal_per_deg_s'",
                                  InputRange("rate_per_deg_s"), path) /
                     units::kSecondsPerHour;
  if (const YAML::Node zero = session["rate_zero_counts"]) {
    if (c.rate_unit != GyroUnit::kCounts)
      throw Error(path, LineOf(zero), "'imu_session.rate_zero_counts' is for gyro counts; rate_unit is " + ru);
    if (!zero.IsSequence() || zero.size() != 3)
      throw Error(path, LineOf(zero), "'imu_session.rate_zero_counts' must be [x, y, z] in counts");
    for (int i = 0; i < 3; ++i)
      c.gyro_zero_counts[i] =
          ReadNumberIn(zero[i], "'imu_session.rate_zero_counts'", InputRange("zero_counts"), path);
  }
  ReadAccelerometers(acc, path, &c);
  SetGyrosFromTriad(gyros, &c);
  RefuseGyroScaleOtherThanDerived(root, c, path);
  return c;
}

int64_t CompensateImuCsv(const ImuCalibration& cal, const std::string& data_path, const std::string& out_path) {
  const ImuSamples s = ReadImuSamples(data_path);
  if (s.acc_unit != cal.acc_unit || s.rate_unit != cal.rate_unit)
    throw Error(data_path, 0,
                std::string("the log's units (acc ") + AccelUnitSuffix(s.acc_unit) + ", rate " +
                    GyroUnitSuffix(s.rate_unit) + ") differ from the spec's (acc " + AccelUnitSuffix(cal.acc_unit) +
                    ", rate " + GyroUnitSuffix(cal.rate_unit) + ")");
  std::string out = "time_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2,rate_x_deg_s,rate_y_deg_s,rate_z_deg_s\n";
  char line[256];
  for (size_t k = 0; k < s.size(); ++k) {
    Eigen::Vector3d f, w;
    CompensateImuSample(cal, {s.acc[0][k], s.acc[1][k], s.acc[2][k]}, {s.rate[0][k], s.rate[1][k], s.rate[2][k]},
                        &f, &w);
    w *= units::RadToDeg(1.0);
    std::snprintf(line, sizeof line, "%.6f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", s.t_s[k], f(0), f(1), f(2), w(0), w(1),
                  w(2));
    out += line;
  }
  WriteFileAtomic(out_path, out);
  return static_cast<int64_t>(s.size());
}

}  // namespace gyrocal
