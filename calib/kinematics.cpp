#include "calib/kinematics.h"

#include <Eigen/Geometry>
#include <cmath>

#include "calib/error.h"
#include "calib/frames.h"
#include "calib/units.h"

namespace gyrocal {

TurningVector::TurningVector(const Eigen::Matrix3d& C_L_RA0, const Eigen::Vector3d& u_L, const Eigen::Vector3d& v_L) {
  const Eigen::Vector3d p = u_L.dot(v_L) * u_L;
  const Eigen::Vector3d e1 = v_L - p;
  const Eigen::Vector3d e2 = u_L.cross(e1);
  c0 = C_L_RA0.transpose() * p;
  c1 = C_L_RA0.transpose() * e1;
  c2 = C_L_RA0.transpose() * e2;
}

std::array<double, 2> MeanCosSin(double a0, double d, int64_t n) {
  // sum_k cos(a0 + k d) and sin(...) in closed form (Dirichlet kernel).
  const double half = 0.5 * d;
  double k = 1.0;
  if (n > 1 && std::abs(std::sin(half)) >= 1e-12) k = std::sin(n * half) / (n * std::sin(half));
  return {k * std::cos(a0 + half * (n - 1)), k * std::sin(a0 + half * (n - 1))};
}

StationKinematics::StationKinematics(const Plan& plan, const Station& st)
    : alpha0_rad_(units::DegToRad(st.alpha0_deg)),
      w_tab_rad_s_(units::DegToRad(st.table_rate_deg_s)),
      gravity_(st.C_L_RA0, st.table_axis_L.normalized(), Eigen::Vector3d::UnitZ()) {
  const Eigen::Vector3d u = st.table_axis_L.normalized();
  const TurningVector earth(st.C_L_RA0, u, EarthRate_L_deg_h(plan.latitude_deg));
  const Eigen::Matrix3d Ct = st.C_L_RA0.transpose();
  c0_ = earth.c0 + Ct * (units::DegSToDegH(st.table_rate_deg_s) * u);
  c1_ = earth.c1;
  c2_ = earth.c2;
  u_RA_ = Ct * u;
  const Eigen::Vector3d r = st.offset_from_table_axis_RA_m;
  centripetal_RA_g_ = -w_tab_rad_s_ * w_tab_rad_s_ * (r - r.dot(u_RA_) * u_RA_) / kStandardGravity_m_s2;
}

Eigen::Vector3d StationKinematics::Omega_RA_deg_h(double t) const {
  const double a = Alpha_rad(t);
  return Omega_RA_deg_h(std::cos(a), std::sin(a));
}

Eigen::Vector3d StationKinematics::MeanOmega_RA_deg_h(double t0_s, double dt_s, int64_t n) const {
  const auto cs = MeanCosSin(Alpha_rad(t0_s), w_tab_rad_s_ * dt_s, n);
  return Omega_RA_deg_h(cs[0], cs[1]);
}

void StationKinematics::MeanSpecificForce(double t0_s, double dt_s, int64_t n, Eigen::Vector3d* mean_g,
                                          std::array<double, 6>* mean_products_g2) const {
  // f = a + C c1 + S c2' with a = c0 + centripetal, C = cos, S = sin, c2' = -c2;
  // the mean of f f^T takes the means of C, S, C^2 = (1 + cos 2x)/2,
  // S^2 = (1 - cos 2x)/2 and C S = sin(2x)/2.
  const double a0 = Alpha_rad(t0_s), d = w_tab_rad_s_ * dt_s;
  const auto m1 = MeanCosSin(a0, d, n), m2 = MeanCosSin(2 * a0, 2 * d, n);
  const Eigen::Vector3d a = gravity_.c0 + centripetal_RA_g_, c = gravity_.c1, s = -gravity_.c2;
  *mean_g = a + m1[0] * c + m1[1] * s;
  const double cc = 0.5 * (1 + m2[0]), ss = 0.5 * (1 - m2[0]), cs = 0.5 * m2[1];
  const Eigen::Matrix3d M = a * a.transpose() + m1[0] * (a * c.transpose() + c * a.transpose()) +
                            m1[1] * (a * s.transpose() + s * a.transpose()) + cc * c * c.transpose() +
                            ss * s * s.transpose() + cs * (c * s.transpose() + s * c.transpose());
  *mean_products_g2 = {M(0, 0), M(1, 1), M(2, 2), M(0, 1), M(0, 2), M(1, 2)};
}

PlanSpecificForce::PlanSpecificForce(const Plan& plan) {
  for (const Station& st : plan.stations) {
    ids_.push_back(st.id);
    kin_.emplace_back(plan, st);
  }
}

Eigen::Vector3d PlanSpecificForce::operator()(const std::string& id, double t_in_station_s) const {
  for (size_t i = 0; i < ids_.size(); ++i)
    if (ids_[i] == id) {
      const double a = kin_[i].Alpha_rad(t_in_station_s);
      return kin_[i].SpecificForce_RA_g(std::cos(a), std::sin(a));
    }
  // A station the plan does not hold has no known specific force: 1 g up
  // stood in, and the g-terms compensated the wrong gravity silently.
  throw Error("station " + QuotedField(id) +
              " is not one of the plan's stations: its specific force, which the spec's g-terms need, is unknown "
              "(the plan of another session?); nothing written");
}

}  // namespace gyrocal
