// imu_residuals.h: the Ceres residuals of the table-free IMU fit (the
// poses' gravity, the turns, the known holds), in a header of their own so
// that tests check their Jacobians. Internal: not installed.
#pragma once

#include <ceres/rotation.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "calib/imu.h"
#include "calib/units.h"

namespace gyrocal::imu_detail {

// ---- stage 1: each pose's specific force has gravity's size ----

struct PoseGravityResidual {
  Eigen::Vector3d raw;
  double g;
  template <typename T>
  bool operator()(const T* p, T* r) const {
    r[0] = AccelForce_m_s2(p, raw).norm() - g;
    return true;
  }
};

// ---- stage 3: the gyros' scale and axes from the rotations ----

struct RotationData {
  std::vector<double> dt_s;
  // Each gyro's output and its drift in the output's own terms (the drift
  // over 1 + eps_K), deg/h: eps_K then scales the rate alone.
  std::vector<Eigen::Vector3d> raw_deg_h, drift_deg_h;
  Eigen::Vector3d up_from, up_to;  // gravity's direction at the two poses, U
  bool left_out = false;           // a turn the others contradict (LeaveOutBadTurns), or clipped
  bool clipped = false;            // a gyro saturated in the turn (ClippedTurns): left out
};

// The rotation integrated with the gyros calibrated by g: the last sample's
// frame in the first's.
template <typename T>
Eigen::Quaternion<T> IntegratedRotation(const T* g, const RotationData& d) {
  // GyroRate_U_rad_s, with the axes' inverse taken once per turn.
  const Eigen::Matrix<T, 3, 3> Ainv = GyroAxes_U(g).inverse();
  auto rate = [&](size_t k) {
    return Eigen::Matrix<T, 3, 1>(Ainv * GyroInputs_deg_h(g, d.raw_deg_h[k], d.drift_deg_h[k]) * units::kRadSPerDegH);
  };
  Eigen::Quaternion<T> q = Eigen::Quaternion<T>::Identity();
  Eigen::Matrix<T, 3, 1> w_prev = rate(0);
  for (size_t k = 0; k < d.dt_s.size(); ++k) {
    const Eigen::Matrix<T, 3, 1> w_next = rate(k + 1);
    q = RotateByRate(q, Eigen::Matrix<T, 3, 1>(0.5 * (w_prev + w_next)), d.dt_s[k]);
    w_prev = w_next;
  }
  return q;
}

// `up_from` carried into the last sample's frame.
template <typename T>
Eigen::Matrix<T, 3, 1> CarriedUp(const T* g, const RotationData& d) {
  return IntegratedRotation(g, d).conjugate() * d.up_from.cast<T>();
}

struct RotationResidual {
  const RotationData* d;
  template <typename T>
  bool operator()(const T* g, T* r) const {
    const Eigen::Matrix<T, 3, 1> e = CarriedUp(g, *d) - d->up_to.cast<T>();
    for (int i = 0; i < 3; ++i) r[i] = e(i);
    return true;
  }
};

// ---- the known rotations: each hold's gravity along its known case axis ----

struct KnownHoldResidual {
  Eigen::Vector3d raw, up_case;
  double g, unit;  // unit: the data's per m/s^2, so residuals are in m/s^2
  template <typename T>
  bool operator()(const T* p, const T* r, T* res) const {
    const T up[3] = {T(up_case(0)), T(up_case(1)), T(up_case(2))};
    T f[3];
    ceres::AngleAxisRotatePoint(r, up, f);
    const Eigen::Matrix<T, 3, 1> pred = AccelRaw(p, Eigen::Matrix<T, 3, 1>(g * f[0], g * f[1], g * f[2]));
    for (int i = 0; i < 3; ++i) res[i] = (raw(i) - pred(i)) / unit;
    return true;
  }
};

}  // namespace gyrocal::imu_detail
