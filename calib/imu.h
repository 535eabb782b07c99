// imu.h: an IMU (a gyro triad and an accelerometer triad) calibrated
// without a rate table, from static poses and the rotations between them
// (docs/imu.md).
//
// The frame is the accelerometers' (U = X, Y, Z): X along the x
// accelerometer, Y in the plane of the x and y accelerometers (towards y),
// Z = X x Y. Accelerometer i's sensing axis a_i in U, from three angles:
//   a_x = (1, 0, 0)
//   a_y = (ia_yX, sqrt(1 - ia_yX^2), 0)
//   a_z = (ia_zX, ia_zY, sqrt(1 - ia_zX^2 - ia_zY^2))
// (the triad's convention, ia_<J> = a_i . e_J), and its output, in the
// data's unit,
//   raw_i = k_i (a_i . f) + b_i          (f in m/s^2)
// with k_i in the data's unit per m/s^2. Each gyro is the one model
// (calib/model.h) with its case frame of calib/triad.h, in U: its input
// axis from theta_x, theta_y, its eps_K and its drift (bias and g-terms).
// Its data unit is the plan's nominal: raw_deg_h = raw / K0 (K0 in the
// data's unit per deg/h).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/LU>

#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "calib/model.h"
#include "calib/params.h"
#include "calib/triad.h"
#include "calib/units.h"

namespace gyrocal {

// Normal gravity at latitude and ellipsoidal height (m/s^2): Somigliana's
// closed form on the WGS 84 ellipsoid, with the second-order free-air
// correction of NIMA TR8350.2 eq. 4-3:
//   g0 = ge (1 + k sin^2 lat) / sqrt(1 - e^2 sin^2 lat)
//   g  = g0 (1 - 2 (1 + f + m - 2 f sin^2 lat) h / a + 3 h^2 / a^2)
double NormalGravity_m_s2(double latitude_deg, double height_m);

// ---- the accelerometer triad: parameters p[kAccelParams] ----
//   p[0..2] k_x, k_y, k_z (data unit per m/s^2), p[3..5] b_x, b_y, b_z (data
//   unit), p[6..8] ia_yX, ia_zX, ia_zY (rad).
inline constexpr int kAccelParams = 9;
inline constexpr const char* kAccelAngleNames[3] = {"y.ia_X", "z.ia_X", "z.ia_Y"};

// The sensing axes as rows.
template <typename T>
Eigen::Matrix<T, 3, 3> AccelAxes(const T* p) {
  using std::sqrt;
  Eigen::Matrix<T, 3, 3> a = Eigen::Matrix<T, 3, 3>::Zero();
  const T &yx = p[6], &zx = p[7], &zy = p[8];
  a(0, 0) = T(1.0);
  a(1, 0) = yx, a(1, 1) = sqrt(1.0 - yx * yx);
  a(2, 0) = zx, a(2, 1) = zy, a(2, 2) = sqrt(1.0 - zx * zx - zy * zy);
  return a;
}

// raw from the specific force f (m/s^2, in U).
template <typename T>
Eigen::Matrix<T, 3, 1> AccelRaw(const T* p, const Eigen::Matrix<T, 3, 1>& f_m_s2) {
  const Eigen::Matrix<T, 3, 1> along = AccelAxes(p) * f_m_s2;
  return Eigen::Matrix<T, 3, 1>(p[0] * along(0) + p[3], p[1] * along(1) + p[4], p[2] * along(2) + p[5]);
}

// The inverse: f (m/s^2, in U) from raw, by forward substitution (the axes
// matrix is lower triangular).
template <typename T, typename R>
Eigen::Matrix<T, 3, 1> AccelForce_m_s2(const T* p, const Eigen::Matrix<R, 3, 1>& raw) {
  const Eigen::Matrix<T, 3, 3> a = AccelAxes(p);
  const T u0 = (raw(0) - p[3]) / p[0], u1 = (raw(1) - p[4]) / p[1], u2 = (raw(2) - p[5]) / p[2];
  const T fx = u0;
  const T fy = (u1 - a(1, 0) * fx) / a(1, 1);
  const T fz = (u2 - a(2, 0) * fx - a(2, 1) * fy) / a(2, 2);
  return Eigen::Matrix<T, 3, 1>(fx, fy, fz);
}

// ---- the gyro triad ----
// The model conditions of gyro `axis` at specific force f_U (m/s^2).
ModelConditions GyroConditions(int axis, const Eigen::Vector3d& f_U_m_s2);

// The gyros' fitted part: per gyro eps_K0 (ppm), theta_x, theta_y (rad),
// g[kGyroParams] = {eps_x, tx_x, ty_x, eps_y, ...}; and the drift of each
// (deg/h) at a sample, from the static poses.
inline constexpr int kGyroParams = 9;

// The gyros' input axes in U, as rows.
template <typename T>
Eigen::Matrix<T, 3, 3> GyroAxes_U(const T* g) {
  Eigen::Matrix<T, 3, 3> A;
  for (int i = 0; i < 3; ++i) A.row(i) = GyroInputAxis_U(i, g + 3 * i + 1).transpose();
  return A;
}

// Each gyro's input a_i . w (deg/h), the model's inverse at a constant
// eps_K: (1 + 1e-6 eps_i)(raw_i - offset_i), the offset being the drift in
// the output's own terms (the model's drift over 1 + eps_K).
template <typename T>
Eigen::Matrix<T, 3, 1> GyroInputs_deg_h(const T* g, const Eigen::Vector3d& raw_deg_h,
                                        const Eigen::Vector3d& offset_deg_h) {
  Eigen::Matrix<T, 3, 1> y;
  for (int i = 0; i < 3; ++i) y(i) = units::OnePlusPpm(g[3 * i]) * (raw_deg_h(i) - offset_deg_h(i));
  return y;
}

// The rate in U (rad/s) from the three raw outputs (deg/h): the inputs,
// then the 3x3 solve.
template <typename T>
Eigen::Matrix<T, 3, 1> GyroRate_U_rad_s(const T* g, const Eigen::Vector3d& raw_deg_h,
                                        const Eigen::Vector3d& offset_deg_h) {
  return GyroAxes_U(g).inverse() * GyroInputs_deg_h(g, raw_deg_h, offset_deg_h) * units::kRadSPerDegH;
}

// The exact quaternion step of a rate held over dt: q <- q (x) exp(w dt / 2)
// (body rate w in rad/s). A zero rate leaves q as it is.
template <typename T>
Eigen::Quaternion<T> RotateByRate(const Eigen::Quaternion<T>& q, const Eigen::Matrix<T, 3, 1>& w_rad_s, double dt_s) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T angle2 = w_rad_s.squaredNorm() * (dt_s * dt_s);
  T c, s_over;  // cos(angle/2), sin(angle/2)/angle
  if (angle2 < 1e-12) {
    c = 1.0 - angle2 / 8.0;
    s_over = 0.5 - angle2 / 48.0;
  } else {
    const T angle = sqrt(angle2);
    c = cos(0.5 * angle);
    s_over = sin(0.5 * angle) / angle;
  }
  const Eigen::Matrix<T, 3, 1> v = w_rad_s * (dt_s * s_over);
  return q * Eigen::Quaternion<T>(c, v(0), v(1), v(2));
}

// ---- the plan ----
enum class ImuProcedure { kFreeRotation, kKnownRotations };

// What `plan check` assumes of a session it has not seen (the plan's
// `session`): poses, their length, the rotation between them.
struct ImuSessionShape {
  int poses = 36;
  double pose_s = 4.0;
  double rotation_deg_s = 200.0;  // the peak rate of a turn
  double acc_noise_m_s2 = 0.01;   // the accelerometers' white noise, per sample
};

// A station of a known_rotations plan (the Ferraris method): a hold with a
// known case axis up, or a turn about a known case axis by a known angle
// (its sense comes from the data).
struct ImuStation {
  std::string id;
  int line = 0;
  bool rotation = false;
  Eigen::Vector3d up_case = Eigen::Vector3d::UnitZ();    // a hold: up, in case axes
  Eigen::Vector3d axis_case = Eigen::Vector3d::UnitZ();  // a turn: its axis, in case axes
  double angle_deg = 360.0;                              // a turn: its size
};

struct ImuPlan {
  std::string path, name;
  std::vector<ImuStation> stations;  // known_rotations only
  ImuProcedure procedure = ImuProcedure::kFreeRotation;
  double latitude_deg = 0.0, height_m = 0.0;
  double gravity_m_s2 = 0.0;  // from site.gravity_m_s2, else NormalGravity_m_s2
  std::string gravity_source;
  double sample_rate_hz = 0.0;
  double initial_static_s = 30.0;
  double static_min_s = 1.0, static_window_s = 1.0;
  // A starting point for raw counts (nominal), in the data's unit per input unit.
  std::optional<double> acc_counts_per_m_s2, rate_counts_per_deg_s;
  double zero_counts = 0.0;
  Grade grade = Grade::kConsumer;
  GSensitivity g_sensitivity = GSensitivity::kLinear;  // none or linear
  ImuSessionShape session;
};

// The units of an IMU log's columns.
enum class AccelUnit { kMS2, kG, kCounts };
enum class GyroUnit { kDegS, kRadS, kDegH, kCounts };
// Each unit's one table: its suffix in a log's column and a spec's unit
// key, and its text in a unit line. The suffixes in order, and back from a
// suffix (none for one gyrocal does not know).
const char* AccelUnitSuffix(AccelUnit u);  // "m_s2", "g", "counts"
const char* GyroUnitSuffix(GyroUnit u);    // "deg_s", "rad_s", "deg_h", "counts"
const char* AccelUnitText(AccelUnit u);    // "m/s^2", "g", "counts"
const char* GyroUnitText(GyroUnit u);      // "deg/s", "rad/s", "deg/h", "counts"
inline constexpr std::array<AccelUnit, 3> kAccelUnits = {AccelUnit::kMS2, AccelUnit::kG, AccelUnit::kCounts};
inline constexpr std::array<GyroUnit, 4> kGyroUnits = {GyroUnit::kDegS, GyroUnit::kRadS, GyroUnit::kDegH,
                                                       GyroUnit::kCounts};
std::optional<AccelUnit> AccelUnitOfSuffix(const std::string& suffix);
std::optional<GyroUnit> GyroUnitOfSuffix(const std::string& suffix);
// deg/h per unit of a rate (none for counts, whose scale is the unit's own).
std::optional<double> DegHPerGyroUnit(GyroUnit u);
// The unit an accelerometer parameter's key ends with ("bias_m_s2": m/s^2;
// "" for none): for a spec entry that gives no unit of its own.
std::string AccelParamUnitOfKey(const std::string& key);

// An IMU log in memory, each column in the data's own unit.
struct ImuSamples {
  std::string path;
  AccelUnit acc_unit = AccelUnit::kMS2;
  GyroUnit rate_unit = GyroUnit::kDegS;
  std::vector<double> t_s;
  std::array<std::vector<double>, 3> acc, rate;
  std::vector<int64_t> line;  // the file line of each sample (0 in memory)
  // The log's temp_C, when it has one (degC): the fit holds no temperature
  // terms, so it says what the session's temperature was.
  std::vector<double> temp_C;
  // The station column, when the log has one: each sample's index into
  // station_names, or -1 (an empty field).
  std::vector<std::string> station_names;
  std::vector<int> station;
  size_t size() const { return t_s.size(); }
};

// A calibration in memory: what compensation needs, from a fit or a spec.
struct ImuCalibration {
  AccelUnit acc_unit = AccelUnit::kMS2;
  GyroUnit rate_unit = GyroUnit::kDegS;
  std::array<double, kAccelParams> accel{};
  std::array<double, kGyroParams> gyro{};        // eps_K (ppm), theta_x, theta_y (rad) of each
  std::array<std::array<double, kBiasSize>, 3> gyro_drift{};  // each gyro's bias block (deg/h)
  double gyro_per_deg_h = 1.0;                    // data unit per deg/h (the nominal)
  // Gyro counts of an unsigned part read its zero code at rest (mid-scale
  // 2^(n-1)): taken off every sample before the model, so the bias is the
  // gyro's own (0 for signed counts and physical units).
  std::array<double, 3> gyro_zero_counts{};
  // The accelerometers' white noise (m/s^2/sqrt(Hz)) over the initial still
  // interval: for exports (Kalibr's accelerometer_noise_density).
  std::array<double, 3> acc_noise_density_m_s2_rt_hz{};
};

// The gyros' part of a calibration (eps_K, theta, the bias block) from a
// triad's spec.
void SetGyrosFromTriad(const TriadSpec& gyros, ImuCalibration* c);

// The gyros' drift (deg/h) at specific force f_U (m/s^2), and the same in
// each output's own terms (over 1 + eps_K).
Eigen::Vector3d GyroDrift_deg_h(const ImuCalibration& c, const Eigen::Vector3d& f_U_m_s2);
Eigen::Vector3d GyroOffset_deg_h(const ImuCalibration& c, const Eigen::Vector3d& f_U_m_s2);
// One sample compensated: f (m/s^2) and the rate (rad/s), in U.
void CompensateImuSample(const ImuCalibration& c, const Eigen::Vector3d& acc_raw, const Eigen::Vector3d& rate_raw,
                         Eigen::Vector3d* f_U_m_s2, Eigen::Vector3d* w_U_rad_s);

// The data unit per m/s^2 (accelerometers; 0 for counts without the plan's
// nominal, which the fit then finds from the poses) and per deg/h (gyros;
// throws Error when counts lack nominal.rate_counts_per_deg_s).
double NominalAccelScale(AccelUnit unit, const ImuPlan& plan);
double NominalGyroScalePerDegH(GyroUnit unit, const ImuPlan& plan);

}  // namespace gyrocal
