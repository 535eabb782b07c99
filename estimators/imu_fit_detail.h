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
std::array<double, 3> AccelNoiseDensity(const ImuSamples& s, const StaticPose& first, const AccelTriadFit& a);
// `interval` names the still samples used ("the initial still interval").
Spec WithInitialNoise(Spec spec, const ImuSamples& s, const StaticPose& first, int i, double per_deg_h,
                      std::vector<std::string>* warnings, const std::string& interval = "the initial still interval");
// Gyro i's spec: eps_K, theta and their covariance from fit.gyro_covariance,
// the drift (in the output's terms) scaled to the model's.
Spec GyroSpecOf(int i, const ImuPlan& plan, const ImuFit& fit, const DriftFit& drift);
void Warn(ImuFit* fit, const std::string& text);
// Student's t: the squared 1% two-sided point, and the 84.13% point (the
// factor that makes a 1-sigma interval from dof degrees of freedom cover 68.3%).
double TestT2(int dof);
double OneSigmaT(int dof);
std::string Fmt(const char* f, double v);
// The dense Jacobian of a problem's residuals at its parameters, and the
// residuals; the solver's options for these small problems.
Eigen::MatrixXd DenseJacobian(ceres::Problem* problem, Eigen::VectorXd* residuals);
ceres::Solver::Options SolverOptions();

ImuFit FitKnownRotations(const ImuPlan& plan, const ImuSamples& s, const ImuFitOptions& options);

}  // namespace gyrocal::imu_detail
