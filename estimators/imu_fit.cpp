#include "estimators/imu_fit.h"

#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <boost/math/distributions/students_t.hpp>
#include <algorithm>
#include <cmath>
#include <optional>
#include <cstdio>
#include <limits>
#include <numeric>

#include "calib/error.h"
#include "calib/frozen.h"
#include "calib/frames.h"
#include "calib/kinematics.h"
#include "calib/plausibility.h"
#include "calib/progress_hook.h"
#include "calib/saturation.h"
#include "calib/units.h"
#include "estimators/allan_analysis.h"
#include "estimators/imu_fit_detail.h"
#include "estimators/imu_residuals.h"
#include "estimators/solver_log.h"
#include "estimators/term_selection.h"

namespace gyrocal {

namespace imu_detail {

constexpr int kMinPoses = 12;     // 9 accelerometer parameters and a few degrees of freedom
constexpr int kMinRotations = 8;  // 2 per rotation against 9 gyro parameters
constexpr double kFacingCos = 0.5;  // every axis, each way, within 60 deg of up in some pose

std::string Fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

// The robust sigma (1.4826 MAD) of successive differences over sqrt 2: the
// white noise of a series with a slow drift.
double DifferenceSigma(const std::vector<double>& x) {
  std::vector<double> d;
  for (size_t k = 1; k < x.size(); ++k) d.push_back(std::abs(x[k] - x[k - 1]));
  if (d.empty()) return 0.0;
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  return 1.4826 * d[d.size() / 2] / std::sqrt(2.0);
}

// ---- stage 1: the accelerometers ----

// The dense Jacobian of a problem's residuals at its current parameters.
Eigen::MatrixXd DenseJacobian(ceres::Problem* problem, Eigen::VectorXd* residuals) {
  ceres::CRSMatrix crs;
  std::vector<double> r;
  problem->Evaluate(ceres::Problem::EvaluateOptions(), nullptr, &r, nullptr, &crs);
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int i = 0; i < crs.num_rows; ++i)
    for (int k = crs.rows[i]; k < crs.rows[i + 1]; ++k) J(i, crs.cols[k]) = crs.values[k];
  *residuals = Eigen::Map<Eigen::VectorXd>(r.data(), static_cast<int>(r.size()));
  return J;
}

// With few poses (the Ferraris method's six holds) the residual scale rests
// on few degrees of freedom: the g-terms' test is Student's t at 1% (two
// sided), and each sigma is scaled by t's 84.13% point, so that the 1-sigma
// interval covers 68.3%.
double TestT2(int dof) {
  return std::pow(boost::math::quantile(boost::math::complement(boost::math::students_t(std::max(1, dof)), 0.005)), 2);
}
double OneSigmaT(int dof) {
  return boost::math::quantile(boost::math::complement(boost::math::students_t(std::max(1, dof)), 0.158655254));
}

// s^2 (J'J)^-1 with s^2 = RSS / dof: the scatter the residuals show, its
// 1-sigma by Student's t (OneSigmaT).
Eigen::MatrixXd ScaledCovariance(const Eigen::MatrixXd& J, const Eigen::VectorXd& r, int dof) {
  const double s2 = r.squaredNorm() / std::max(1, dof) * std::pow(OneSigmaT(dof), 2);
  return s2 * (J.transpose() * J).ldlt().solve(Eigen::MatrixXd::Identity(J.cols(), J.cols()));
}

ceres::Solver::Options SolverOptions() {
  ceres::Solver::Options o;
  o.max_num_iterations = 100;
  o.function_tolerance = 1e-12;
  o.parameter_tolerance = 1e-12;
  o.logging_type = ceres::SILENT;
  return o;
}

// A start for the accelerometers that needs no nominal: the axis-aligned
// ellipsoid through the poses' means, A x^2 + B y^2 + C z^2 + D x + E y +
// F z = 1 by linear least squares, gives each axis's zero and scale (its
// sign from the nominal: positive). Falls back to the nominal where the
// ellipsoid is not one.
std::array<double, kAccelParams> AccelStart(const std::vector<StaticPose>& poses, double g_m_s2, double nominal,
                                            double zero) {
  std::array<double, kAccelParams> p{nominal, nominal, nominal, zero, zero, zero, 0, 0, 0};
  // About the middle of each axis's range, in units of the largest swing:
  // raw counts with a zero near 2^15 would leave the squares, the linear
  // terms and the constant nearly collinear.
  Eigen::Vector3d lo = poses.front().acc_mean, hi = lo;
  for (const StaticPose& pose : poses) lo = lo.cwiseMin(pose.acc_mean), hi = hi.cwiseMax(pose.acc_mean);
  const Eigen::Vector3d mid = 0.5 * (lo + hi);
  const double unit = 0.5 * (hi - lo).maxCoeff();
  if (!(unit > 0)) return p;
  Eigen::MatrixXd M(poses.size(), 6);
  for (size_t r = 0; r < poses.size(); ++r) {
    const Eigen::Vector3d x = (poses[r].acc_mean - mid) / unit;
    M.row(r) << x(0) * x(0), x(1) * x(1), x(2) * x(2), x(0), x(1), x(2);
  }
  const Eigen::VectorXd c = M.colPivHouseholderQr().solve(Eigen::VectorXd::Ones(M.rows()));
  if (!(c(0) > 0 && c(1) > 0 && c(2) > 0)) return p;
  Eigen::Vector3d b;
  double G = 1.0;
  for (int i = 0; i < 3; ++i) b(i) = -c(3 + i) / (2 * c(i)), G += c(i) * b(i) * b(i);
  if (!(G > 0)) return p;
  for (int i = 0; i < 3; ++i) p[i] = unit * std::sqrt(G / c(i)) / g_m_s2, p[3 + i] = mid(i) + b(i) * unit;
  return p;
}

AccelTriadFit FitAccelerometers(const std::vector<StaticPose>& poses, double g_m_s2, double nominal_scale,
                                double zero) {
  AccelTriadFit fit;
  fit.nominal_scale = nominal_scale;
  std::array<double, kAccelParams> p = AccelStart(poses, g_m_s2, nominal_scale, zero);
  if (!(p[0] > 0 && p[1] > 0 && p[2] > 0)) {  // counts without a nominal, and no ellipsoid
    fit.rms_m_s2 = std::numeric_limits<double>::infinity();
    return fit;
  }
  ceres::Problem problem;
  for (const StaticPose& pose : poses)
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PoseGravityResidual, 1, kAccelParams>(
                                 new PoseGravityResidual{pose.acc_mean, g_m_s2}),
                             nullptr, p.data());
  ceres::Solver::Summary summary;
  ceres::Solve(SolverOptions(), &problem, &summary);
  Eigen::VectorXd r;
  const Eigen::MatrixXd J = DenseJacobian(&problem, &r);
  fit.dof = static_cast<int>(poses.size()) - kAccelParams;
  fit.covariance = ScaledCovariance(J, r, fit.dof);
  fit.rms_m_s2 = std::sqrt(r.squaredNorm() / static_cast<double>(poses.size()));
  fit.p = p;
  return fit;
}

struct PoseChoice {
  std::vector<StaticPose> poses;
  AccelTriadFit accel;
  double threshold = 0;
  std::vector<std::pair<double, double>> tried;
};

// The threshold whose poses the accelerometers fit best (Tedaldi et al.).
PoseChoice ChoosePoses(const ImuPlan& plan, const ImuSamples& s, const ImuFitOptions& options, double g_m_s2) {
  const StillnessScores scores = ComputeStillness(s, plan.static_window_s, plan.initial_static_s);
  const double k0 = NominalAccelScale(s.acc_unit, plan);
  const double zero = s.acc_unit == AccelUnit::kCounts ? plan.zero_counts : 0.0;
  PoseChoice best;
  size_t most = 0;
  for (double th : options.thresholds) {
    std::vector<StaticPose> poses = FindStaticPoses(s, scores, th, plan.static_min_s);
    most = std::max(most, poses.size());
    if (static_cast<int>(poses.size()) < kMinPoses) continue;
    AccelTriadFit fit = FitAccelerometers(poses, g_m_s2, k0, zero);
    best.tried.push_back({th, fit.rms_m_s2});
    if (best.poses.empty() || fit.rms_m_s2 < best.accel.rms_m_s2) {
      best.poses = std::move(poses);
      best.accel = fit;
      best.threshold = th;
    }
  }
  if (best.poses.empty())
    throw Error(s.path, 0,
                "found at most " + std::to_string(most) + " static poses of at least " +
                    Fmt("%g", plan.static_min_s) + " s (the plan's static.min_s); the fit needs " +
                    std::to_string(kMinPoses) + ": hold the IMU still in more poses, or longer in each");
  return best;
}

Eigen::Vector3d Up_U(const AccelTriadFit& a, const StaticPose& p) {
  return AccelForce_m_s2(a.p.data(), p.acc_mean).normalized();
}

// Every axis must face up, and down, in some pose: else its scale and bias
// are not told apart.
void CheckDirections(const std::string& path, const std::vector<StaticPose>& poses, const AccelTriadFit& a) {
  for (int j = 0; j < 3; ++j)
    for (double sign : {1.0, -1.0}) {
      double best = -1.0;
      for (const StaticPose& p : poses) best = std::max(best, sign * Up_U(a, p)(j));
      if (best >= kFacingCos) continue;
      const std::string dir = std::string(sign > 0 ? "+" : "-") + kUnitAxisNames[j];
      throw Error(path, 0,
                  "no pose with " + dir + " up (the nearest is " +
                      Fmt("%.0f", units::RadToDeg(std::acos(std::clamp(best, -1.0, 1.0)))) +
                      " deg away); the poses must face every axis up and down within 60 deg");
    }
}

void CheckInitialInterval(const ImuPlan& plan, const ImuSamples& s, const std::vector<StaticPose>& poses) {
  const StaticPose& first = poses.front();
  // A start still within one detector window (its half at each end of the
  // first pose), at any sample rate.
  const double window_samples = plan.static_window_s * plan.sample_rate_hz;
  if (static_cast<double>(first.begin) <= window_samples && first.duration_s() >= 0.8 * plan.initial_static_s) return;
  throw Error(s.path, 0,
              "the session does not start still: the first pose is at " + Fmt("%.1f", first.t_begin_s - s.t_s[0]) +
                  " s for " + Fmt("%.1f", first.duration_s()) + " s, the plan's initial_static_s asks " +
                  Fmt("%g", plan.initial_static_s) + " s from the start");
}

// Gyro columns of whole numbers only, in a unit that is not counts, are raw
// counts under a header of units: a count reads 57 deg/s as rad/s, and its
// noise then looks like a turn. A clause for the still-start message, or "".
std::string WholeCountsClause(const ImuPlan& plan, const ImuSamples& s) {
  if (s.rate_unit == GyroUnit::kCounts) return "";
  const size_t n = std::min(s.size(), static_cast<size_t>(std::max(2.0, plan.static_window_s * plan.sample_rate_hz)));
  bool any_nonzero = false;
  for (int j = 0; j < 3; ++j)
    for (size_t i = 0; i < n; ++i) {
      if (s.rate[j][i] != std::round(s.rate[j][i])) return "";
      any_nonzero = any_nonzero || s.rate[j][i] != 0;
    }
  return any_nonzero ? "; the gyros' columns hold whole numbers only, as raw counts do: counts under a _" +
                           std::string(GyroUnitSuffix(s.rate_unit)) + " header? (name them rate_x_counts, ... and "
                           "give the plan's nominal.rate_counts_per_deg_s)"
                     : "";
}

// A gyro's sample-to-sample scatter (robust sigma of successive
// differences over sqrt 2) beyond any gyro's: a consumer MEMS part at 1 kHz
// scatters by a few deg/s a sample.
constexpr double kBeyondAnyGyroScatter_deg_s = 20.0;

// Gyros that scatter beyond any gyro's while the accelerometers stay still
// for the whole initial interval: the gyro columns' unit is not their
// header's (deg/h under deg_s reads a MEMS gyro's noise at rest as 200
// deg/s a sample). It was refused as an initial_static_s longer than the
// still start, with the hint to shorten it to 2 s. A turn about the vertical
// (the accelerometers still, the gyros not) is smooth from sample to sample,
// and keeps the message below.
void RefuseGyrosThatScatterWhileStill(const ImuPlan& plan, const ImuSamples& s, double acc_limit,
                                      double rate_per_deg_s) {
  if (!std::isfinite(acc_limit)) return;
  const StillStart acc = FindStillStart(s, plan.static_window_s, acc_limit, std::numeric_limits<double>::infinity());
  if (acc.still_s < plan.initial_static_s) return;
  size_t n = 0;
  while (n < s.size() && s.t_s[n] - s.t_s[0] < acc.still_s) ++n;
  if (n < 10) return;
  for (int i = 0; i < 3; ++i) {
    const double scatter_deg_s =
        DifferenceSigma(std::vector<double>(s.rate[i].begin(), s.rate[i].begin() + n)) / rate_per_deg_s;
    if (!(scatter_deg_s > kBeyondAnyGyroScatter_deg_s)) continue;
    throw Error(s.path, 0,
                "the accelerometers are still for the log's first " + Fmt("%.1f s", acc.still_s) + ", but gyro " +
                    kTriadAxisNames[i] + "'s samples scatter by " + Fmt("%.3g deg/s", scatter_deg_s) +
                    " from one to the next, beyond any gyro's noise: the gyro columns are not in the unit their "
                    "header says (deg/h written as deg_s?), or the plan's nominal.rate_counts_per_deg_s is wrong; "
                    "nothing written");
  }
}

// A low-pass filter in the gyros' output (a moving average of L samples)
// smears each turn over the L samples after it. Its length from the still
// start's autocorrelation rho (about 2 s means, so that a slow drift is not
// taken for smoothing): a moving average of L has rho(k) = (L - k) / L, so
// rho(k) / rho(1) falls to a half at k = (L + 1) / 2, read between the two
// lags about it (L = 2 k - 1: 2 for 2, 20 for 20); white noise has rho(1)
// near 0 (+/- 1/sqrt(n)). An output rounded after its filter reads shorter
// (14 for 20, 22 for 50: the rounding of a slow signal is not white). 1 for
// a gyro without rho(1) of kSmoothedCorrelation.
constexpr double kSmoothedCorrelation = 0.3;
std::array<double, 3> GyroSmoothingSamples(const ImuPlan& plan, const ImuSamples& s) {
  size_t n = 0;
  while (n < s.size() && s.t_s[n] - s.t_s[0] < plan.initial_static_s) ++n;
  const size_t block = std::max<size_t>(20, static_cast<size_t>(2.0 / std::max(MedianInterval_s(s.t_s), 1e-9)));
  const size_t lags = block / 2;
  std::array<double, 3> L = {1, 1, 1};
  for (int i = 0; i < 3 && n >= 2 * block; ++i) {
    std::vector<double> c(lags + 1, 0.0);
    for (size_t b = 0; b + block <= n; b += block) {
      double mean = 0;
      for (size_t k = b; k < b + block; ++k) mean += s.rate[i][k] / static_cast<double>(block);
      for (size_t lag = 0; lag <= lags; ++lag)
        for (size_t k = b; k + lag < b + block; ++k) c[lag] += (s.rate[i][k] - mean) * (s.rate[i][k + lag] - mean);
    }
    if (!(c[0] > 0) || !(c[1] >= kSmoothedCorrelation * c[0])) continue;
    size_t k = 2;
    while (k < lags && c[k] > 0.5 * c[1]) ++k;
    const double half = static_cast<double>(k - 1) + (c[k - 1] - 0.5 * c[1]) / std::max(c[k - 1] - c[k], 1e-300);
    L[i] = std::max(1.0, 2 * half - 1);
  }
  return L;
}

// A gyro smoothed over this many samples or more is named.
constexpr double kSmoothedSamples = 3.0;

// The warning a filter in the gyros' output gets, or "". A filter smooths
// the rate vector, and a turn that is not about one axis integrates to
// another rotation through it (the hand session through a 20-sample
// average: 4.5 mrad rms against 0.31, eps_K 560 ppm off, its sigma grown by
// the misfit to 600); the poses' means keep their rates (the detector's
// window keeps them off the turns), but an output rounded after the filter
// has lost the noise that dithered its rounding, and its still means are
// off by up to half a count: that output's own bias, which the fit gives.
std::string GyroFilterWarning(const ImuPlan& plan, const ImuSamples& s, double rotations_rms_mrad) {
  const std::array<double, 3> L = GyroSmoothingSamples(plan, s);
  std::string which;
  for (int i = 0; i < 3; ++i)
    if (L[i] >= kSmoothedSamples)
      which += (which.empty() ? "" : ", ") + std::string(kTriadAxisNames[i]) + " over about " + Fmt("%.0f", L[i]);
  if (which.empty()) return "";
  return "the gyros' samples are smoothed (" + which +
         " samples: a filter in their output, or noise correlated as long; at rest, half their correlation from "
         "one sample to the next is kept that far, white noise has none): a hand's turn, not about one axis, "
         "integrates to another rotation through a filter, and the rotations carry gravity to the next pose to " +
         Fmt("%.2f", rotations_rms_mrad) + " mrad rms; eps_K and the input axes rest on them (their sigmas grown by "
         "that misfit), and an output rounded after its filter has lost the noise that dithered its rounding (its "
         "biases are that output's, up to half a count off the sensor's); log the gyros before their filter (or with "
         "its shortest setting) for a calibration";
}

// The initial interval is the detector's unit and the gyros' noise: it must
// be still throughout. One that runs into the first turn takes the turn's
// variance into the unit, and every pose's threshold with it.
constexpr double kStillAccLimit_g = 0.05;      // about 3 deg of tilt
constexpr double kStillRateLimit_deg_s = 3.0;  // a turn about the vertical; far above a bias's drift
void CheckStillStart(const ImuPlan& plan, const ImuSamples& s) {
  const double rate_per_deg_s = NominalGyroScalePerDegH(s.rate_unit, plan) * units::kSecondsPerHour;
  const double acc_per_g = NominalAccelScale(s.acc_unit, plan) * plan.gravity_m_s2;
  // Counts without an accelerometer nominal: the gyros alone (a tilt turns them too).
  const double acc_limit = acc_per_g > 0 ? kStillAccLimit_g * acc_per_g : std::numeric_limits<double>::infinity();
  const StillStart st = FindStillStart(s, plan.static_window_s, acc_limit, kStillRateLimit_deg_s * rate_per_deg_s);
  if (!(st.still_s < plan.initial_static_s)) return;
  const std::string counts = st.gyro ? WholeCountsClause(plan, s) : "";
  if (st.gyro && counts.empty()) RefuseGyrosThatScatterWhileStill(plan, s, acc_limit, rate_per_deg_s);
  const std::string what =
      !st.departs ? "the log ends"
      : st.gyro   ? std::string("gyro ") + kTriadAxisNames[st.axis] + "'s mean over a window departs by " +
                      Fmt("%.3g deg/s", st.departure / rate_per_deg_s) + counts
                  : std::string("accelerometer ") + kTriadAxisNames[st.axis] + "'s mean over a window departs by " +
                      Fmt("%.3g g", st.departure / acc_per_g);
  throw Error(counts.empty() ? plan.path : s.path, 0,  // the log's header, when its unit is the likely slip
              "the plan's initial_static_s (" + Fmt("%g s", plan.initial_static_s) +
                  ") is longer than the log's still start: the log is still for the first " +
                  Fmt("%.1f s", st.still_s) + " (then " + what + "); the session does not start still for that " +
                  "long: set initial_static_s to at most " + Fmt("%.0f s", std::floor(st.still_s)) +
                  ", or start the log with a longer still interval; nothing written");
}

// How far the log's rate may lie off the plan's before a warning: a MEMS
// part's internal oscillator lets its output rate stray a few percent from
// the nominal, and a plan that says 100 Hz for such a part is not wrong.
constexpr double kSampleRateTolerance = 0.05;

// The time stamps against the plan's rate: time_s in ms or us would make
// every turn 1000 times too long, and still fit (refused). A rate a few
// percent off is a warning: every turn's angle is integrated over time_s,
// so a clock that runs fast or slow (time_s a sample count at the nominal
// period) scales each eps_K by its error, and still fits (10% off gave
// eps_K = -88 000 ppm, silently).
std::string CheckTimeStamps(const ImuPlan& plan, const ImuSamples& s) {
  const double dt = MedianInterval_s(s.t_s), ratio = dt * plan.sample_rate_hz;
  const std::string steps = "time_s steps by a median of " + Fmt("%g s", dt) + " (" + Fmt("%.4g Hz", 1.0 / dt) +
                            "), the plan's sample_rate_hz is " + Fmt("%g", plan.sample_rate_hz);
  if (!(ratio > 0.75 && ratio < 1.33))
    throw Error(s.path, 0, steps + ": is time_s in another unit (ms, us), or the plan's rate wrong?");
  if (std::abs(ratio - 1.0) <= kSampleRateTolerance) return "";
  return steps + " (" + Fmt("%+.1f%%", 100.0 * (1.0 / ratio - 1.0)) +
         "): every turn is integrated over time_s, so a clock that much off (time_s counted at the nominal "
         "period) is in every eps_K; if time_s is right, set the plan's sample_rate_hz to the log's rate";
}

// What a unit written as another looks like: the ratio a scale shows.
std::string UnitHint(double ratio, bool gyro) {
  struct Hint {
    double ratio;
    const char* text;
  };
  static const Hint kGyro[] = {{1 / 57.29578, "rad/s written as deg_s?"}, {57.29578, "deg/s written as rad_s?"},
                               {3600, "deg/h written as deg_s?"}, {1 / 3600.0, "deg/s written as deg_h?"}};
  static const Hint kAcc[] = {{1 / kStandardGravity_m_s2, "g written as m_s2?"}, {kStandardGravity_m_s2, "m/s^2 written as g?"}};
  for (const Hint& h : gyro ? std::vector<Hint>(std::begin(kGyro), std::end(kGyro))
                            : std::vector<Hint>(std::begin(kAcc), std::end(kAcc)))
    if (std::abs(std::log(ratio / h.ratio)) < 0.2) return std::string(" (") + h.text + ")";
  if (!gyro && ratio > 100)
    return " (raw counts written as g or m_s2? name the columns acc_x_counts, ... and give the plan's "
           "nominal.acc_counts_per_m_s2)";
  return " (check the column's unit, or the plan's nominal)";
}

// The accelerometers' scale against the unit's or the plan's nominal.
void CheckAccelScale(const std::string& path, const AccelTriadFit& a) {
  if (!(a.nominal_scale > 0)) return;
  for (int i = 0; i < 3; ++i) {
    const double ratio = a.p[i] / a.nominal_scale;
    if (ratio > 0.8 && ratio < 1.25) continue;
    throw Error(path, 0, std::string("accelerometer ") + kTriadAxisNames[i] + " reads " + Fmt("%.4g", ratio) +
                             " times its nominal" + UnitHint(ratio, false) + "; nothing written");
  }
}

// The accelerometers' unit (the columns' suffix, or the plan's counts per
// m/s^2) against what a still IMU reads at the log's start: gravity, 1 g.
// Raw counts under a _g or _m_s2 header read 16 000 g, which the still-start
// check then blamed on initial_static_s. A hand session's start, moving or
// not, averages near 1 g over a second.
void CheckAccelReadsGravityAtTheStart(const ImuPlan& plan, const ImuSamples& s) {
  const double acc_per_g = NominalAccelScale(s.acc_unit, plan) * plan.gravity_m_s2;
  const size_t n = std::min(s.size(), static_cast<size_t>(std::max(1.0, plan.static_window_s * plan.sample_rate_hz)));
  if (!(acc_per_g > 0) || n == 0) return;
  Eigen::Vector3d acc = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < n; ++i)
    for (int j = 0; j < 3; ++j) acc(j) += s.acc[j][i] / static_cast<double>(n);
  const double g = acc.norm() / acc_per_g;
  if (g > 0.3 && g < 3) return;
  const std::string as_read =
      s.acc_unit == AccelUnit::kG ? "" : " (" + Fmt("%.4g ", acc.norm()) + AccelUnitText(s.acc_unit) + ")";
  throw Error(s.path, static_cast<int>(s.line.empty() ? 0 : s.line.front()),
              "the accelerometers read " + Fmt("%.4g g", g) + " over the log's first " +
                  Fmt("%g s", plan.static_window_s) + as_read + ", where a still IMU reads gravity, 1 g" +
                  UnitHint(g, false) + "; nothing written");
}

// Before the gyro fit: each turn's angle at the gyros' nominal scale (the
// rate less the pose before's mean) against the angle gravity turned by,
// which it must exceed and rarely doubles. A median ratio far from that is
// a unit written as another: it would not be found by the fit.
void CheckGyroScale(const std::string& path, const ImuSamples& s, const std::vector<StaticPose>& poses,
                    const std::vector<Eigen::Vector3d>& up, double per_deg_h) {
  std::vector<double> ratios;
  for (size_t p = 0; p + 1 < poses.size(); ++p) {
    const double turned = std::acos(std::clamp(up[p].dot(up[p + 1]), -1.0, 1.0));
    if (turned < units::DegToRad(20.0)) continue;
    // The angle turned along the way, not the net rotation's: a net
    // angle wraps at 180 deg, so rates 57 times too large (deg/s written as
    // rad_s) came out as any angle, passed, and were then named a gyro
    // wired the other way.
    double path_rad = 0;
    for (int64_t k = poses[p].end - 1; k < poses[p + 1].begin; ++k) {
      Eigen::Vector3d w;
      for (int i = 0; i < 3; ++i)
        w(i) = units::DegHToRadS((0.5 * (s.rate[i][k] + s.rate[i][k + 1]) - poses[p].rate_mean(i)) / per_deg_h);
      path_rad += w.norm() * (s.t_s[k + 1] - s.t_s[k]);
    }
    ratios.push_back(path_rad / turned);
  }
  if (ratios.size() < 3) return;
  std::nth_element(ratios.begin(), ratios.begin() + ratios.size() / 2, ratios.end());
  const double median = ratios[ratios.size() / 2];
  if (median > 0.7 && median < 3.0) return;
  // A hand turn's path exceeds its net angle (1.23 times over the shipped
  // session's turns): the unit's factor is the median over that.
  constexpr double kHandPathExcess = 1.23;
  throw Error(path, 0, "the gyros turn " + Fmt("%.4g", median) +
                           " times the angle gravity turns by between poses, at their nominal scale" +
                           UnitHint(median / kHandPathExcess, true) + "; nothing written");
}

}  // namespace

namespace imu_detail {

// ---- stage 2: each gyro's drift from the poses ----


// Least squares of y = X beta over the columns `keep`; the estimates and
// their scaled covariance.
void SolveColumns(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const std::vector<int>& keep,
                  Eigen::VectorXd* beta, Eigen::MatrixXd* cov, double* rss) {
  Eigen::MatrixXd Xk(X.rows(), keep.size());
  for (size_t c = 0; c < keep.size(); ++c) Xk.col(c) = X.col(keep[c]);
  const Eigen::MatrixXd inv = (Xk.transpose() * Xk).ldlt().solve(Eigen::MatrixXd::Identity(Xk.cols(), Xk.cols()));
  *beta = inv * Xk.transpose() * y;
  *rss = (y - Xk * *beta).squaredNorm();
  *cov = inv * (*rss / std::max<double>(1.0, static_cast<double>(X.rows() - Xk.cols())));
}

DriftFit FitGyroDrift(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, bool with_g, bool select) {
  std::vector<int> keep = {0};
  if (with_g) keep = {0, 1, 2, 3};
  Eigen::VectorXd beta;
  Eigen::MatrixXd cov;
  double rss = 0;
  DriftFit out;
  SolveColumns(X, y, keep, &beta, &cov, &rss);
  // Backward elimination: the least significant g-term goes while it fails
  // the test; what it was goes into the dropped term's record.
  while (select && keep.size() > 1) {
    int worst = -1;
    double worst_t2 = TestT2(static_cast<int>(X.rows() - keep.size()));
    for (size_t c = 1; c < keep.size(); ++c) {
      const double t2 = beta(c) * beta(c) / cov(c, c);
      if (t2 < worst_t2) worst_t2 = t2, worst = static_cast<int>(c);
    }
    if (worst < 0) break;
    Estimate& e = out.terms[keep[worst]];
    e.not_significant = true;
    e.tested_value = beta(worst);
    e.tested_sigma = std::sqrt(cov(worst, worst));
    e.bound_95 = std::abs(e.tested_value) + 1.96 * e.tested_sigma;
    keep.erase(keep.begin() + worst);
    SolveColumns(X, y, keep, &beta, &cov, &rss);
  }
  const int dof = static_cast<int>(X.rows() - keep.size());
  for (size_t c = 0; c < keep.size(); ++c) {
    out.terms[keep[c]].value = beta(c);
    out.terms[keep[c]].sigma = std::sqrt(cov(c, c)) * OneSigmaT(dof);
  }
  out.scatter_deg_h = std::sqrt(rss / std::max(1, dof));
  out.rms_deg_h = std::sqrt(rss / static_cast<double>(X.rows()));
  return out;
}


// ---- saturation ----

// A unit suffix as a note gives it: deg_s -> deg/s.
std::string UnitText(std::string suffix) {
  std::replace(suffix.begin(), suffix.end(), '_', '/');
  return suffix;
}

std::vector<SaturationRun> ImuSaturation(const ImuSamples& s, const std::vector<std::string>& labels) {
  std::vector<SaturationRun> out;
  for (int i = 0; i < 3; ++i)
    for (bool gyro : {true, false}) {
      const std::string suffix = gyro ? GyroUnitSuffix(s.rate_unit) : AccelUnitSuffix(s.acc_unit);
      const SaturationColumn column{std::string(gyro ? "rate_" : "acc_") + kTriadAxisNames[i] + "_" + suffix,
                                    UnitText(suffix), 1.0};
      for (SaturationRun& r : FindSaturation(column, s.t_s, gyro ? s.rate[i] : s.acc[i], labels))
        out.push_back(std::move(r));
    }
  return out;
}

// "rate_x_counts saturated at 2050 counts in rotation 3 from ...": the
// label's first word is its kind.
std::string ClipNote(SaturationRun r) {
  const size_t space = r.label.find(' ');
  if (space == std::string::npos) return SaturationNote(r, "station");
  const std::string what = r.label.substr(0, space);
  r.label = r.label.substr(space + 1);
  return SaturationNote(r, what);
}

// The session's clipped columns (calib/saturation.h, the one check of every
// path), each sample labelled by the pose or the rotation it lies in. A
// clipped pose's means are wrong: refused. A clipped rotation is integrated
// short: left out of the gyros' fit, and named; refused when fewer than
// kMinRotations are left. Returns each rotation's flag.
std::vector<char> ClippedRotations(const ImuSamples& s, const std::vector<StaticPose>& poses,
                                   std::vector<std::string>* notes) {
  std::vector<std::string> labels(s.size());
  for (size_t p = 0; p < poses.size(); ++p) {
    for (int64_t k = poses[p].begin; k < poses[p].end; ++k) labels[k] = "pose " + std::to_string(p + 1);
    const int64_t next = p + 1 < poses.size() ? poses[p + 1].begin : poses[p].end;
    for (int64_t k = poses[p].end; k < next; ++k) labels[k] = "rotation " + std::to_string(p + 1);
  }
  std::vector<char> clipped(poses.size() - 1, 0);
  std::string first;
  for (const SaturationRun& r : ImuSaturation(s, labels)) {
    if (r.label.rfind("pose ", 0) == 0)
      throw Error(s.path, 0, ClipNote(r) + ": the pose's means are clipped (a sensor at its range limit while "
                                           "still?); nothing written");
    if (r.label.rfind("rotation ", 0) != 0 || r.column.rfind("rate_", 0) != 0) continue;  // not used, or harmless
    clipped[std::stoul(r.label.substr(9)) - 1] = 1;
    if (first.empty()) first = ClipNote(r);
    notes->push_back(ClipNote(r) + ": the turn was faster than the gyro's range; left out of the fit");
  }
  const auto n = std::count(clipped.begin(), clipped.end(), 0);
  if (n < kMinRotations)
    throw Error(s.path, 0,
                "the gyros are clipped in " + std::to_string(clipped.size() - n) + " of " +
                    std::to_string(clipped.size()) + " rotations (" + first + "): " + std::to_string(n) +
                    " are left, the fit needs " + std::to_string(kMinRotations) +
                    ": turn more slowly than the gyros' range; nothing written");
  return clipped;
}

// ---- stage 3: the gyros' scale and axes from the rotations ----

double RotationCost(const std::array<double, kGyroParams>& g, const std::vector<RotationData>& rot) {
  double c = 0;
  for (const RotationData& d : rot)
    if (!d.left_out) c += (CarriedUp(g.data(), d) - d.up_to).squaredNorm();
  return c;
}

// The start: each gyro's sign as the rotations show it (the data decide
// it, never a fixed expectation), at nominal scale and no misalignment.
std::array<double, kGyroParams> StartBySigns(const std::vector<RotationData>& rot) {
  std::array<double, kGyroParams> best{}, g{};
  double best_cost = 1e300;
  for (int signs = 0; signs < 8; ++signs) {
    g.fill(0.0);
    for (int i = 0; i < 3; ++i) g[3 * i] = (signs >> i & 1) ? -2e6 : 0.0;  // 1 + 1e-6 eps = -1
    const double c = RotationCost(g, rot);
    if (c < best_cost) best_cost = c, best = g;
  }
  return best;
}

std::vector<Eigen::Matrix3d> SignedPermutations() {
  std::vector<Eigen::Matrix3d> out;
  const int perms[6][3] = {{0, 1, 2}, {1, 0, 2}, {2, 1, 0}, {0, 2, 1}, {1, 2, 0}, {2, 0, 1}};
  for (const auto& p : perms)
    for (int signs = 0; signs < 8; ++signs) {
      Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
      for (int i = 0; i < 3; ++i) m(i, p[i]) = (signs >> i & 1) ? -1.0 : 1.0;
      out.push_back(m);
    }
  return out;
}

std::string AxisName(const Eigen::Vector3d& v) {
  int j = 0;
  v.cwiseAbs().maxCoeff(&j);
  return std::string(v(j) < 0 ? "-" : "+") + kUnitAxisNames[j];
}

std::string DescribeColumnFault(const Eigen::Matrix3d& F, const std::string& sensor) {
  std::array<int, 3> holds{};
  std::string negated, moved;
  int fixed = 0;
  for (int i = 0; i < 3; ++i) {
    F.row(i).cwiseAbs().maxCoeff(&holds[i]);
    const bool minus = F(i, holds[i]) < 0;
    fixed += holds[i] == i;
    if (holds[i] == i && minus) negated += std::string(negated.empty() ? "" : " and ") + kTriadAxisNames[i];
    if (holds[i] != i)
      moved += std::string(moved.empty() ? "" : ", ") + kTriadAxisNames[i] + " holds " + (minus ? "-" : "+") +
               kUnitAxisNames[holds[i]];
  }
  if (fixed == 3)
    return sensor + (negated.size() > 1 ? "s " : " ") + negated + (negated.size() > 1 ? " read" : " reads") +
           " the other way (a negated column?)";
  std::string out = sensor + " columns ";
  if (fixed == 1) {
    const int a = holds[0] == 0 ? 1 : 0, b = holds[2] == 2 ? 1 : 2;
    out += std::string(kTriadAxisNames[a]) + " and " + kTriadAxisNames[b] + " look swapped";
  } else {
    out += "look permuted";
  }
  out += " (" + moved + ")";
  if (!negated.empty()) out += " and " + negated + " negated";
  return out;
}

RotationData Permuted(const RotationData& d, const Eigen::Matrix3d& P) {
  RotationData out = d;
  for (Eigen::Vector3d& v : out.raw_deg_h) v = P * v;
  for (Eigen::Vector3d& v : out.drift_deg_h) v = P * v;
  return out;
}

// The gyro columns against the accelerometers', before the fit: the turns
// at nominal scale with the gyro columns read through each signed
// permutation P. One that carries gravity far better than the columns as
// logged is a fault the fit's small angles cannot absorb: gyro columns
// swapped (det P = -1: the gyros' fault is P'), or, det P = +1, the
// accelerometers mirrored by M = -P (a negated or swapped accelerometer
// column; the same turns as two gyro columns wrong, the less likely fault).
// A lone gyro sign (det -1, no swap) is left to the fit, which names it.
void CheckColumnOrder(const std::string& path, const std::vector<RotationData>& rot) {
  const std::array<double, kGyroParams> nominal{};
  const double logged = RotationCost(nominal, rot);
  double best = logged;
  Eigen::Matrix3d best_P = Eigen::Matrix3d::Identity();
  for (const Eigen::Matrix3d& P : SignedPermutations()) {
    std::vector<RotationData> moved;
    for (const RotationData& d : rot) moved.push_back(Permuted(d, P));
    const double c = RotationCost(nominal, moved);
    if (c < best) best = c, best_P = P;
  }
  const bool lone_signs = best_P.isDiagonal() && best_P.determinant() < 0;
  if (best_P.isIdentity() || lone_signs || !(best < 0.1 * logged)) return;
  const auto used = std::count_if(rot.begin(), rot.end(), [](const RotationData& d) { return !d.left_out; });
  auto rms = [&](double c) { return Fmt("%.0f mrad rms", 1e3 * std::sqrt(c / std::max<double>(1, used))); };
  const bool gyros = best_P.determinant() < 0;
  const std::string fault = gyros ? DescribeColumnFault(best_P.transpose(), "gyro")
                                  : DescribeColumnFault(-best_P, "accelerometer");
  throw Error(path, 0,
              fault + ": the turns carry gravity from pose to pose to " + rms(best) + " with " +
                  (gyros ? "the gyro columns" : "the accelerometers") + " read so, " + rms(logged) +
                  " as logged" + (gyros ? "" : " (or two gyro columns are wrong)") + "; nothing written");
}

struct GyroAxesFit {
  std::array<double, kGyroParams> g{};
  Eigen::MatrixXd covariance;
  std::vector<double> misfit_mrad;
  double rms_mrad = 0;
};

GyroAxesFit FitGyroAxes(const std::vector<RotationData>& rot, const std::array<double, kGyroParams>& start) {
  GyroAxesFit fit;
  fit.g = start;
  ceres::Problem problem;
  int used = 0;
  for (const RotationData& d : rot)
    if (!d.left_out && ++used)
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<RotationResidual, 3, kGyroParams>(new RotationResidual{&d}), nullptr,
          fit.g.data());
  ceres::Solver::Summary summary;
  ceres::Solve(SolverOptions(), &problem, &summary);
  Eigen::VectorXd r;
  const Eigen::MatrixXd J = DenseJacobian(&problem, &r);
  // Each rotation shows two of its three residuals: the third, along the
  // unit vector, is second order.
  fit.covariance = ScaledCovariance(J, r, 2 * used - kGyroParams);
  for (const RotationData& d : rot) fit.misfit_mrad.push_back(1e3 * (CarriedUp(fit.g.data(), d) - d.up_to).norm());
  fit.rms_mrad = 1e3 * std::sqrt(r.squaredNorm() / std::max(1, used));
  return fit;
}

// A turn that misses by more than kTurnOutlier times the turns' robust
// scatter (and 2 mrad) rests on a fault: a spike or a gap in the turn, a
// pose that moved, a rate beyond the gyros' range. It is left out, and
// named (NameBadRotations). Returns whether any was.
constexpr double kTurnOutlier = 6.0;
bool LeaveOutBadTurns(const GyroAxesFit& fit, std::vector<RotationData>* rot) {
  std::vector<double> m = fit.misfit_mrad;
  std::nth_element(m.begin(), m.begin() + m.size() / 2, m.end());
  const double limit = std::max(kTurnOutlier * 1.4826 * m[m.size() / 2], 2.0);
  bool any = false;
  for (size_t k = 0; k < rot->size(); ++k)
    if (!(*rot)[k].left_out && fit.misfit_mrad[k] > limit) (*rot)[k].left_out = any = true;
  return any;
}

// The session's poses and rotations with the accelerometers calibrated.
struct Session {
  const ImuPlan* plan = nullptr;
  const ImuSamples* samples = nullptr;
  std::vector<StaticPose> poses;
  std::vector<Eigen::Vector3d> up_U;  // each pose's
  std::vector<Eigen::Vector3d> f_U_m_s2;  // each sample's calibrated specific force
  double gyro_per_deg_h = 1.0;
  std::vector<char> clipped;  // each rotation's: a gyro saturated in it (ClippedTurns)
};

Session MakeSession(const ImuPlan& plan, const ImuSamples& s, std::vector<StaticPose> poses,
                    const AccelTriadFit& accel) {
  Session out;
  out.plan = &plan, out.samples = &s;
  out.poses = std::move(poses);
  for (const StaticPose& p : out.poses) out.up_U.push_back(Up_U(accel, p));
  out.f_U_m_s2.resize(s.size());
  for (size_t k = 0; k < s.size(); ++k)
    out.f_U_m_s2[k] = AccelForce_m_s2(accel.p.data(), Eigen::Vector3d(s.acc[0][k], s.acc[1][k], s.acc[2][k]));
  out.gyro_per_deg_h = NominalGyroScalePerDegH(s.rate_unit, plan);
  return out;
}

// Stage 2 for gyro i at the current eps_K and axis, in the output's own
// terms (the model's drift over 1 + eps_K): y = m - a . w_vertical / (1 + eps).
DriftFit FitDriftOf(const Session& ss, int i, const double* g, bool with_g, bool select) {
  const int n = static_cast<int>(ss.poses.size());
  Eigen::MatrixXd X(n, 4);
  Eigen::VectorXd y(n);
  const Eigen::Vector3d a = GyroInputAxis_U(i, g + 3 * i + 1);
  const double vertical_deg_h = EarthRate_L_deg_h(ss.plan->latitude_deg)(2);
  for (int p = 0; p < n; ++p) {
    const ModelConditions c = GyroConditions(i, ss.up_U[p] * ss.plan->gravity_m_s2);
    X.row(p) << 1.0, c.f_g(0), c.f_g(1), c.f_g(2);
    const double m_deg_h = ss.poses[p].rate_mean(i) / ss.gyro_per_deg_h;
    y(p) = m_deg_h - vertical_deg_h * a.dot(ss.up_U[p]) / units::OnePlusPpm(g[3 * i]);
  }
  return FitGyroDrift(X, y, with_g, select);
}

std::array<double, kBiasSize> DriftBlock(const DriftFit& d) {
  std::array<double, kBiasSize> b{};
  b[kBias_deg_h] = d.terms[0].value;
  for (int j = 0; j < kNumGTerms; ++j) b[kG_IRX_deg_h_per_g + j] = d.terms[1 + j].value;
  return b;
}

// A drift term in the output's terms times 1 + eps_K: the model's.
Estimate Scaled(Estimate e, double factor) {
  e.value *= factor;
  if (e.sigma) *e.sigma *= std::abs(factor);
  e.tested_value *= factor, e.tested_sigma *= std::abs(factor), e.bound_95 *= std::abs(factor);
  return e;
}

std::vector<RotationData> MakeRotations(const Session& ss, const ImuCalibration& cal) {
  std::vector<RotationData> out;
  const ImuSamples& s = *ss.samples;
  for (size_t p = 0; p + 1 < ss.poses.size(); ++p) {
    RotationData d;
    const int64_t a = ss.poses[p].end - 1, b = ss.poses[p + 1].begin;
    for (int64_t k = a; k <= b; ++k) {
      if (k < b) d.dt_s.push_back(s.t_s[k + 1] - s.t_s[k]);
      d.raw_deg_h.push_back(Eigen::Vector3d(s.rate[0][k], s.rate[1][k], s.rate[2][k]) / ss.gyro_per_deg_h);
      d.drift_deg_h.push_back(GyroDrift_deg_h(cal, ss.f_U_m_s2[k]));
    }
    d.up_from = ss.up_U[p], d.up_to = ss.up_U[p + 1];
    d.left_out = d.clipped = p < ss.clipped.size() && ss.clipped[p];
    out.push_back(std::move(d));
  }
  return out;
}

struct GyroStages {
  std::array<DriftFit, 3> drift;  // in the outputs' terms (Scaled gives the model's)
  ImuCalibration outputs_terms;   // the calibration with those drifts
  GyroAxesFit axes;
  std::vector<RotationData> rotations;
};

// Stages 2 and 3, twice: the drift at the fitted scale the second time.
GyroStages RunGyroStages(const Session& ss, ImuCalibration* cal, bool with_g, bool select) {
  GyroStages st;
  std::array<double, kGyroParams> g{};
  for (int pass = 0; pass < 2; ++pass) {
    st.outputs_terms = *cal;
    for (int i = 0; i < 3; ++i) {
      st.drift[i] = FitDriftOf(ss, i, g.data(), with_g, select);
      st.outputs_terms.gyro_drift[i] = DriftBlock(st.drift[i]);
    }
    std::vector<RotationData> rotations = MakeRotations(ss, st.outputs_terms);
    for (size_t k = 0; k < st.rotations.size(); ++k) rotations[k].left_out |= st.rotations[k].left_out;
    st.rotations = std::move(rotations);
    if (pass == 0) CheckColumnOrder(ss.samples->path, st.rotations);
    st.axes = FitGyroAxes(st.rotations, pass == 0 ? StartBySigns(st.rotations) : g);
    if (LeaveOutBadTurns(st.axes, &st.rotations)) st.axes = FitGyroAxes(st.rotations, st.axes.g);
    g = st.axes.g;
  }
  cal->gyro = st.outputs_terms.gyro = g;
  for (int i = 0; i < 3; ++i)
    for (double& d : cal->gyro_drift[i] = st.outputs_terms.gyro_drift[i]) d *= units::OnePlusPpm(g[3 * i]);
  return st;
}

// The accelerometers' uncertainty carried into the gyros' parameters:
// J C_a J', J by forward differences of a sigma over stage 3 (each refit
// starts at the solution; the step's own error is second order in C).
Eigen::MatrixXd AccelPart(const ImuPlan& plan, const ImuSamples& s, const Session& ss, const AccelTriadFit& accel,
                          const ImuCalibration& outputs_terms, const GyroStages& st) {
  const std::array<double, kGyroParams>& g0 = st.axes.g;
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(kGyroParams, kAccelParams);
  const Eigen::Map<const Eigen::VectorXd> base(g0.data(), kGyroParams);
  for (int j = 0; j < kAccelParams; ++j) {
    const double h = std::sqrt(accel.covariance(j, j));
    if (!(h > 0)) continue;
    AccelTriadFit moved = accel;
    moved.p[j] += h;
    ImuCalibration c = outputs_terms;
    c.accel = moved.p;
    Session ms = MakeSession(plan, s, ss.poses, moved);
    ms.clipped = ss.clipped;
    std::vector<RotationData> rot = MakeRotations(ms, c);
    for (size_t k = 0; k < rot.size(); ++k) rot[k].left_out = st.rotations[k].left_out;  // the fit's turns
    const GyroAxesFit f = FitGyroAxes(rot, outputs_terms.gyro);
    J.col(j) = (Eigen::Map<const Eigen::VectorXd>(f.g.data(), kGyroParams) - base) / h;
  }
  return J * accel.covariance * J.transpose();
}

// The one refusal of a gyro counting the other way, whatever showed it.
[[noreturn]] void RefuseGyroSign(const std::string& path, int axis, const std::string& evidence) {
  throw Error(path, 0,
              std::string("gyro ") + kTriadAxisNames[axis] + " reads the other way to the accelerometers" + evidence +
                  ": negate its column, or check the unit's wiring; nothing written");
}

void CheckGyroSigns(const std::string& path, const std::array<double, kGyroParams>& g) {
  for (int i = 0; i < 3; ++i) {
    const double scale = 1.0 / units::OnePlusPpm(g[3 * i]);
    if (!(scale > 0)) RefuseGyroSign(path, i, " (its scale is " + Fmt("%.3f", scale) + " of nominal)");
  }
}

// The hand moves between holds against the accelerometers: the gyros'
// rotation over each move (at nominal scale and axes) must carry gravity
// from one hold's direction to the next's. `moves[m]` says whether holds m
// and m + 1 are joined by a move alone (no turn between, no gap in the
// log). A gyro whose sign the moves contradict, clearly (the best sign
// choice misses by under half the rms of the positive one's, which misses
// by over 13 deg rms), is refused by name; a gyro no move turns about
// keeps its sign (a tie favours it).
constexpr double kMoveMissRad2 = 0.05;
void CheckSignsByHandMoves(const ImuPlan& plan, const ImuSamples& s, const std::vector<StaticPose>& holds,
                           const std::vector<char>& moves, const AccelTriadFit& accel) {
  const double n = static_cast<double>(std::count(moves.begin(), moves.end(), 1));
  if (n < 1) return;
  Session ss = MakeSession(plan, s, holds, accel);
  for (char m : moves) ss.clipped.push_back(!m);  // left out of the cost
  ImuCalibration nominal;
  nominal.accel = accel.p;
  const std::vector<RotationData> rot = MakeRotations(ss, nominal);
  const std::array<double, kGyroParams> positive{}, best = StartBySigns(rot);
  const double rms_positive_deg = units::RadToDeg(std::sqrt(RotationCost(positive, rot) / n));
  const double rms_best_deg = units::RadToDeg(std::sqrt(RotationCost(best, rot) / n));
  if (!(rms_positive_deg > units::RadToDeg(std::sqrt(kMoveMissRad2))) || !(rms_best_deg < 0.5 * rms_positive_deg))
    return;
  for (int i = 0; i < 3; ++i)
    if (best[3 * i] != 0.0)
      RefuseGyroSign(s.path, i,
                     ": the hand moves between the holds, integrated with its sign, carry gravity " +
                         Fmt("%.0f deg", rms_positive_deg) + " rms from where the next hold finds it (" +
                         Fmt("%.1f deg", rms_best_deg) + " with it negated)");
}

Estimate Measured(double value, double sigma) {
  Estimate e;
  e.value = value, e.sigma = sigma;
  return e;
}

// The block the white noise is also read from: a second of samples, longer
// than a sensor filter's memory (a moving average of 50 at 100 Hz is half).
constexpr double kNoiseBlock_s = 1.0;

// Each accelerometer's white noise density from the still interval's
// successive differences (robust to a slow drift): sigma sqrt(dt). A filter
// in the sensor or the logger (or a quantization coarser than the noise)
// makes the samples agree with their neighbours, and the differences then
// understate the density Kalibr needs (a moving average of 50: 0, written
// as such): where they give under half the density of one-second means,
// the means' is taken, with a warning.
std::array<double, 3> AccelNoiseDensity(const ImuSamples& s, const StaticPose& first, const AccelTriadFit& a,
                                        std::vector<std::string>* warnings) {
  std::array<double, 3> out{};
  const double dt = first.duration_s() / static_cast<double>(first.samples() - 1);
  const int64_t m = std::max<int64_t>(2, std::llround(kNoiseBlock_s / dt));
  for (int i = 0; i < 3; ++i) {
    const std::vector<double> x(s.acc[i].begin() + first.begin, s.acc[i].begin() + first.end);
    std::vector<double> means;
    for (size_t k = 0; k + m <= x.size(); k += m)
      means.push_back(std::accumulate(x.begin() + k, x.begin() + k + m, 0.0) / static_cast<double>(m));
    const double per_sample = DifferenceSigma(x) * std::sqrt(dt) / std::abs(a.p[i]);
    out[i] = per_sample;
    if (means.size() < 10) continue;
    const double of_means = DifferenceSigma(means) * std::sqrt(static_cast<double>(m) * dt) / std::abs(a.p[i]);
    if (!(per_sample < 0.5 * of_means)) continue;
    out[i] = of_means;
    warnings->push_back("accelerometer " + std::string(kTriadAxisNames[i]) + "'s samples agree with their "
                        "neighbours: their differences give " + Fmt("%.2g", per_sample / of_means) +
                        " times the noise density its " + Fmt("%.2g s", static_cast<double>(m) * dt) + " means "
                        "give (a low-pass filter in the sensor or the logger, or a quantization coarser than the "
                        "noise); its noise density is the means' (" + Fmt("%.3g m/s^2/sqrt(Hz)", of_means) + ")");
  }
  return out;
}

// The gyro's noise terms from the initial still interval, by the one Allan
// path (estimators/allan_analysis.h): N, and the others or their bounds as
// far as the interval's length allows.
Spec WithInitialNoise(Spec spec, const ImuSamples& s, const StaticPose& first, int i, double per_deg_h,
                      std::vector<std::string>* warnings, const std::string& interval) {
  const size_t n = static_cast<size_t>(first.samples());
  std::vector<double> x(n + 1);
  for (size_t k = 0; k < n; ++k) x[k] = s.rate[i][first.begin + k] / per_deg_h;
  AllanAnalysisOptions o;
  o.threads = 1;
  o.source = std::string("gyro ") + kTriadAxisNames[i] + ", " + interval;
  const double tau0 = first.duration_s() / static_cast<double>(n - 1);
  const AllanAnalysis a = AnalyseAllan(x.data(), n, tau0, o);
  for (const std::string& w : a.warnings) warnings->push_back(w);  // each names the source
  return NoiseSpec(a, spec, o.source + " (" + std::to_string(n) + " samples)");
}

Spec GyroSpecOf(int i, const ImuPlan& plan, const ImuFit& fit, const DriftFit& drift) {
  Spec out;
  for (Estimate& e : out.parameters) e.undetermined = true;
  for (int k = kFirstGParam; k < static_cast<int>(kParams.size()); ++k) out.parameters[k] = Estimate{};
  for (Estimate& e : out.noise) e.undetermined = true;
  const auto& C = fit.gyro_covariance;
  const int b = 3 * i;
  out.Param("eps_K_ppm") = Measured(fit.calibration.gyro[b], std::sqrt(C(b, b)));
  out.Param("theta_x_mrad") = Measured(1e3 * fit.calibration.gyro[b + 1], 1e3 * std::sqrt(C(b + 1, b + 1)));
  out.Param("theta_y_mrad") = Measured(1e3 * fit.calibration.gyro[b + 2], 1e3 * std::sqrt(C(b + 2, b + 2)));
  // The model's drift is (1 + eps_K) times the output's offset: eps_K's
  // sigma times that offset adds to the bias's (large for raw counts with
  // an offset).
  const double scale = units::OnePlusPpm(fit.calibration.gyro[b]);
  out.Param("bias_deg_h") = Scaled(drift.terms[0], scale);
  Estimate& bias = out.Param("bias_deg_h");
  bias.sigma = std::hypot(*bias.sigma, 1e-6 * drift.terms[0].value * std::sqrt(C(b, b)));
  if (plan.g_sensitivity != GSensitivity::kNone) {
    const char* keys[3] = {"g_IRX_deg_h_per_g", "g_IRY_deg_h_per_g", "g_IRA_deg_h_per_g"};
    for (int j = 0; j < 3; ++j) out.Param(keys[j]) = Scaled(drift.terms[1 + j], scale);
  }
  CovarianceSection cov;
  cov.parameters = {"eps_K_ppm", "theta_x_mrad", "theta_y_mrad"};
  const Eigen::Vector3d to_file(1.0, 1e3, 1e3);
  cov.matrix = to_file.asDiagonal() * C.block<3, 3>(b, b) * to_file.asDiagonal();
  out.covariance = cov;
  return out;
}

void PutRotations(const GyroStages& st, const std::vector<StaticPose>& poses, const double* g, ImuFit* fit) {
  for (size_t k = 0; k < st.rotations.size(); ++k) {
    ImuRotation r;
    r.from_pose = static_cast<int>(k), r.to_pose = static_cast<int>(k + 1);
    r.t_begin_s = poses[k].t_end_s, r.t_end_s = poses[k + 1].t_begin_s;
    const Eigen::AngleAxisd aa(IntegratedRotation(g, st.rotations[k]));
    r.angle_deg = units::RadToDeg(aa.angle());
    r.misfit_mrad = st.axes.misfit_mrad[k];
    r.left_out = st.rotations[k].left_out;
    r.saturated = st.rotations[k].clipped;
    fit->rotations.push_back(r);
  }
}

void Warn(ImuFit* fit, const std::string& text) {
  fit->warnings.push_back(text);
  fit->notes.push_back("WARNING: " + text);
}

// A rotation whose gravity misses by more than 4 rms is named: a pose that
// moved, or a turn faster than the gyros' range.
void NameBadRotations(ImuFit* fit) {
  for (const ImuRotation& r : fit->rotations) {
    const std::string which = "rotation " + std::to_string(r.from_pose + 1) + " (" + Fmt("%.1f", r.t_begin_s) + "-" +
                              Fmt("%.1f s", r.t_end_s) + ") misses the next pose's gravity by " +
                              Fmt("%.1f mrad", r.misfit_mrad) + ", " + Fmt("%.1f", r.misfit_mrad / fit->gyro_rms_mrad) +
                              " times the rms";
    if (r.saturated) continue;  // named by its saturation (ClippedTurns)
    if (r.left_out)
      Warn(fit, which + ": left out of the fit (a spike or a gap in the turn, a pose that moved, or a rate beyond "
                        "the gyros' range)");
    else if (r.misfit_mrad > 4.0 * fit->gyro_rms_mrad && r.misfit_mrad > 1.0)
      Warn(fit, which + ": a pose that moved, or a turn beyond the gyros' range");
  }
}

// A gap in the time stamps inside a turn is named: the turn is integrated
// across it at the rates either side.
void NameGaps(const ImuSamples& s, ImuFit* fit) {
  const double dt = MedianInterval_s(s.t_s);
  for (size_t p = 0; p + 1 < fit->poses.size(); ++p)
    for (int64_t k = fit->poses[p].end - 1; k < fit->poses[p + 1].begin; ++k)
      if (s.t_s[k + 1] - s.t_s[k] > kGapSteps * dt)
        Warn(fit, "rotation " + std::to_string(p + 1) + ": a gap of " + Fmt("%.3f s", s.t_s[k + 1] - s.t_s[k]) +
                      " at " + Fmt("%.2f s", s.t_s[k]) + " (the turn is integrated across it at the rates either side)");
}

// A pose whose means left samples out (spikes) is named.
void NameSpikyPoses(ImuFit* fit) {
  for (size_t p = 0; p < fit->poses.size(); ++p) {
    const StaticPose& pose = fit->poses[p];
    if (pose.outliers == 0) continue;
    Warn(fit, "pose " + std::to_string(p + 1) + " (" + Fmt("%.1f", pose.t_begin_s) + "-" + Fmt("%.1f s", pose.t_end_s) +
                  "): " + std::to_string(pose.outliers) + " samples beyond " + Fmt("%g", kPoseOutlierSigmas) +
                  " robust sigmas left out of its means (the first at " + Fmt("%.2f s", pose.first_outlier_s) + ")");
  }
}

void AddImuNotes(const ImuPlan& plan, ImuFit* fit) {
  auto& n = fit->notes;
  n.push_back(std::to_string(fit->poses.size()) + " static poses at " + Fmt("%g", fit->threshold) +
              " times the initial interval's variance (of the thresholds tried, the one the accelerometers fit "
              "best: |f| - g rms " + Fmt("%.2e m/s^2", fit->accel.rms_m_s2) + ")");
  double longest_s = 0;
  for (const ImuRotation& r : fit->rotations) longest_s = std::max(longest_s, r.t_end_s - r.t_begin_s);
  n.push_back(std::to_string(fit->rotations.size()) + " rotations: the gyros carry gravity to the next pose to " +
              Fmt("%.2f mrad rms", fit->gyro_rms_mrad));
  const Eigen::Vector3d earth_L_deg_h = EarthRate_L_deg_h(plan.latitude_deg);
  n.push_back("Earth rate: its vertical part (" + Fmt("%.2f deg/h", earth_L_deg_h(2)) +
              ") is taken out of the poses' rates; the horizontal part (" +
              Fmt("%.2f deg/h", std::abs(earth_L_deg_h(1))) +
              ", heading unknown) stays in the biases' scatter; over a rotation it turns the frame by at most " +
              Fmt("%.3f mrad", 1e3 * units::kEarthRate_rad_s * longest_s) + " (the longest, not modelled)");
  n.push_back("gravity " + Fmt("%.5f m/s^2", plan.gravity_m_s2) + " (" + plan.gravity_source + ")");
  n.push_back("not determined by a session without a table (held at 0): the temperature terms, asymmetry and "
              "nonlinearity of the scale factors");
  if (plan.g_sensitivity == GSensitivity::kQuadratic)
    Warn(fit, "g_sensitivity quadratic: a session's poses give the linear g-terms only; the quadratic ones are not "
              "fitted");
  NameBadRotations(fit);
  NameSpikyPoses(fit);
}

// One estimate's value and sigma finite, or an Error naming it: a spec is
// never built from NaN (nlohmann would write it as null).
void RequireFinite(const std::string& path, const std::string& who, const std::string& key, const Estimate& e) {
  if (std::isfinite(e.value) && (!e.sigma || std::isfinite(*e.sigma))) return;
  throw Error(path, 0,
              who + ": the fit gives " + key + " = " + Fmt("%g", e.value) + " +/- " + Fmt("%g", e.sigma.value_or(0)) +
                  ": the session does not determine it (turns beyond the gyros' range, poses that moved, or a "
                  "column that is not what its header says?); nothing written");
}

// A gyro in raw counts reads its zero code at rest: the plan's zero_counts,
// else an unsigned part's mid-scale 2^(n-1) (n = 12..32 bits) where the
// median over the still start lies nearer it than 0 (2^11 counts is 125
// deg/s at 16.4 counts per deg/s: no gyro's bias). Taken off the samples
// before the model, so the bias and its sigma are the gyro's own: taken off
// the fitted bias at the nominal scale, it left 32768 eps_K counts in it
// (22 010 deg/h refused for a bias of 498), and a spec written with it in
// the bias (451 403 deg/h) was one the spec reader refuses.
std::array<double, 3> GyroZeroCodes(const ImuPlan& plan, const ImuSamples& s) {
  std::array<double, 3> zero{};
  if (s.rate_unit != GyroUnit::kCounts || s.size() == 0) return zero;
  if (plan.zero_counts != 0) {
    zero.fill(plan.zero_counts);
    return zero;
  }
  const double t_end_s = s.t_s.front() + plan.initial_static_s;
  for (int i = 0; i < 3; ++i) {
    std::vector<double> still;
    for (size_t k = 0; k < s.size() && s.t_s[k] < t_end_s; ++k) still.push_back(s.rate[i][k]);
    if (still.empty()) continue;
    std::nth_element(still.begin(), still.begin() + still.size() / 2, still.end());
    const double counts = still[still.size() / 2];
    for (int bits = 12; bits <= 32; ++bits)
      if (std::abs(counts - std::ldexp(1.0, bits - 1)) < std::abs(counts - zero[i]))
        zero[i] = std::ldexp(1.0, bits - 1);
  }
  return zero;
}

void CheckFitted(const ImuPlan& plan, const std::string& path, const ImuFit& fit) {
  for (int i = 0; i < 3; ++i) {
    const std::string who = std::string("accelerometer ") + kTriadAxisNames[i];
    RequireFinite(path, who, "scale_factor", Measured(fit.accel.p[i], std::sqrt(fit.accel.covariance(i, i))));
    RequireFinite(path, who, "bias", Measured(fit.accel.p[3 + i], std::sqrt(fit.accel.covariance(3 + i, 3 + i))));
  }
  for (int m = 0; m < 3; ++m)
    RequireFinite(path, "accelerometers", kAccelAngleNames[m],
                  Measured(fit.accel.p[6 + m], std::sqrt(fit.accel.covariance(6 + m, 6 + m))));
  for (int i = 0; i < 3; ++i) {
    const Spec& g = fit.gyros.axes[i];
    const std::string who = std::string("gyro ") + kTriadAxisNames[i];
    for (size_t k = 0; k < kParams.size(); ++k)
      if (!g.parameters[k].undetermined) RequireFinite(path, who, kParams[k].key, g.parameters[k]);
    for (size_t k = 0; k < kNoise.size(); ++k)
      if (!g.noise[k].undetermined) RequireFinite(path, who, kNoise[k].key, g.noise[k]);
  }
  for (int i = 0; i < 3; ++i)
    RefuseImplausibleSpec(fit.gyros.axes[i], plan.grade, path, std::string("gyro ") + kTriadAxisNames[i] + ": ", i);
}

}  // namespace imu_detail

using namespace imu_detail;

namespace {

ImuFit FitFreeRotation(const ImuPlan& plan, const ImuSamples& s, const ImuFitOptions& options) {
  CheckAccelReadsGravityAtTheStart(plan, s);
  CheckStillStart(plan, s);
  ImuFit fit;
  fit.gravity_m_s2 = plan.gravity_m_s2;
  ReportProgress("IMU fit", 0.0);
  PoseChoice choice = ChoosePoses(plan, s, options, plan.gravity_m_s2);
  ReportProgress("IMU fit", 0.3);
  CheckInitialInterval(plan, s, choice.poses);
  CheckAccelScale(s.path, choice.accel);
  CheckDirections(s.path, choice.poses, choice.accel);
  if (static_cast<int>(choice.poses.size()) - 1 < kMinRotations)
    throw Error(s.path, 0, "found " + std::to_string(choice.poses.size() - 1) + " rotations between poses; the gyros need " +
                               std::to_string(kMinRotations));
  fit.threshold = choice.threshold, fit.threshold_rms = choice.tried, fit.accel = choice.accel;
  std::vector<std::string> clip_notes;
  Session ss = MakeSession(plan, s, choice.poses, choice.accel);
  ss.clipped = ClippedRotations(s, ss.poses, &clip_notes);
  CheckGyroScale(s.path, s, ss.poses, ss.up_U, ss.gyro_per_deg_h);
  ImuCalibration& cal = fit.calibration;
  cal.acc_unit = s.acc_unit, cal.rate_unit = s.rate_unit, cal.accel = choice.accel.p;
  cal.gyro_per_deg_h = ss.gyro_per_deg_h;
  std::vector<std::string> density_warnings;
  cal.acc_noise_density_m_s2_rt_hz = AccelNoiseDensity(s, ss.poses.front(), choice.accel, &density_warnings);
  const GyroStages st = RunGyroStages(ss, &cal, plan.g_sensitivity != GSensitivity::kNone, options.select_terms);
  CheckGyroSigns(s.path, cal.gyro);
  ReportProgress("IMU fit", 0.7);
  fit.gyro_covariance = st.axes.covariance + AccelPart(plan, s, ss, choice.accel, st.outputs_terms, st);
  fit.gyro_rms_mrad = st.axes.rms_mrad;
  fit.poses = ss.poses;
  PutRotations(st, ss.poses, cal.gyro.data(), &fit);
  std::vector<std::string> noise_warnings;
  for (int i = 0; i < 3; ++i)
    fit.gyros.axes[i] = WithInitialNoise(GyroSpecOf(i, plan, fit, st.drift[i]), s, ss.poses.front(), i,
                                         cal.gyro_per_deg_h, &noise_warnings);
  DeriveTriadTerms(&fit.gyros);
  AddImuNotes(plan, &fit);
  for (const std::string& n : clip_notes) Warn(&fit, n);
  if (const std::string w = GyroFilterWarning(plan, s, fit.gyro_rms_mrad); !w.empty()) Warn(&fit, w);
  NameGaps(s, &fit);
  for (const std::string& w : noise_warnings) Warn(&fit, w);
  for (const std::string& w : density_warnings) Warn(&fit, w);
  return fit;
}

}  // namespace

namespace {

// The samples less the rows of frozen runs (each run's first repeat on):
// a gap in their place, which the fit treats as any gap.
ImuSamples WithoutFrozenRows(const ImuSamples& s, const std::vector<FrozenRun>& runs) {
  ImuSamples out;
  out.path = s.path, out.acc_unit = s.acc_unit, out.rate_unit = s.rate_unit, out.station_names = s.station_names;
  size_t next = 0;
  for (size_t k = 0; k < s.size(); ++k) {
    while (next < runs.size() && static_cast<int64_t>(k) > runs[next].last) ++next;
    if (next < runs.size() && static_cast<int64_t>(k) >= runs[next].first) continue;
    out.t_s.push_back(s.t_s[k]);
    for (int i = 0; i < 3; ++i) out.acc[i].push_back(s.acc[i][k]), out.rate[i].push_back(s.rate[i][k]);
    if (!s.line.empty()) out.line.push_back(s.line[k]);
    if (!s.station.empty()) out.station.push_back(s.station[k]);
    if (!s.temp_C.empty()) out.temp_C.push_back(s.temp_C[k]);
  }
  return out;
}

// How far a session's temperature may move before a warning: a MEMS
// gyro's bias moves by tens of deg/h per degC, far past the fit's sigmas.
constexpr double kIsothermalSpread_C = 2.0;

// What the log's temp_C says of a fit that holds no temperature terms: its
// span as a note, and beyond kIsothermalSpread_C a warning (a 20 degC ramp
// was read and dropped without a word). Empty without temp_C.
std::string TemperatureText(const ImuSamples& s, bool* warn) {
  *warn = false;
  if (s.temp_C.empty()) return "";
  const auto [lo, hi] = std::minmax_element(s.temp_C.begin(), s.temp_C.end());
  double mean = 0;
  for (double t : s.temp_C) mean += t / static_cast<double>(s.temp_C.size());
  *warn = *hi - *lo > kIsothermalSpread_C;
  return "temp_C runs from " + Fmt("%.1f", *lo) + " to " + Fmt("%.1f degC", *hi) + " over the session (mean " +
         Fmt("%.1f", mean) + "): a session without a table holds no temperature terms, so every figure is the " +
         "session's average over that span" +
         (*warn ? "; calibrate at a steady temperature (let the unit settle), or in a chamber on a table" : "");
}

// What the fit uses of a log: its gyro counts less their zero code, and
// without the rows of a frozen stream, each named.
struct PreparedSamples {
  std::optional<ImuSamples> changed;  // none: the log as read
  std::array<double, 3> zero{};
  std::vector<std::string> warnings;
};
PreparedSamples PrepareSamples(const ImuPlan& plan, const ImuSamples& samples) {
  PreparedSamples p;
  p.zero = GyroZeroCodes(plan, samples);
  const std::vector<FrozenRun> frozen = FrozenRuns({&samples.acc[0], &samples.acc[1], &samples.acc[2],
                                                    &samples.rate[0], &samples.rate[1], &samples.rate[2]});
  for (const FrozenRun& r : frozen)
    p.warnings.push_back("the log repeats one sample in all six channels for " + FrozenRunText(r, samples.t_s) +
                         " (line " + std::to_string(samples.line.empty() ? 0 : samples.line[r.first]) +
                         " on): a frozen stream (a logger filling samples it lost), not the IMU; those rows are "
                         "left out, a gap in their place");
  const bool has_zero = p.zero != std::array<double, 3>{};
  if (!has_zero && frozen.empty()) return p;
  p.changed = frozen.empty() ? samples : WithoutFrozenRows(samples, frozen);
  for (int i = 0; i < 3; ++i)
    for (double& c : p.changed->rate[i]) c -= p.zero[i];
  return p;
}

}  // namespace

ImuFit FitImuSession(const ImuPlan& plan, const ImuSamples& samples, const ImuFitOptions& options) {
  QuietSolverLog();
  const std::string clock = CheckTimeStamps(plan, samples);
  const PreparedSamples prepared = PrepareSamples(plan, samples);
  const ImuSamples& s = prepared.changed ? *prepared.changed : samples;
  ImuFit fit;
  try {
    fit = plan.procedure == ImuProcedure::kKnownRotations ? FitKnownRotations(plan, s, options)
                                                          : FitFreeRotation(plan, s, options);
  } catch (const Error& e) {
    if (prepared.warnings.empty()) throw;
    // A refusal the frozen rows' gap may be behind says that they were.
    throw Error(e.file(), e.line(), e.problem() + " (" + prepared.warnings.front() + ")");
  }
  const std::array<double, 3>& zero = prepared.zero;
  fit.calibration.gyro_zero_counts = zero;
  if (zero != std::array<double, 3>{})
    fit.notes.push_back("the gyro counts' zero code (" + Fmt("%.0f", zero[0]) + ", " + Fmt("%.0f", zero[1]) + ", " +
                        Fmt("%.0f", zero[2]) + " counts: " +
                        (plan.zero_counts != 0 ? "the plan's nominal.zero_counts" : "an unsigned part's mid-scale, "
                                                                                    "read at the still start") +
                        ") is taken off every sample before the fit; the spec's biases are the gyros' own, and "
                        "compensation takes it off too (imu_session.rate_zero_counts)");
  for (const std::string& w : prepared.warnings) Warn(&fit, w);
  if (!clock.empty()) Warn(&fit, clock);
  bool warm = false;
  const std::string temperature = TemperatureText(samples, &warm);
  if (warm) Warn(&fit, temperature);
  else if (!temperature.empty()) fit.notes.push_back(temperature);
  CheckFitted(plan, s.path, fit);
  return fit;
}

}  // namespace gyrocal
