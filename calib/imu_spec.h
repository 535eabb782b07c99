// imu_spec.h: an IMU session's calibration as a value (what
// estimators/imu_fit.h makes and io/imu_io.h writes): the poses and
// rotations found, the accelerometers, the gyros (a triad's spec), notes.
#pragma once

#include <Eigen/Core>

#include <array>
#include <string>
#include <utility>
#include <vector>

#include "calib/imu.h"
#include "calib/pose_detection.h"
#include "calib/triad.h"

namespace gyrocal {

struct ImuRotation {
  int from_pose = 0, to_pose = 0;
  double t_begin_s = 0, t_end_s = 0;
  double angle_deg = 0;      // the calibrated rotation's angle
  double misfit_mrad = 0;    // gravity carried against the next pose's
  bool left_out = false;     // a turn the others contradict: not in the fit
  bool saturated = false;    // a gyro clipped in the turn: left out, named in the notes
};

struct AccelTriadFit {
  std::array<double, kAccelParams> p{};  // calib/imu.h's order
  Eigen::Matrix<double, kAccelParams, kAccelParams> covariance =
      Eigen::Matrix<double, kAccelParams, kAccelParams>::Zero();
  double nominal_scale = 1.0;  // data unit per m/s^2
  double rms_m_s2 = 0;         // |f| - g over the poses
  int dof = 0;
};

struct ImuFit {
  double gravity_m_s2 = 0;
  double threshold = 0;  // the multiple chosen
  std::vector<std::pair<double, double>> threshold_rms;  // (multiple, accelerometer rms) tried
  std::vector<StaticPose> poses;
  std::vector<ImuRotation> rotations;
  AccelTriadFit accel;  // calibration.accel's covariance and fit
  // What compensation needs (the gyros' eps_K, theta_x, theta_y, drift).
  ImuCalibration calibration;
  // The covariance of calibration.gyro (ppm, rad), the accelerometers' part
  // carried in.
  Eigen::Matrix<double, kGyroParams, kGyroParams> gyro_covariance =
      Eigen::Matrix<double, kGyroParams, kGyroParams>::Zero();
  double gyro_rms_mrad = 0;
  TriadSpec gyros;
  std::vector<std::string> notes;     // what a reader must know
  std::vector<std::string> warnings;  // also in notes, led by WARNING
};

}  // namespace gyrocal
