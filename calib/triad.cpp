#include "calib/triad.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "calib/model.h"
#include "calib/error.h"
#include "calib/units.h"

namespace gyrocal {

int TriadAxisIndex(const std::string& name) {
  for (int i = 0; i < kTriadAxes; ++i)
    if (name == kTriadAxisNames[i]) return i;
  return -1;
}

std::array<int, 3> GyroCaseAxes(int axis) {
  static constexpr std::array<std::array<int, 3>, 3> kCase = {{{1, 2, 0}, {2, 0, 1}, {0, 1, 2}}};
  return kCase[axis];
}

Plan GyroPlan(const Plan& triad, int axis) {
  Plan p = triad;
  p.triad_axis = axis;
  const auto c = GyroCaseAxes(axis);
  for (Station& st : p.stations) {
    const Eigen::Matrix3d U = st.C_L_RA0;
    const Eigen::Vector3d r = st.offset_from_table_axis_RA_m;
    for (int k = 0; k < 3; ++k) {
      st.C_L_RA0.col(k) = U.col(c[k]);
      st.offset_from_table_axis_RA_m(k) = r(c[k]);
    }
  }
  return p;
}

namespace {

// The unit-axis name of case axis `case_index` (0 IRX, 1 IRY, 2 IRA) of gyro `axis`.
std::string UnitName(int axis, int case_index) { return kUnitAxisNames[GyroCaseAxes(axis)[case_index]]; }

// "gg_" + the two unit axes in X, Y, Z order + suffix.
std::string GgKey(int axis, int c1, int c2) {
  int u1 = GyroCaseAxes(axis)[c1], u2 = GyroCaseAxes(axis)[c2];
  if (u1 > u2) std::swap(u1, u2);
  return std::string("gg_") + kUnitAxisNames[u1] + kUnitAxisNames[u2] + "_deg_h_per_g2";
}

}  // namespace

std::string TriadKey(int axis, int k) {
  const std::string key = kParams[k].key;
  if (key == "theta_y_mrad") return "ia_" + UnitName(axis, 0) + "_mrad";
  if (key == "theta_x_mrad") return "ia_" + UnitName(axis, 1) + "_mrad";
  if (k < kFirstGParam) return key;
  if (key.rfind("g_", 0) == 0) {
    const int c = key.compare(2, 3, "IRX") == 0 ? 0 : key.compare(2, 3, "IRY") == 0 ? 1 : 2;
    return "g_" + UnitName(axis, c) + "_deg_h_per_g";
  }
  // gg_IR?_IR?_deg_h_per_g2
  const auto case_of = [](char c) { return c == 'X' ? 0 : c == 'Y' ? 1 : 2; };
  return GgKey(axis, case_of(key[5]), case_of(key[9]));
}

int SingleParamOfTriadKey(int axis, const std::string& key) {
  for (int k = 0; k < static_cast<int>(kParams.size()); ++k)
    if (TriadKey(axis, k) == key) return k;
  return -1;
}

std::string ParamKeys::KeyOf(int k) const { return triad_axis < 0 ? kParams[k].key : TriadKey(triad_axis, k); }
int ParamKeys::IndexOf(const std::string& key) const {
  return triad_axis < 0 ? ParamIndex(key) : SingleParamOfTriadKey(triad_axis, key);
}

Eigen::Vector2d ThetaToIa_mrad(const Eigen::Vector2d& theta_mrad, Eigen::Matrix2d* jacobian) {
  const double tx = 1e-3 * theta_mrad(0), ty = 1e-3 * theta_mrad(1);
  if (jacobian) *jacobian << 0.0, std::cos(ty), -std::cos(tx) * std::cos(ty), std::sin(tx) * std::sin(ty);
  return {1e3 * std::sin(ty), -1e3 * std::sin(tx) * std::cos(ty)};
}

Eigen::Vector2d IaToTheta_mrad(const Eigen::Vector2d& ia_mrad) {
  const double ty = std::asin(1e-3 * ia_mrad(0));
  const double tx = std::asin(-1e-3 * ia_mrad(1) / std::cos(ty));
  return {1e3 * tx, 1e3 * ty};
}

namespace {
std::optional<Eigen::Matrix2d> ThetaCovariance(const Spec& s);
}  // namespace

std::array<Estimate, 2> IaEstimates(const Spec& s) {
  const Estimate& ex = s.Param("theta_x_mrad");
  const Estimate& ey = s.Param("theta_y_mrad");
  Eigen::Matrix2d jac;
  const Eigen::Vector2d ia = ThetaToIa_mrad({ex.value, ey.value}, &jac);
  // Each ia angle rests on its own theta (to first order), so one angle
  // without a sigma leaves the other's its own: a zero in its place is no
  // variance taken for a sigma of 0.
  Eigen::Matrix2d C = Eigen::Matrix2d::Zero();
  if (ex.sigma) C(0, 0) = *ex.sigma * *ex.sigma;
  if (ey.sigma) C(1, 1) = *ey.sigma * *ey.sigma;
  if (ex.sigma && ey.sigma) {
    if (const auto full = ThetaCovariance(s)) C = *full;  // with the correlation, where the fit gave it
  }
  const Eigen::Matrix2d Cia = jac * C * jac.transpose();
  std::array<Estimate, 2> out = {ey, ex};  // ia_<IRX> rests on theta_y, ia_<IRY> on theta_x
  for (int r = 0; r < 2; ++r) {
    out[r].value = ia(r);
    if (out[r].sigma) out[r].sigma = std::sqrt(Cia(r, r));
  }
  return out;
}

Eigen::Vector3d InputAxis_U(int axis, const double* mis_rad) { return GyroInputAxis_U(axis, mis_rad); }

namespace {

// The 2x2 covariance of (theta_x, theta_y), mrad^2, when the spec has it.
std::optional<Eigen::Matrix2d> ThetaCovariance(const Spec& s) {
  if (!s.covariance) return std::nullopt;
  const auto& names = s.covariance->parameters;
  const auto ix = std::find(names.begin(), names.end(), "theta_x_mrad");
  const auto iy = std::find(names.begin(), names.end(), "theta_y_mrad");
  if (ix == names.end() || iy == names.end()) return std::nullopt;
  const int a = static_cast<int>(ix - names.begin()), b = static_cast<int>(iy - names.begin());
  const Eigen::MatrixXd& m = s.covariance->matrix;
  Eigen::Matrix2d c;
  c << m(a, a), m(a, b), m(b, a), m(b, b);
  return c;
}

double AngleBetween_deg(int i, const double* mis_i, int j, const double* mis_j) {
  const double c = std::clamp(InputAxis_U(i, mis_i).dot(InputAxis_U(j, mis_j)), -1.0, 1.0);
  return units::RadToDeg(std::acos(c));
}

}  // namespace

namespace {

// "KEY[=VALUE]" of gyro `axis` in its single-axis form, or "" when the gyro
// has no such key.
std::string SingleSetting(int axis, const std::string& key, const std::optional<std::string>& value) {
  int k = ParamIndex(key);
  if (k < 0) k = SingleParamOfTriadKey(axis, key);
  if (k < 0) return "";
  std::string v;
  if (value) {
    v = "=" + *value;
    char* end = nullptr;
    const double x = std::strtod(value->c_str(), &end);
    const bool number = end && *end == '\0' && std::abs(x) < 1e3;
    char text[40];
    if (number && key.rfind("ia_", 0) == 0) {
      // ia_<IRX> = 1e3 sin theta_y exactly; ia_<IRY> = -1e3 sin theta_x cos theta_y, cos theta_y taken as 1.
      const double theta_mrad = 1e3 * std::asin(1e-3 * x);
      std::snprintf(text, sizeof text, "=%.17g", k == ParamIndex("theta_x_mrad") ? -theta_mrad : theta_mrad);
      v = text;
    }
  }
  return std::string(kParams[k].key) + v;
}

// Applies one --fix or --free text to the gyros it names.
void ApplyTriadSetting(const std::string& text, bool fix, const std::string& where,
                       std::array<TermSettings, 3>* out) {
  const size_t eq = text.find('=');
  std::string key = text.substr(0, eq);
  const std::optional<std::string> value = eq == std::string::npos ? std::nullopt : std::optional(text.substr(eq + 1));
  int only = -1;
  const size_t dot = key.find('.');
  if (dot != std::string::npos) {
    const std::string scope = key.substr(0, dot);
    only = scope == "all" ? -1 : TriadAxisIndex(scope);
    if (scope != "all" && only < 0) throw Error(where + ": '" + text + "': '" + scope + "' is not a gyro (x, y, z, all)");
    key = key.substr(dot + 1);
  }
  bool any = false;
  for (int i = 0; i < kTriadAxes; ++i) {
    if (only >= 0 && i != only) continue;
    const std::string single = SingleSetting(i, key, value);
    if (single.empty()) continue;
    any = true;
    if (fix)
      ApplyFixSetting(single, where, &(*out)[i]);
    else
      ApplyFreeSetting(single, where, &(*out)[i]);
  }
  if (!any) throw Error(where + ": '" + text + "' names a term no gyro of the triad has");
}

}  // namespace

std::array<TermSettings, 3> TriadTermSettings(const TermSettings& base, const std::vector<std::string>& fix,
                                              const std::vector<std::string>& free, const std::string& where) {
  std::array<TermSettings, 3> out = {base, base, base};
  for (const std::string& f : fix) ApplyTriadSetting(f, true, where, &out);
  for (const std::string& f : free) ApplyTriadSetting(f, false, where, &out);
  return out;
}

TriadSpec SameGyroTriad(const Spec& gyro) {
  TriadSpec t;
  t.axes = {gyro, gyro, gyro};
  t.gyro_model = gyro.gyro_model;
  t.gyro_serial = gyro.gyro_serial;
  t.T_ref_C = gyro.T_ref_C;
  DeriveTriadTerms(&t);
  return t;
}

std::vector<std::string> TriadWarnings(const TriadSpec& spec) {
  std::vector<std::string> out = spec.warnings;
  for (int i = 0; i < kTriadAxes; ++i) {
    std::vector<std::string> gyro;
    for (const std::string& w : SpecWarnings(spec.axes[i])) gyro.push_back(std::string("gyro ") + kTriadAxisNames[i] + ": " + w);
    AppendWarnings(gyro, &out);
  }
  return out;
}

namespace {

// (theta_x, theta_y)'s covariance: the fit's, or without it (a plan
// check's prediction) the two sigmas uncorrelated; none without both.
std::optional<Eigen::Matrix2d> ThetaCovarianceOrSigmas(const Spec& s) {
  if (const auto full = ThetaCovariance(s)) return full;
  const Estimate &ex = s.Param("theta_x_mrad"), &ey = s.Param("theta_y_mrad");
  if (!ex.sigma || !ey.sigma) return std::nullopt;
  return Eigen::Matrix2d(Eigen::Vector2d(*ex.sigma * *ex.sigma, *ey.sigma * *ey.sigma).asDiagonal());
}

}  // namespace

void DeriveTriadTerms(TriadSpec* spec) {
  std::array<ModelBlocks, kTriadAxes> blocks;
  for (int i = 0; i < kTriadAxes; ++i) {
    blocks[i] = spec->axes[i].Blocks();
    spec->scale_misalignment.row(i) =
        InputAxis_U(i, blocks[i].mis).transpose() / units::OnePlusPpm(blocks[i].sf[kEpsK0_ppm]);
  }
  static constexpr std::array<std::array<int, 2>, 3> kPairs = {{{0, 1}, {0, 2}, {1, 2}}};
  for (int p = 0; p < 3; ++p) {
    const int i = kPairs[p][0], j = kPairs[p][1];
    Estimate& e = spec->inter_axis_angles_deg[p];
    e = Estimate{};
    e.value = AngleBetween_deg(i, blocks[i].mis, j, blocks[j].mis);
    const auto ci = ThetaCovarianceOrSigmas(spec->axes[i]), cj = ThetaCovarianceOrSigmas(spec->axes[j]);
    if (!ci || !cj) continue;
    // Gradient by central differences over each axis's (theta_x, theta_y);
    // the gyros' errors are independent, so the variances add.
    double var = 0;
    for (int side = 0; side < 2; ++side) {
      const int g = side ? j : i;
      Eigen::Vector2d grad;
      for (int t = 0; t < 2; ++t) {
        ModelBlocks hi = blocks[g], lo = blocks[g];
        constexpr double h_mrad = 1e-3;
        hi.mis[t] += 1e-3 * h_mrad;
        lo.mis[t] -= 1e-3 * h_mrad;
        const double* mi_hi = side ? blocks[i].mis : hi.mis;
        const double* mj_hi = side ? hi.mis : blocks[j].mis;
        const double* mi_lo = side ? blocks[i].mis : lo.mis;
        const double* mj_lo = side ? lo.mis : blocks[j].mis;
        grad(t) = (AngleBetween_deg(i, mi_hi, j, mj_hi) - AngleBetween_deg(i, mi_lo, j, mj_lo)) / (2 * h_mrad);
      }
      var += grad.dot((side ? *cj : *ci) * grad);
    }
    e.sigma = std::sqrt(var);
  }
}

}  // namespace gyrocal
