#include <Eigen/LU>
#include <Eigen/SVD>

#include <array>
#include <cmath>

#include "calib/compensate.h"
#include "calib/error.h"
#include "calib/kinematics.h"
#include "calib/params.h"
#include "io/atomic_file.h"
#include "io/compensate_csv.h"
#include "io/csv.h"
#include "io/number.h"

namespace gyrocal {

namespace {

// The three rate columns of a triad's file, and their unit.
struct TriadColumns {
  std::array<int, kTriadAxes> rate{-1, -1, -1};
  OutputKind kind = OutputKind::kRateDegH;
  int time = -1, temp = -1, station = -1;
  // Accelerometer columns acc_x_g .. acc_z_g (or acc_x_m_s2 ..): the
  // specific force, where the log has them.
  std::array<int, kTriadAxes> acc{-1, -1, -1};
  double acc_per_g = 1.0;
};

TriadColumns FindTriadColumns(const CsvReader& r) {
  TriadColumns c;
  c.time = r.Column("time_s");
  if (c.time < 0) throw Error(r.path(), 0, "no 'time_s' column in the header");
  for (const auto& k : kOutputKinds) {
    if (k.increment) continue;
    if (r.Column(AxisColumn(k.column, "x")) < 0) continue;
    c.kind = k.kind;
    for (int i = 0; i < kTriadAxes; ++i) {
      c.rate[i] = r.Column(AxisColumn(k.column, kTriadAxisNames[i]));
      if (c.rate[i] < 0)
        throw Error(r.path(), 0, "no '" + AxisColumn(k.column, kTriadAxisNames[i]) + "' column beside '" +
                                     AxisColumn(k.column, "x") + "'");
    }
    break;
  }
  if (c.rate[0] < 0)
    throw Error(r.path(), 0, "no triad rate columns: expected rate_x_deg_s, rate_y_deg_s, rate_z_deg_s (or deg_h, rad_s)");
  c.temp = r.Column("temp_C");
  c.station = r.Column("station");
  for (const auto& [suffix, per_g] : {std::pair<const char*, double>{"_g", 1.0}, {"_m_s2", kStandardGravity_m_s2}}) {
    std::array<int, kTriadAxes> a;
    for (int i = 0; i < kTriadAxes; ++i) a[i] = r.Column(std::string("acc_") + kTriadAxisNames[i] + suffix);
    if (a[0] >= 0 && a[1] >= 0 && a[2] >= 0) {
      c.acc = a;
      c.acc_per_g = per_g;
      break;
    }
  }
  return c;
}

// Each gyro's output inverted to its input a_i . w_U (deg/h), at the
// specific force f_U (unit axes, g).
Eigen::Vector3d GyroInputs(const std::array<Compensator, kTriadAxes>& gyro, const TriadColumns& cols,
                           const CsvReader& in, double temp_C, const Eigen::Vector3d& f_U) {
  Eigen::Vector3d input;
  for (int i = 0; i < kTriadAxes; ++i) {
    const auto c = GyroCaseAxes(i);  // the force in gyro i's case axes
    const Eigen::Vector3d f_RA(f_U(c[0]), f_U(c[1]), f_U(c[2]));
    const double w_deg_h = OutputToRate_deg_h(cols.kind, in.Number(cols.rate[i]), 0.0, 1.0);
    input(i) = gyro[i].Rate_deg_h(w_deg_h, temp_C, 0.0, f_RA);
  }
  return input;
}

// The row's fields, the rate columns replaced by w_U in their unit.
void AppendRow(const CsvReader& in, const TriadColumns& cols, const Eigen::Vector3d& w_U_deg_h, std::string* buf) {
  for (int col = 0; col < static_cast<int>(in.header().size()); ++col) {
    if (col) *buf += ',';
    int axis = -1;
    for (int i = 0; i < kTriadAxes; ++i)
      if (cols.rate[i] == col) axis = i;
    if (axis >= 0)
      AppendDouble(buf, RateToOutput(cols.kind, w_U_deg_h(axis), 0.0, 1.0));
    else
      *buf += in.Field(col);
  }
  *buf += '\n';
}

// The gyros' input axes (rows, unit axes), refused where the spec's angles
// give none (an ia angle's sine is ia/1000: |ia| over 1000 mrad has no
// angle) or where two axes are so near parallel that solving for w_U would
// be noise: compensate never writes a NaN or a rate that rests on nothing.
Eigen::Matrix3d InputAxes(const TriadSpec& spec) {
  const std::string& who = spec.path;
  Eigen::Matrix3d A;
  for (int i = 0; i < kTriadAxes; ++i) {
    A.row(i) = InputAxis_U(i, spec.axes[i].Blocks().mis).transpose();
    if (A.row(i).allFinite()) continue;
    std::string keys;
    for (const char* theta : {"theta_x_mrad", "theta_y_mrad"})
      if (!std::isfinite(spec.axes[i].Param(theta).value))
        keys += (keys.empty() ? "" : " and ") + TriadKey(i, ParamIndex(theta));
    throw Error(who, 0,
                std::string(who.empty() ? "the spec's gyro " : "gyro ") + kTriadAxisNames[i] + ": " + (keys.empty() ? "its ia angles" : keys) +
                    (keys.find(" and ") == std::string::npos && !keys.empty() ? " gives" : " give") + " no input axis (an ia angle is 1000 x the sine of the axis' tilt: |ia| must be under "
                    "1000 mrad); nothing written");
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(A);
  const double rcond = svd.singularValues()(2) / svd.singularValues()(0);
  if (!(rcond > 1e-3))
    throw Error(who, 0,
                std::string(who.empty() ? "the spec: " : "") + "the gyros' input axes are (nearly) parallel (the matrix of their axes has a condition number of " +
                    MessageNumber(1.0 / rcond) +
                    "): the rate in unit axes cannot be solved for; check the spec's ia_*_mrad angles; nothing "
                    "written");
  return A;
}

// A row's rates in unit axes, finite, or Error naming the row and gyro.
void CheckFinite(const Eigen::Vector3d& input, const CsvReader& in, const TriadColumns& cols) {
  for (int i = 0; i < kTriadAxes; ++i)
    if (!std::isfinite(input(i)))
      throw Error(in.path(), static_cast<int>(in.line()),
                  std::string("gyro ") + kTriadAxisNames[i] + "'s model gives no finite rate for its output " +
                      std::string(in.Field(cols.rate[i])) +
                      " here: check the spec's parameters for that gyro (eps_K_ppm near -1e6?); nothing written");
}

}  // namespace

CompensateSummary CompensateTriadCsv(const TriadSpec& spec, const std::string& data_path, const std::string& out_path,
                                     const CompensateOptions& options, const std::string& provenance_comment) {
  CsvReader in(data_path);
  const TriadColumns cols = FindTriadColumns(in);
  std::array<Compensator, kTriadAxes> gyro = {Compensator(spec.axes[0]), Compensator(spec.axes[1]),
                                               Compensator(spec.axes[2])};
  const bool g_sensitive = gyro[0].GSensitive() || gyro[1].GSensitive() || gyro[2].GSensitive();
  const bool has_acc = cols.acc[0] >= 0;
  if (g_sensitive && !has_acc && !options.specific_force_g)
    throw Error(data_path, 0,
                "the spec has g-sensitivity terms: the specific force comes from accelerometer columns (acc_x_g .. "
                "acc_z_g) or from the plan's stations: give --plan");
  if (g_sensitive && !has_acc && cols.station < 0)
    throw Error(data_path, 0, "the spec has g-sensitivity terms: a 'station' column must name each row's station");
  const Eigen::Matrix3d A_inv = InputAxes(spec).inverse();
  AtomicOutput out(out_path);
  std::string buf;
  for (const auto& c : in.leading_comments()) buf += c + "\n";
  if (!provenance_comment.empty()) buf += "# " + provenance_comment + "\n";
  for (size_t i = 0; i < in.header().size(); ++i) buf += (i ? "," : "") + in.header()[i];
  buf += "\n";
  CompensateSummary summary;
  summary.had_temperature = cols.temp >= 0;
  std::string station, last_station;
  double station_t0 = 0, prev_t = 0;
  while (in.Next()) {
    const double t = in.Number(cols.time);
    // The single gyro's reader refuses time that does not increase; so here.
    if (summary.rows > 0 && !(t > prev_t))
      throw Error(data_path, static_cast<int>(in.line()),
                  "time_s " + std::string(in.Field(cols.time)) + " is not after the previous row's " +
                      FormatDouble(prev_t));
    prev_t = t;
    station = cols.station >= 0 ? std::string(in.Field(cols.station)) : std::string();
    if (summary.rows == 0 || station != last_station) station_t0 = t;
    last_station = station;
    const double temp_C = cols.temp >= 0 ? in.Number(cols.temp) : spec.T_ref_C;
    Eigen::Vector3d f_U = Eigen::Vector3d::Zero();
    if (has_acc)  // the accelerometers measure it (their frame taken as the unit's)
      for (int i = 0; i < kTriadAxes; ++i) f_U(i) = in.Number(cols.acc[i]) / cols.acc_per_g;
    else if (options.specific_force_g)
      try {
        f_U = options.specific_force_g(station, t - station_t0);
      } catch (const Error& e) {  // a station the plan lacks, named at its line as the single path does
        throw Error(data_path, static_cast<int>(in.line()), e.problem());
      }
    const Eigen::Vector3d input = GyroInputs(gyro, cols, in, temp_C, f_U);
    CheckFinite(input, in, cols);
    const Eigen::Vector3d w_U_deg_h = A_inv * input;
    AppendRow(in, cols, w_U_deg_h, &buf);
    ++summary.rows;
    if (buf.size() > (1 << 20)) {
      out.Write(buf);
      buf.clear();
    }
  }
  if (summary.rows == 0) throw Error(data_path, 0, "no data rows");
  out.Write(buf);
  out.Commit();
  return summary;
}

}  // namespace gyrocal
