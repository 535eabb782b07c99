#include "report/triad_table.h"

#include <array>
#include <cstdio>

#include "calib/units.h"
#include "calib/triad.h"
#include "report/parameter_table.h"
#include "report/rounding.h"

namespace gyrocal {

std::string TriadAxisTable(const TriadSpec& spec, int axis) {
  // One gyro's table under the gyro's own names, its ia angles (from theta,
  // by the one transform) in theta's places.
  Spec gyro = spec.axes[axis];
  const std::array<Estimate, 2> ia = IaEstimates(gyro);  // ia_<IRX>, ia_<IRY>
  gyro.parameters[ParamIndex("theta_y_mrad")] = ia[0];
  gyro.parameters[ParamIndex("theta_x_mrad")] = ia[1];
  return ParameterTable(gyro, nullptr, ParamKeys{axis});
}

std::string TriadTermsTable(const TriadSpec& spec) {
  std::string out = "== the triad\ninter-axis angles (deg; deviation from 90 deg in mrad):\n";
  const char* pairs[] = {"xy", "xz", "yz"};
  char line[160];
  for (int p = 0; p < 3; ++p) {
    const Estimate& e = spec.inter_axis_angles_deg[p];
    const Rounded r = RoundToSigma(e.value, e.sigma);
    const double dev_mrad = 1e3 * units::DegToRad(e.value - 90.0);
    const Rounded d =
        RoundToSigma(dev_mrad, e.sigma ? std::optional<double>(1e3 * units::DegToRad(*e.sigma)) : std::nullopt);
    std::snprintf(line, sizeof line, "  %s %14s +/- %-10s  (%s +/- %s mrad)\n", pairs[p], r.value.c_str(),
                  r.sigma.empty() ? "-" : r.sigma.c_str(), d.value.c_str(), d.sigma.empty() ? "-" : d.sigma.c_str());
    out += line;
  }
  out += "scale/misalignment matrix (output per input, unit axes):\n";
  for (int i = 0; i < 3; ++i) {
    std::snprintf(line, sizeof line, "  [%.9f %.9f %.9f]\n", spec.scale_misalignment(i, 0), spec.scale_misalignment(i, 1),
                  spec.scale_misalignment(i, 2));
    out += line;
  }
  return out;
}

}  // namespace gyrocal
