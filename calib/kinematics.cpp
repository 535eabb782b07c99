#include "calib/kinematics.h"

#include <Eigen/Geometry>
#include <cmath>

#include "calib/frames.h"
#include "calib/units.h"

namespace gyrocal {

StationKinematics::StationKinematics(const Plan& plan, const Station& st)
    : alpha0_rad_(units::DegToRad(st.alpha0_deg)), w_tab_rad_s_(units::DegToRad(st.table_rate_deg_s)) {
  const Eigen::Vector3d u = st.table_axis_L.normalized();
  const Eigen::Vector3d earth_L = EarthRate_L_deg_h(plan.latitude_deg);
  const Eigen::Vector3d p = u.dot(earth_L) * u;
  const Eigen::Vector3d e1 = earth_L - p;
  const Eigen::Vector3d e2 = u.cross(e1);
  const Eigen::Matrix3d Ct = st.C_L_RA0.transpose();
  c0_ = Ct * (p + units::DegSToDegH(st.table_rate_deg_s) * u);
  c1_ = Ct * e1;
  c2_ = Ct * e2;
  u_RA_ = Ct * u;
}

Eigen::Vector3d StationKinematics::Omega_RA_deg_h(double t) const {
  const double a = Alpha_rad(t);
  return Omega_RA_deg_h(std::cos(a), std::sin(a));
}

Eigen::Vector3d StationKinematics::MeanOmega_RA_deg_h(double t0_s, double dt_s, int64_t n) const {
  // sum_k cos(a0 + k d) and sin(...) in closed form (Dirichlet kernel).
  const double a0 = Alpha_rad(t0_s);
  const double d = w_tab_rad_s_ * dt_s;
  double mean_cos, mean_sin;
  const double half = 0.5 * d;
  if (n <= 1 || std::abs(std::sin(half)) < 1e-12) {
    mean_cos = std::cos(a0 + half * (n - 1));
    mean_sin = std::sin(a0 + half * (n - 1));
  } else {
    const double k = std::sin(n * half) / (n * std::sin(half));
    mean_cos = k * std::cos(a0 + half * (n - 1));
    mean_sin = k * std::sin(a0 + half * (n - 1));
  }
  return Omega_RA_deg_h(mean_cos, mean_sin);
}

}  // namespace gyrocal
