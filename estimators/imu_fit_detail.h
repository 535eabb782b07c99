// imu_fit_detail.h: the pieces of estimators/imu_fit.cpp that the known
// rotations' fit (imu_known_rotations.cpp) shares. Internal: not installed.
#pragma once

#include <ceres/ceres.h>

#include <Eigen/Core>

#include <array>
#include <string>
#include <vector>

#include "calib/imu.h"
#include "calib/imu_spec.h"
#include "calib/saturation.h"
#include "estimators/imu_fit.h"

namespace gyrocal::imu_detail {

// A gyro's drift from the poses: bias and g-terms in its output's own terms.
struct DriftFit {
  std::array<Estimate, 1 + kNumGTerms> terms{};  // bias, g_IRX, g_IRY, g_IRA (deg/h, per g)
  double rms_deg_h = 0;
  double scatter_deg_h = 0;  // of one pose about the fit (the residuals' sd)
};
DriftFit FitGyroDrift(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, bool with_g, bool select);
std::array<double, kBiasSize> DriftBlock(const DriftFit& d);
Estimate Scaled(Estimate e, double factor);

std::array<double, kAccelParams> AccelStart(const std::vector<StaticPose>& poses, double g_m_s2, double nominal,
                                            double zero);
std::array<double, 3> AccelNoiseDensity(const ImuSamples& s, const StaticPose& first, const AccelTriadFit& a,
                                        std::vector<std::string>* warnings);
// `interval` names the still samples used ("the initial still interval").
Spec WithInitialNoise(Spec spec, const ImuSamples& s, const StaticPose& first, int i, double per_deg_h,
                      std::vector<std::string>* warnings, const std::string& interval = "the initial still interval");
// Gyro i's spec: eps_K, theta and their covariance from fit.gyro_covariance,
// the drift (in the output's terms) scaled to the model's.
Spec GyroSpecOf(int i, const ImuPlan& plan, const ImuFit& fit, const DriftFit& drift);
void Warn(ImuFit* fit, const std::string& text);

// A step of time_s this many median intervals long is a gap in a turn.
inline constexpr double kGapSteps = 5.0;
// Student's t: the squared 1% two-sided point, and the 84.13% point (the
// factor that makes a 1-sigma interval from dof degrees of freedom cover 68.3%).
double TestT2(int dof);
double OneSigmaT(int dof);
std::string Fmt(const char* f, double v);
// The dense Jacobian of a problem's residuals at its parameters, and the
// residuals; the solver's options for these small problems.
Eigen::MatrixXd DenseJacobian(ceres::Problem* problem, Eigen::VectorXd* residuals);
ceres::Solver::Options SolverOptions();

// The 48 signed permutations of three axes, the identity first.
std::vector<Eigen::Matrix3d> SignedPermutations();
// "+X", "-Z": the case axis nearest v.
std::string AxisName(const Eigen::Vector3d& v);
// A sensor's columns as logged = F times as they should be (F a signed
// permutation) in words: "gyro columns x and y look swapped (x holds +Y, y
// holds +X)", "accelerometer x reads the other way (a negated column?)".
std::string DescribeColumnFault(const Eigen::Matrix3d& F, const std::string& sensor);
// The clipped runs of the log's six columns (calib/saturation.h), each
// sample labelled by the caller ("pose 3", "rotation 3", a station id), and
// a run's note ("rate_x_counts saturated at 2050 counts in rotation 3 ...").
std::vector<SaturationRun> ImuSaturation(const ImuSamples& s, const std::vector<std::string>& labels);
std::string ClipNote(SaturationRun r);
// After either fit, before a spec is built: every value and sigma finite,
// and each gyro's parameters plausible for the plan's grade
// (calib/plausibility.h); else an Error naming the parameter.
void CheckFitted(const ImuPlan& plan, const std::string& path, const ImuFit& fit);
// The accelerometers' scale against the unit's or the plan's nominal (0.8
// to 1.25 of it), with the unit the ratio points to: both procedures'.
void CheckAccelScale(const std::string& path, const AccelTriadFit& a);

// Refuses a gyro whose sign the hand moves between consecutive holds
// contradict (moves[m]: holds m and m + 1 joined by a move alone).
void CheckSignsByHandMoves(const ImuPlan& plan, const ImuSamples& s, const std::vector<StaticPose>& holds,
                           const std::vector<char>& moves, const AccelTriadFit& accel);
ImuFit FitKnownRotations(const ImuPlan& plan, const ImuSamples& s, const ImuFitOptions& options);

}  // namespace gyrocal::imu_detail
