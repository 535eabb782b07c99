#include "estimators/imu_plan_check.h"

#include <cmath>

#include "calib/error.h"
#include "calib/simulate_imu.h"
#include "calib/units.h"
#include "estimators/imu_fit.h"

namespace gyrocal {

namespace {

// The nominal as a truth in the accelerometers' and gyros' own units
// (m/s^2, deg/s): the plan's sigmas do not depend on the data's unit.
ImuTruth NominalTruth(const ImuPlan& plan, const TriadSpec& gyros) {
  ImuTruth t;
  ImuCalibration& c = t.calibration;
  c.acc_unit = AccelUnit::kMS2, c.rate_unit = GyroUnit::kDegS;
  c.accel = {1, 1, 1, 0, 0, 0, 0, 0, 0};
  c.gyro_per_deg_h = 1.0 / units::kSecondsPerHour;
  SetGyrosFromTriad(gyros, &c);
  t.acc_noise = plan.session.acc_noise_m_s2;
  t.gyro_N_deg_rt_h = gyros.axes[0].noise[kN_deg_rt_h].value;
  t.gyro_B_deg_h = gyros.axes[0].noise[kB_deg_h].value;
  return t;
}

void AddSquares(const ImuFit& f, ImuExpectedSigmas* e) {
  for (int i = 0; i < 3; ++i) {
    e->acc_scale_ppm[i] += 1e12 * f.accel.covariance(i, i) / std::pow(f.calibration.accel[i], 2);
    e->acc_bias_m_s2[i] += f.accel.covariance(3 + i, 3 + i) / std::pow(f.calibration.accel[i], 2);
    e->acc_angle_mrad[i] += 1e6 * f.accel.covariance(6 + i, 6 + i);
    e->gyro_eps_K_ppm[i] += f.gyro_covariance(3 * i, 3 * i);
    e->gyro_ia_mrad[i] += 1e6 * 0.5 * (f.gyro_covariance(3 * i + 1, 3 * i + 1) + f.gyro_covariance(3 * i + 2, 3 * i + 2));
    e->gyro_bias_deg_h[i] += std::pow(*f.gyros.axes[i].Param("bias_deg_h").sigma, 2);
    const Estimate& g = f.gyros.axes[i].Param("g_IRA_deg_h_per_g");
    e->gyro_g_deg_h_per_g[i] += std::pow(g.sigma ? *g.sigma : g.tested_sigma, 2);
  }
}

void RootMean(int n, ImuExpectedSigmas* e) {
  for (auto* a : {&e->acc_scale_ppm, &e->acc_bias_m_s2, &e->acc_angle_mrad, &e->gyro_eps_K_ppm, &e->gyro_ia_mrad,
                  &e->gyro_bias_deg_h, &e->gyro_g_deg_h_per_g})
    for (double& v : *a) v = n > 0 ? std::sqrt(v / n) : 0.0;
}

ImuExpectedSigmas Expected(const ImuPlan& plan, const ImuTruth& truth, int poses, int sessions) {
  ImuExpectedSigmas e;
  e.poses = poses;
  ImuPlan p = plan;
  p.gravity_m_s2 = plan.gravity_m_s2;
  int fitted = 0;
  for (int k = 0; k < sessions; ++k) {
    ImuSessionOptions o;
    o.seed = 1000 + k;
    o.sample_rate_hz = plan.sample_rate_hz, o.poses = poses, o.pose_s = plan.session.pose_s;
    o.peak_rate_deg_s = plan.session.rotation_deg_s, o.initial_s = plan.initial_static_s + 5.0;
    o.latitude_deg = plan.latitude_deg, o.gravity_m_s2 = plan.gravity_m_s2;
    try {
      const ImuSamples s = SimulateImuSession(truth, o);
      e.session_s = s.t_s.back() - s.t_s.front();
      p.path = "(plan check)";
      AddSquares(FitImuSession(p, s), &e);
      ++fitted;
    } catch (const Error& err) {
      if (!e.refused++) e.refused_why = err.what();
    }
  }
  RootMean(fitted, &e);
  return e;
}

// The samples of the plan's session, simulated and fitted several times
// over: each pose held pose_s and reached by about half a turn at
// rotation_deg_s, after the initial still interval. A hand session is
// minutes; 1e7 samples (28 h at 100 Hz) is none.
void RefuseSessionBeyondReason(const ImuPlan& plan) {
  constexpr double kMaxSamples = 1e7;
  const double turn_s = 180.0 / plan.session.rotation_deg_s;
  const double samples = plan.sample_rate_hz *
                         (plan.initial_static_s + 5.0 + plan.session.poses * (plan.session.pose_s + turn_s));
  if (!(samples <= kMaxSamples))
    throw Error(plan.path, 0,
                "plan check simulates the session several times over, and this one is " +
                    MessageNumber(samples) + " samples (sample_rate_hz x (initial_static_s + poses x (pose_s + a half "
                    "turn at rotation_deg_s))), beyond a hand session's 1e7: check those keys; nothing written");
}

// The plan's row with every session refused has no sigma to show (they
// were printed as 0).
void RefuseWhenNoneFitted(const ImuPlan& plan, const ImuExpectedSigmas& e, int sessions) {
  if (e.refused >= sessions)
    throw Error(plan.path, 0, "plan check: no simulated session of the plan could be fitted (" + e.refused_why +
                                  "); nothing written");
}

}  // namespace

ImuPlanCheck CheckImuPlan(const ImuPlan& plan, const TriadSpec& gyros, int sessions) {
  ImuPlanCheck check;
  check.acc_noise_m_s2 = plan.session.acc_noise_m_s2;
  ImuPlan p = plan;
  p.rate_counts_per_deg_s.reset(), p.acc_counts_per_m_s2.reset();
  RefuseSessionBeyondReason(plan);
  const ImuTruth truth = NominalTruth(p, gyros);
  check.at_plan = Expected(p, truth, plan.session.poses, sessions);
  RefuseWhenNoneFitted(plan, check.at_plan, sessions);
  for (int poses : {12, 24, 48}) {
    if (poses == plan.session.poses) continue;
    ImuExpectedSigmas row = Expected(p, truth, poses, sessions);
    if (row.refused < sessions) check.by_poses.push_back(std::move(row));  // a row of refusals has no sigmas
  }
  return check;
}

}  // namespace gyrocal
