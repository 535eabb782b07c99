// imu_plan_check.h: what an IMU session without a table will determine
// (docs/imu.md), before it is recorded: sessions of the plan's shape
// simulated from a nominal (calib/simulate_imu.h) and fitted
// (estimators/imu_fit.h); the sigmas to expect, for the plan's number of
// poses and for a range of them ("how long, and how many poses").
#pragma once

#include <string>
#include <vector>

#include "calib/imu.h"
#include "calib/triad.h"

namespace gyrocal {

struct ImuExpectedSigmas {
  int poses = 0;
  double session_s = 0;
  // rms over the sessions tried of each fitted sigma: accelerometers
  // (scale ppm, bias m/s^2, angles mrad), gyros (eps_K ppm, ia mrad, bias
  // deg/h, g-terms deg/h/g).
  std::array<double, 3> acc_scale_ppm{}, acc_bias_m_s2{}, gyro_eps_K_ppm{}, gyro_bias_deg_h{}, gyro_g_deg_h_per_g{};
  std::array<double, 3> acc_angle_mrad{}, gyro_ia_mrad{};
  int refused = 0;          // sessions the fit refused
  std::string refused_why;  // the first refusal's message
};

struct ImuPlanCheck {
  ImuExpectedSigmas at_plan;
  std::vector<ImuExpectedSigmas> by_poses;  // the same session with fewer or more poses
  double acc_noise_m_s2 = 0;
};

// The gyros' noise (N, B) and errors from `gyros`; the accelerometers'
// white noise per sample from the plan's session.acc_noise_m_s2.
ImuPlanCheck CheckImuPlan(const ImuPlan& plan, const TriadSpec& gyros, int sessions = 2);

}  // namespace gyrocal
