#include "report/imu_table.h"

#include <cstdio>

#include "report/rounding.h"
#include "report/triad_table.h"

namespace gyrocal {

namespace {

using J = nlohmann::ordered_json;

std::string Row(const std::string& name, const J& e, const std::string& unit) {
  const Rounded r = RoundToSigma(e.value("value", 0.0), e.contains("sigma") ? std::optional<double>(e["sigma"].get<double>())
                                                                            : std::nullopt);
  char line[200];
  std::snprintf(line, sizeof line, "%-27s %16s %12s  %s\n", name.c_str(), r.value.c_str(), r.sigma.c_str(), unit.c_str());
  return line;
}

std::string SessionText(const ImuFit& fit) {
  char line[240];
  std::string out = "== session: " + std::to_string(fit.poses.size()) + " static poses, " +
                    std::to_string(fit.rotations.size()) + " rotations\n";
  for (size_t p = 0; p < fit.poses.size(); ++p) {
    const StaticPose& s = fit.poses[p];
    const Eigen::Vector3d up = AccelForce_m_s2(fit.calibration.accel.data(), s.acc_mean).normalized();
    std::snprintf(line, sizeof line, "  pose %2zu  %8.1f - %8.1f s  up (%+.3f %+.3f %+.3f)", p + 1, s.t_begin_s,
                  s.t_end_s, up(0), up(1), up(2));
    out += line;
    if (p + 1 < fit.poses.size()) {
      const ImuRotation& r = fit.rotations[p];
      std::snprintf(line, sizeof line, "   then a turn of %6.1f deg, misfit %.2f mrad", r.angle_deg, r.misfit_mrad);
      out += line;
    }
    out += "\n";
  }
  return out;
}

std::string AccelText(const J& acc) {
  std::string out = "== accelerometers (" + acc["frame"].get<std::string>() + ")\n";
  char line[200];
  std::snprintf(line, sizeof line, "%-27s %16s %12s\n", "parameter", "value", "1-sigma");
  out += line;
  for (const char* axis : {"x", "y", "z"}) {
    const J& p = acc["axes"][axis]["parameters"];
    for (auto it = p.begin(); it != p.end(); ++it)
      out += Row(std::string(axis) + "." + it.key(), it.value(), it.value().value("unit", ""));
  }
  for (auto it = acc["inter_axis_angles_deg"].begin(); it != acc["inter_axis_angles_deg"].end(); ++it)
    out += Row("angle " + it.key(), it.value(), "deg");
  return out;
}

}  // namespace

std::string ImuTable(const J& spec, const ImuFit& fit) {
  std::string out = SessionText(fit) + AccelText(spec["accelerometer"]);
  for (int i = 0; i < 3; ++i) {
    out += std::string("== gyro ") + kTriadAxisNames[i] + " (input axis " + kUnitAxisNames[i] + ", in the accelerometers' frame)\n";
    const J& sf = spec["axes"][kTriadAxisNames[i]]["scale_factor"];
    out += Row("scale_factor", sf, sf["unit"].get<std::string>());
    out += TriadAxisTable(fit.gyros, i);
  }
  out += "== gyro inter-axis angles\n";
  for (auto it = spec["inter_axis_angles_deg"].begin(); it != spec["inter_axis_angles_deg"].end(); ++it)
    out += Row("angle " + it.key(), it.value(), "deg");
  return out;
}

}  // namespace gyrocal
