// simulate_imu.h: an IMU session by hand (calib/imu.h), written apart from
// the fit: the attitude is a closed-form path, the body rate comes from it
// by central differences of the rotation, and nothing is integrated.
//
// The session starts still, then turns by hand from pose to pose: each turn
// follows an uneven speed profile (a smooth step with a random skew) and a
// wobble about a second axis that is back to zero at the turn's ends, about
// a point a lever arm away from the accelerometers. The sampling instants
// jitter. The outputs are the one model's (calib/model.h for the gyros,
// AccelRaw for the accelerometers) with white and flicker noise, the Earth
// rate and, for counts, rounding to whole counts.
#pragma once

#include <cstdint>

#include "calib/imu.h"

namespace gyrocal {

struct ImuTruth {
  ImuCalibration calibration;  // gyro_drift holds the biases and g-terms (deg/h)
  double acc_noise = 0;        // white, per sample, data unit
  double gyro_N_deg_rt_h = 0, gyro_B_deg_h = 0;
};

struct ImuSessionOptions {
  uint64_t seed = 1;
  double sample_rate_hz = 100.0;
  double jitter_fraction = 0.1;  // the sampling instants' sd, in sample intervals
  double initial_s = 40.0;
  int poses = 36;                // including the initial one
  double pose_s = 4.0;           // each later pose, +/- 30%
  double peak_rate_deg_s = 200;  // a turn's peak rate, +/- 30%
  double lever_m = 0.05;         // the turning point's distance
  double latitude_deg = 48.0;
  double gravity_m_s2 = 9.80807;
  // A face (0..5: +X, -X, +Y, -Y, +Z, -Z up) no pose comes near: a session
  // that misses a direction. -1: none.
  int skip_face = -1;
  // The Ferraris method instead (procedure: known_rotations): holds with
  // each case axis up and down (x_up, x_down, ..., pose_s each, the first
  // initial_s), then a full turn about each case axis held vertical (x_rot,
  // y_rot, z_rot), each the way a seeded coin says; the log gets a station
  // column naming them (empty between).
  bool known_rotations = false;
};

// mean_drift_deg_h, when given, gets each gyro's random drift averaged over
// the still poses' samples: IEEE 952's bias is the output's average over a
// specified time, so a session's bias is the truth's plus this.
ImuSamples SimulateImuSession(const ImuTruth& truth, const ImuSessionOptions& options,
                              std::array<double, 3>* mean_drift_deg_h = nullptr);

}  // namespace gyrocal
