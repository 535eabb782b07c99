// triad.h: a gyro triad (the three gyros x, y, z of an IMU) as three
// single-axis gyros of the one model (calib/model.h).
//
// Gyro i's nominal input axis is the unit's case axis I (X, Y or Z). Its
// single-axis case frame (IRX, IRY, IRA) is a cyclic turn of the unit's
// (X, Y, Z), so that IRX x IRY = IRA holds for each:
//   gyro x: (Y, Z, X)   gyro y: (Z, X, Y)   gyro z: (X, Y, Z)
// A triad plan's station mount names where the unit's X, Y, Z point; gyro
// i's plan is the same plan with its case frame. Gyros see the same motion
// and have their own parameters and noise, so a triad fit is three
// single-axis fits; the spec renames each gyro's keys into unit axes:
//   ia_<J>_mrad = 1e3 a_i . e_J     (J the two other unit axes)
//   g_<J>_deg_h_per_g, gg_<JK>_deg_h_per_g2
// where the single-axis input axis is a_RA = [sin ty, -sin tx cos ty, ...]:
//   ia_<IRX> = 1e3 sin ty,  ia_<IRY> = -1e3 sin tx cos ty.
#pragma once

#include <Eigen/Core>

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "calib/model.h"
#include "calib/plan.h"
#include "calib/spec.h"

namespace gyrocal {

inline constexpr int kTriadAxes = 3;
inline constexpr const char* kTriadAxisNames[kTriadAxes] = {"x", "y", "z"};
inline constexpr const char* kUnitAxisNames[kTriadAxes] = {"X", "Y", "Z"};
int TriadAxisIndex(const std::string& name);  // "x", "y", "z" -> 0..2, else -1

// The unit axes (0 = X, 1 = Y, 2 = Z) that are gyro `axis`'s IRX, IRY, IRA.
std::array<int, 3> GyroCaseAxes(int axis);

// Gyro `axis`'s single-axis plan from a triad plan (whose stations' C_L_RA0
// hold the unit's X, Y, Z and offsets are in unit axes).
Plan GyroPlan(const Plan& triad, int axis);

// A single-axis key in gyro `axis`'s triad spec: theta_x/theta_y become
// ia_<J>_mrad (see ThetaToIa), g and gg terms take unit-axis names; the
// others keep theirs.
std::string TriadKey(int axis, int k);
// The kParams index a triad key of gyro `axis` stands for, or -1. Both ia
// keys map to the misalignment (theta_y for the IRX one, theta_x for IRY).
int SingleParamOfTriadKey(int axis, const std::string& key);

// The file's key of each parameter of one gyro, and back (-1: no
// parameter): one gyro's spec names them as kParams does (triad_axis -1), a
// triad's gyro by its own keys (TriadKey), so that a reader's message and a
// table name the key the file holds.
struct ParamKeys {
  int triad_axis = -1;
  std::string KeyOf(int k) const;
  int IndexOf(const std::string& key) const;
};

// (ia_IRX, ia_IRY) in mrad from (theta_x, theta_y) in mrad, and its Jacobian
// (rows ia, columns theta); and the inverse.
Eigen::Vector2d ThetaToIa_mrad(const Eigen::Vector2d& theta_mrad, Eigen::Matrix2d* jacobian = nullptr);
Eigen::Vector2d IaToTheta_mrad(const Eigen::Vector2d& ia_mrad);

// A gyro's two ia angles (ia_<IRX>, ia_<IRY>) as estimates, from its
// theta_x/theta_y (their flags, values by ThetaToIa_mrad, sigmas through its
// Jacobian and the theta covariance where the spec has it).
std::array<Estimate, 2> IaEstimates(const Spec& gyro);

// Gyro `axis`'s input axis in U from its misalignment (rad): InputAxis_RA
// in the gyro's case frame (the one formula; InputAxis_U is this
// with T = double).
template <typename T>
Eigen::Matrix<T, 3, 1> GyroInputAxis_U(int axis, const T* mis_rad) {
  const Eigen::Matrix<T, 3, 1> a_RA = InputAxis_RA(mis_rad);
  const std::array<int, 3> c = GyroCaseAxes(axis);
  Eigen::Matrix<T, 3, 1> a_U;
  for (int k = 0; k < 3; ++k) a_U(c[k]) = a_RA(k);
  return a_U;
}
Eigen::Vector3d InputAxis_U(int axis, const double* mis_rad);

// A triad's spec: one single-axis spec per gyro, plus what ties them.
struct TriadSpec {
  std::array<Spec, kTriadAxes> axes;
  std::string gyro_model, gyro_serial;
  double T_ref_C = 25.0;
  // Derived, written with a fitted spec: the angles between the input axes
  // (deg, xy, xz, yz), and the linear part of the model, output per input
  // in unit axes (row i: a_i / (1 + 1e-6 eps_K_i)).
  std::array<Estimate, 3> inter_axis_angles_deg{};
  Eigen::Matrix3d scale_misalignment = Eigen::Matrix3d::Identity();
  // Any further top-level section (an IMU's `accelerometer` and
  // `imu_session`), carried through unchanged: key and JSON text, in order.
  std::vector<std::pair<std::string, std::string>> extra;
  // The file's top-level `warnings:` as read, or an IMU fit's (TriadWarnings
  // adds each gyro's).
  std::vector<std::string> warnings;
  // The file it was read from, for messages (empty: made in memory).
  std::string path;
};

// Each gyro's term settings: `base` (the plan's, with its g_sensitivity),
// then each of `fix` ("KEY", "KEY=VALUE") and `free` ("KEY"). A key names
// one gyro ("x.eps_K_ppm", "z.ia_X_mrad", in the triad's names), or each
// gyro that has it ("all.bias_deg_h", or no prefix; a single-axis name such
// as theta_x_mrad too). A held ia angle gives theta_y = asin(ia_<IRX>)
// exactly, and theta_x = -asin(ia_<IRY>) with cos theta_y taken as 1 (its
// part is 1e-6 relative at mrad angles).
// Throws Error naming `where` for a key no gyro has.
std::array<TermSettings, 3> TriadTermSettings(const TermSettings& base, const std::vector<std::string>& fix,
                                              const std::vector<std::string>& free, const std::string& where);

// Every warning of the triad, once each: its own list, then each gyro's
// (SpecWarnings) led by the gyro's name, "gyro x: ...". The triad's spec file's
// `warnings:` is this.
std::vector<std::string> TriadWarnings(const TriadSpec& spec);

// Three gyros of one spec (a nominal for each of a triad's gyros).
TriadSpec SameGyroTriad(const Spec& gyro);

// The inter-axis angles and the matrix from the axes' values; a sigma for an
// angle where both axes give the covariance of their misalignment.
void DeriveTriadTerms(TriadSpec* spec);

}  // namespace gyrocal
