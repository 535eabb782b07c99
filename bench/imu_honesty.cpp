// Honesty of the IMU calibration without a table (docs/imu.md) over many
// simulated hand sessions: per parameter, the rms of (estimate - truth) /
// sigma (1 for an honest sigma) and the mean sigma; how often the g-terms
// the truth lacks are kept. A bias is the session's (IEEE 952: the output's
// average over a specified time): the truth's plus the random drift's mean
// over the still samples; against the constant alone it is shown too.
//
//   gyrocal_imu_honesty SEEDS [FLICKER_B_DEG_H] [--ferraris]   (--ferraris: known_rotations)
//   gyrocal_imu_honesty --write SESSION.csv [SEED]   one session in raw counts, for the demo
//     (data/imu/hand_session.csv: a 16-bit part at 16384 counts/g and 16.4
//     counts/(deg/s), the truth of CountsTruth below, at 48.1 N, 520 m)
//   gyrocal_imu_honesty --write-ferraris SESSION.csv [SEED]   the same unit by the
//     Ferraris method (data/imu/ferraris_session.csv, testplans/imu_ferraris.yaml)
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "calib/error.h"
#include "calib/simulate_imu.h"
#include "estimators/imu_fit.h"
#include "io/imu_io.h"

namespace {

using namespace gyrocal;

ImuTruth Truth(double flicker_B_deg_h) {
  ImuTruth t;
  ImuCalibration& c = t.calibration;
  c.acc_unit = AccelUnit::kMS2, c.rate_unit = GyroUnit::kDegS;
  c.accel = {1.002, 0.997, 1.004, 0.05, -0.08, 0.12, 2e-3, -3e-3, 1.5e-3};
  c.gyro = {3000, 2e-3, -1e-3, -5000, -1.5e-3, 3e-3, 2000, 1e-3, 2.5e-3};
  const double bias[3] = {500, -300, 800};
  for (int i = 0; i < 3; ++i) c.gyro_drift[i][kBias_deg_h] = bias[i];
  c.gyro_drift[0][kG_IRA_deg_h_per_g] = 200;
  c.gyro_per_deg_h = 1.0 / 3600.0;
  t.acc_noise = 0.01, t.gyro_N_deg_rt_h = 0.3, t.gyro_B_deg_h = flicker_B_deg_h;
  return t;
}

// The shipped session's unit: the truth above in raw counts.
ImuTruth CountsTruth() {
  ImuTruth t = Truth(10);
  ImuCalibration& c = t.calibration;
  const double k0 = 16384.0 / 9.80665;  // counts per m/s^2
  c.acc_unit = AccelUnit::kCounts, c.rate_unit = GyroUnit::kCounts;
  for (int i = 0; i < 3; ++i) c.accel[i] *= k0, c.accel[3 + i] *= k0;
  c.gyro_per_deg_h = 16.4 / 3600.0;
  t.acc_noise *= k0;
  return t;
}

ImuPlan PlanOf(const ImuSessionOptions& o) {
  ImuPlan p;
  p.path = "(bench)", p.latitude_deg = o.latitude_deg, p.gravity_m_s2 = o.gravity_m_s2;
  p.gravity_source = "given", p.sample_rate_hz = o.sample_rate_hz;
  if (!o.known_rotations) return p;
  p.procedure = ImuProcedure::kKnownRotations;  // testplans/imu_ferraris.yaml's stations
  const char* holds[6] = {"z_up", "z_down", "x_up", "x_down", "y_up", "y_down"};
  const int axis[6] = {2, 2, 0, 0, 1, 1};
  for (int h = 0; h < 6; ++h) {
    ImuStation st;
    st.id = holds[h], st.up_case = (h % 2 ? -1.0 : 1.0) * Eigen::Vector3d::Unit(axis[h]);
    p.stations.push_back(st);
  }
  const char* turns[3] = {"x_rot", "y_rot", "z_rot"};
  for (int a = 0; a < 3; ++a) {
    ImuStation st;
    st.id = turns[a], st.rotation = true, st.axis_case = Eigen::Vector3d::Unit(a);
    p.stations.push_back(st);
  }
  return p;
}

ImuSessionOptions FerrarisOptions(ImuSessionOptions o) {
  o.known_rotations = true, o.pose_s = 10.0, o.peak_rate_deg_s = 120;
  return o;
}

struct Tally {
  double z2 = 0, sigma = 0;
  int n = 0;
  void Add(double est, double truth, double sigma_) {
    z2 += std::pow((est - truth) / sigma_, 2), sigma += sigma_, ++n;
  }
};

void Row(const char* name, const Tally& t) {
  std::printf("%-22s rms z %.2f   mean sigma %.4g   (%d)\n", name, std::sqrt(t.z2 / t.n), t.sigma / t.n, t.n);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 3 && (std::strcmp(argv[1], "--write") == 0 || std::strcmp(argv[1], "--write-ferraris") == 0)) {
    ImuSessionOptions o;
    if (argv[1][7] == '-') o = FerrarisOptions(o);
    o.seed = argc > 3 ? std::strtoull(argv[3], nullptr, 10) : 1;
    o.latitude_deg = 48.1, o.gravity_m_s2 = NormalGravity_m_s2(48.1, 520.0);
    WriteImuSamples(SimulateImuSession(CountsTruth(), o), argv[2]);
    return 0;
  }
  const int seeds = argc > 1 ? std::atoi(argv[1]) : 100;
  const double B = argc > 2 ? std::atof(argv[2]) : 10.0;
  const bool ferraris = argc > 3 && std::strcmp(argv[3], "--ferraris") == 0;
  const ImuTruth truth = Truth(B);
  Tally acc[kAccelParams], gyro[kGyroParams], bias[3], bias_const[3], g_kept;
  int failed = 0, false_kept = 0, false_tested = 0, warned = 0;
  std::string first_warning;
  for (int seed = 1; seed <= seeds; ++seed) {
    ImuSessionOptions o;
    if (ferraris) o = FerrarisOptions(o);
    o.seed = static_cast<uint64_t>(seed);
    try {
      std::array<double, 3> session_drift{};
      const ImuFit fit = FitImuSession(PlanOf(o), SimulateImuSession(truth, o, &session_drift));
      if (!fit.warnings.empty()) {  // a clean session: each is a false alarm
        ++warned;
        if (first_warning.empty()) first_warning = "seed " + std::to_string(seed) + ": " + fit.warnings.front();
      }
      for (int j = 0; j < kAccelParams; ++j)
        acc[j].Add(fit.calibration.accel[j], truth.calibration.accel[j], std::sqrt(fit.accel.covariance(j, j)));
      for (int j = 0; j < kGyroParams; ++j)
        gyro[j].Add(fit.calibration.gyro[j], truth.calibration.gyro[j], std::sqrt(fit.gyro_covariance(j, j)));
      for (int i = 0; i < 3; ++i) {
        const Estimate& b = fit.gyros.axes[i].Param("bias_deg_h");
        bias[i].Add(b.value, truth.calibration.gyro_drift[i][kBias_deg_h] + session_drift[i], *b.sigma);
        bias_const[i].Add(b.value, truth.calibration.gyro_drift[i][kBias_deg_h], *b.sigma);
        for (const char* k : {"g_IRX_deg_h_per_g", "g_IRY_deg_h_per_g", "g_IRA_deg_h_per_g"}) {
          const Estimate& e = fit.gyros.axes[i].Param(k);
          const double t = truth.calibration.gyro_drift[i][kParams[ParamIndex(k)].index];
          if (t != 0) {
            if (e.sigma) g_kept.Add(e.value, t, *e.sigma);
          } else {
            ++false_tested;
            if (!e.not_significant) ++false_kept;
          }
        }
      }
    } catch (const Error& e) {
      ++failed;
      std::fprintf(stderr, "seed %d: %s\n", seed, e.what());
    }
  }
  if (ferraris) std::printf("the Ferraris method: 6 holds of 10 s, 3 full turns at up to 120 deg/s; ");
  std::printf("%d sessions (36 poses, hand turns to 200 deg/s +/- 30%%, jittered stamps, N 0.3 deg/rt(h), B %g deg/h), "
              "%d refused\n", seeds, B, failed);
  const char* an[kAccelParams] = {"acc k_x", "acc k_y", "acc k_z", "acc b_x", "acc b_y", "acc b_z",
                                  "acc y.ia_X", "acc z.ia_X", "acc z.ia_Y"};
  const char* gn[kGyroParams] = {"gyro x eps_K", "gyro x theta_x", "gyro x theta_y", "gyro y eps_K", "gyro y theta_x",
                                 "gyro y theta_y", "gyro z eps_K", "gyro z theta_x", "gyro z theta_y"};
  for (int j = 0; j < kAccelParams; ++j) Row(an[j], acc[j]);
  for (int j = 0; j < kGyroParams; ++j) Row(gn[j], gyro[j]);
  const char* bn[3] = {"gyro x bias", "gyro y bias", "gyro z bias"};
  for (int i = 0; i < 3; ++i) Row(bn[i], bias[i]);
  const char* bc[3] = {"  (against constant)", "  (against constant)", "  (against constant)"};
  for (int i = 0; i < 3; ++i) Row(bc[i], bias_const[i]);
  Row("gyro x g_IRA (kept)", g_kept);
  std::printf("g-terms the truth lacks: kept %d of %d\n", false_kept, false_tested);
  std::printf("sessions with a warning: %d of %d%s%s\n", warned, seeds - failed, warned ? "; the first: " : "",
              first_warning.c_str());
  return 0;
}
