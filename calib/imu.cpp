#include "calib/imu.h"

#include "calib/error.h"
#include "calib/kinematics.h"
#include "calib/units.h"

namespace gyrocal {

double NormalGravity_m_s2(double latitude_deg, double height_m) {
  // WGS 84 (NIMA TR8350.2, Table 3.1-3.3).
  constexpr double a = 6378137.0, f = 1.0 / 298.257223563;
  constexpr double ge = 9.7803253359, k = 0.00193185265241, e2 = 0.00669437999013, m = 0.00344978650684;
  const double s2 = std::pow(std::sin(units::DegToRad(latitude_deg)), 2);
  const double g0 = ge * (1.0 + k * s2) / std::sqrt(1.0 - e2 * s2);
  return g0 * (1.0 - 2.0 * (1.0 + f + m - 2.0 * f * s2) * height_m / a + 3.0 * height_m * height_m / (a * a));
}

ModelConditions GyroConditions(int axis, const Eigen::Vector3d& f_U_m_s2) {
  const std::array<int, 3> c = GyroCaseAxes(axis);
  ModelConditions mc;
  mc.SetSpecificForce(Eigen::Vector3d(f_U_m_s2(c[0]), f_U_m_s2(c[1]), f_U_m_s2(c[2])) / kStandardGravity_m_s2);
  return mc;
}

void SetGyrosFromTriad(const TriadSpec& gyros, ImuCalibration* c) {
  for (int i = 0; i < 3; ++i) {
    const Spec& s = gyros.axes[i];
    c->gyro[3 * i] = s.Param("eps_K_ppm").value;
    c->gyro[3 * i + 1] = 1e-3 * s.Param("theta_x_mrad").value;
    c->gyro[3 * i + 2] = 1e-3 * s.Param("theta_y_mrad").value;
    for (int k = 0; k < static_cast<int>(kParams.size()); ++k)
      if (kParams[k].block == Block::kBias) c->gyro_drift[i][kParams[k].index] = s.parameters[k].value;
  }
}

Eigen::Vector3d GyroDrift_deg_h(const ImuCalibration& c, const Eigen::Vector3d& f_U_m_s2) {
  Eigen::Vector3d d;
  for (int i = 0; i < 3; ++i) d(i) = Drift_deg_h(c.gyro_drift[i].data(), GyroConditions(i, f_U_m_s2));
  return d;
}

Eigen::Vector3d GyroOffset_deg_h(const ImuCalibration& c, const Eigen::Vector3d& f_U_m_s2) {
  Eigen::Vector3d d = GyroDrift_deg_h(c, f_U_m_s2);
  for (int i = 0; i < 3; ++i) d(i) /= units::OnePlusPpm(c.gyro[3 * i]);
  return d;
}

void CompensateImuSample(const ImuCalibration& c, const Eigen::Vector3d& acc_raw, const Eigen::Vector3d& rate_raw,
                         Eigen::Vector3d* f_U_m_s2, Eigen::Vector3d* w_U_rad_s) {
  *f_U_m_s2 = AccelForce_m_s2(c.accel.data(), acc_raw);
  const Eigen::Vector3d zero(c.gyro_zero_counts[0], c.gyro_zero_counts[1], c.gyro_zero_counts[2]);
  *w_U_rad_s =
      GyroRate_U_rad_s(c.gyro.data(), (rate_raw - zero) / c.gyro_per_deg_h, GyroOffset_deg_h(c, *f_U_m_s2));
}

namespace {

struct AccelUnitRow {
  AccelUnit unit;
  const char* suffix;
  const char* text;
};
struct GyroUnitRow {
  GyroUnit unit;
  const char* suffix;
  const char* text;
  double deg_h_per_unit, per_deg_h;  // both 0: counts
};
constexpr AccelUnitRow kAccelUnitRows[] = {
    {AccelUnit::kMS2, "m_s2", "m/s^2"}, {AccelUnit::kG, "g", "g"}, {AccelUnit::kCounts, "counts", "counts"}};
constexpr GyroUnitRow kGyroUnitRows[] = {
    {GyroUnit::kDegS, "deg_s", "deg/s", units::DegSToDegH(1.0), 1.0 / units::kSecondsPerHour},
    {GyroUnit::kRadS, "rad_s", "rad/s", units::RadSToDegH(1.0), units::DegHToRadS(1.0)},
    {GyroUnit::kDegH, "deg_h", "deg/h", 1.0, 1.0},
    {GyroUnit::kCounts, "counts", "counts", 0.0, 0.0}};

const AccelUnitRow& RowOf(AccelUnit u) {
  for (const AccelUnitRow& r : kAccelUnitRows)
    if (r.unit == u) return r;
  return kAccelUnitRows[0];
}
const GyroUnitRow& RowOf(GyroUnit u) {
  for (const GyroUnitRow& r : kGyroUnitRows)
    if (r.unit == u) return r;
  return kGyroUnitRows[0];
}

}  // namespace

const char* AccelUnitSuffix(AccelUnit u) { return RowOf(u).suffix; }
const char* GyroUnitSuffix(GyroUnit u) { return RowOf(u).suffix; }
const char* AccelUnitText(AccelUnit u) { return RowOf(u).text; }
const char* GyroUnitText(GyroUnit u) { return RowOf(u).text; }

std::optional<AccelUnit> AccelUnitOfSuffix(const std::string& suffix) {
  for (const AccelUnitRow& r : kAccelUnitRows)
    if (suffix == r.suffix) return r.unit;
  return std::nullopt;
}
std::optional<GyroUnit> GyroUnitOfSuffix(const std::string& suffix) {
  for (const GyroUnitRow& r : kGyroUnitRows)
    if (suffix == r.suffix) return r.unit;
  return std::nullopt;
}

std::optional<double> DegHPerGyroUnit(GyroUnit u) {
  const double f = RowOf(u).deg_h_per_unit;
  return f > 0 ? std::optional<double>(f) : std::nullopt;
}

double NominalAccelScale(AccelUnit unit, const ImuPlan& plan) {
  switch (unit) {
    case AccelUnit::kMS2: return 1.0;
    case AccelUnit::kG: return 1.0 / kStandardGravity_m_s2;
    case AccelUnit::kCounts: return plan.acc_counts_per_m_s2.value_or(0.0);
  }
  return 1.0;
}

std::string AccelParamUnitOfKey(const std::string& key) {
  static const std::pair<const char*, const char*> kSuffixes[] = {
      {"_m_s2_rt_hz", "m/s^2/sqrt(Hz)"}, {"_m_s2", "m/s^2"}, {"_ppm", "ppm"}, {"_mrad", "mrad"}, {"_deg", "deg"}};
  for (const auto& [suffix, unit] : kSuffixes) {
    const std::string s = suffix;
    if (key.size() > s.size() && key.compare(key.size() - s.size(), s.size(), s) == 0) return unit;
  }
  return "";
}

double NominalGyroScalePerDegH(GyroUnit unit, const ImuPlan& plan) {
  if (RowOf(unit).per_deg_h > 0) return RowOf(unit).per_deg_h;
  if (!plan.rate_counts_per_deg_s)
    throw Error(plan.path, 0, "the gyros read counts: give nominal.rate_counts_per_deg_s");
  return *plan.rate_counts_per_deg_s / units::kSecondsPerHour;
}

}  // namespace gyrocal
