#include "calib/frames.h"

#include <Eigen/Geometry>
#include <cmath>

#include "calib/units.h"

namespace gyrocal {

std::optional<Eigen::Vector3d> DirectionInL(const std::string& name) {
  if (name == "east") return Eigen::Vector3d::UnitX();
  if (name == "west") return Eigen::Vector3d(-Eigen::Vector3d::UnitX());
  if (name == "north") return Eigen::Vector3d::UnitY();
  if (name == "south") return Eigen::Vector3d(-Eigen::Vector3d::UnitY());
  if (name == "up") return Eigen::Vector3d::UnitZ();
  if (name == "down") return Eigen::Vector3d(-Eigen::Vector3d::UnitZ());
  return std::nullopt;
}

std::optional<CaseAxis> CaseAxisFromName(const std::string& name) {
  if (name == "IRX") return CaseAxis::kIRX;
  if (name == "IRY") return CaseAxis::kIRY;
  if (name == "IRA") return CaseAxis::kIRA;
  return std::nullopt;
}

const char* CaseAxisName(CaseAxis axis) {
  switch (axis) {
    case CaseAxis::kIRX: return "IRX";
    case CaseAxis::kIRY: return "IRY";
    case CaseAxis::kIRA: return "IRA";
  }
  return "?";
}

std::optional<Eigen::Matrix3d> MountRotation(CaseAxis axis1, const Eigen::Vector3d& dir1_L,
                                             CaseAxis axis2, const Eigen::Vector3d& dir2_L,
                                             std::string* why) {
  if (axis1 == axis2) {
    *why = std::string("mount names ") + CaseAxisName(axis1) + " twice";
    return std::nullopt;
  }
  if (std::abs(dir1_L.dot(dir2_L)) > 1e-12) {
    *why = std::string("mount directions of ") + CaseAxisName(axis1) + " and " +
           CaseAxisName(axis2) + " are not perpendicular";
    return std::nullopt;
  }
  // Columns of C_L_RA are the case axes expressed in L. With (i, j, k) a
  // cyclic permutation of (X, Y, A): e_k = e_i x e_j.
  Eigen::Matrix3d C_L_RA;
  const int i1 = static_cast<int>(axis1), i2 = static_cast<int>(axis2);
  const int i3 = 3 - i1 - i2;
  C_L_RA.col(i1) = dir1_L;
  C_L_RA.col(i2) = dir2_L;
  const bool cyclic = (i2 == (i1 + 1) % 3);  // (i1, i2, i3) is cyclic
  C_L_RA.col(i3) = cyclic ? dir1_L.cross(dir2_L) : dir2_L.cross(dir1_L);
  return C_L_RA;
}

Eigen::Matrix3d AxisAngle(const Eigen::Vector3d& u, double angle_rad) {
  return Eigen::AngleAxisd(angle_rad, u.normalized()).toRotationMatrix();
}

namespace {
// (0, cos lat, sin lat) times the rate in the caller's unit.
Eigen::Vector3d EarthRate_L(double latitude_deg, double rate) {
  const double lat_rad = units::DegToRad(latitude_deg);
  return rate * Eigen::Vector3d(0.0, std::cos(lat_rad), std::sin(lat_rad));
}
}  // namespace

Eigen::Vector3d EarthRate_L_deg_h(double latitude_deg) { return EarthRate_L(latitude_deg, units::kEarthRate_deg_h); }
Eigen::Vector3d EarthRate_L_rad_s(double latitude_deg) { return EarthRate_L(latitude_deg, units::kEarthRate_rad_s); }

}  // namespace gyrocal
