// frames.h: the local-level frame L (x east, y north, z up), named
// directions, mounts and the table rotation.
//
// Frames are written target-first: C_L_RA maps RA coordinates to L, so
// omega_L = C_L_RA * omega_RA.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>

namespace gyrocal {

// A direction name from a plan (up, down, east, west, north, south) as a unit
// vector in L, or nullopt for an unknown name.
std::optional<Eigen::Vector3d> DirectionInL(const std::string& name);

// The case axes a mount can name.
enum class CaseAxis { kIRX = 0, kIRY = 1, kIRA = 2 };
std::optional<CaseAxis> CaseAxisFromName(const std::string& name);
const char* CaseAxisName(CaseAxis axis);

// C_L_RA at table angle 0 from two named case axes and their directions in L;
// the third axis follows the right-hand rule (IRX x IRY = IRA). Returns
// nullopt and fills *why when the two axes are the same or the directions are
// not perpendicular.
std::optional<Eigen::Matrix3d> MountRotation(CaseAxis axis1, const Eigen::Vector3d& dir1_L,
                                             CaseAxis axis2, const Eigen::Vector3d& dir2_L,
                                             std::string* why);

// Rotation by angle_rad about unit axis u (right-handed).
Eigen::Matrix3d AxisAngle(const Eigen::Vector3d& u, double angle_rad);

// Earth rate in L (east, north, up) at the site latitude, deg/h and rad/s:
// its north part is [1], its vertical part [2].
Eigen::Vector3d EarthRate_L_deg_h(double latitude_deg);
Eigen::Vector3d EarthRate_L_rad_s(double latitude_deg);

}  // namespace gyrocal
