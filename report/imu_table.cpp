#include "report/imu_table.h"

#include <algorithm>
#include <cstdio>

#include "calib/imu.h"
#include "report/escape.h"
#include "report/fit_summary.h"
#include "report/rounding.h"
#include "report/svg_plot.h"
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
  const bool between = fit.rotations.size() + 1 == fit.poses.size();  // free rotation: a turn after each pose
  std::string out = "== session: " + std::to_string(fit.poses.size()) + (between ? " static poses, " : " holds, ") +
                    std::to_string(fit.rotations.size()) + (between ? " rotations\n" : " turns\n");
  for (size_t p = 0; p < fit.poses.size(); ++p) {
    const StaticPose& s = fit.poses[p];
    const Eigen::Vector3d up = AccelForce_m_s2(fit.calibration.accel.data(), s.acc_mean).normalized();
    std::snprintf(line, sizeof line, "  %s %2zu  %8.1f - %8.1f s  up (%+.3f %+.3f %+.3f)", between ? "pose" : "hold", p + 1, s.t_begin_s,
                  s.t_end_s, up(0), up(1), up(2));
    out += line;
    if (between && p + 1 < fit.poses.size()) {
      const ImuRotation& r = fit.rotations[p];
      std::snprintf(line, sizeof line, "   then a turn of %6.1f deg, misfit %.2f mrad%s", r.angle_deg, r.misfit_mrad,
                    r.left_out ? " (left out)" : "");
      out += line;
    }
    out += "\n";
  }
  for (size_t r = 0; !between && r < fit.rotations.size(); ++r) {
    const ImuRotation& t = fit.rotations[r];
    std::snprintf(line, sizeof line, "  turn %2zu  %8.1f - %8.1f s  %+7.1f deg, misfit %.3f mrad\n", r + 1, t.t_begin_s,
                  t.t_end_s, t.angle_deg, t.misfit_mrad);
    out += line;
  }
  return out;
}

// A parameter's unit: the file's own, or the one its key ends with.
std::string UnitOfKey(const std::string& key, const J& e) {
  return e.contains("unit") ? e["unit"].get<std::string>() : AccelParamUnitOfKey(key);
}

std::string AccelText(const J& acc) {
  std::string out = "== accelerometers (" + acc["frame"].get<std::string>() + ")\n";
  char line[200];
  std::snprintf(line, sizeof line, "%-27s %16s %12s  %s\n", "parameter", "value", "1-sigma", "unit");
  out += line;
  for (const char* axis : {"x", "y", "z"}) {
    const J& p = acc["axes"][axis]["parameters"];
    for (auto it = p.begin(); it != p.end(); ++it)
      out += Row(std::string(axis) + "." + it.key(), it.value(), UnitOfKey(it.key(), it.value()));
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
    out += NoiseLine("the initial still interval", fit.gyros.axes[i].noise);
  }
  out += "== gyro inter-axis angles\n";
  for (auto it = spec["inter_axis_angles_deg"].begin(); it != spec["inter_axis_angles_deg"].end(); ++it)
    out += Row("angle " + it.key(), it.value(), "deg");
  return out;
}

std::string ImuSessionSvg(const ImuFit& fit, const ImuSamples& s) {
  SvgChart chart;
  chart.title = "the session: " + std::to_string(fit.poses.size()) + " poses (shaded), " +
                std::to_string(fit.rotations.size()) + " turns";
  chart.x_label = "time, s";
  chart.y_label = "|rate|, deg/s (nominal scale)";
  SvgSeries rate;
  rate.label = "|rate|", rate.points = false;
  const size_t step = std::max<size_t>(1, s.size() / 4000);
  for (size_t k = 0; k < s.size(); k += step) {
    const std::array<double, 3>& zero = fit.calibration.gyro_zero_counts;
    const Eigen::Vector3d w(s.rate[0][k] - zero[0], s.rate[1][k] - zero[1], s.rate[2][k] - zero[2]);
    rate.x.push_back(s.t_s[k]);
    rate.y.push_back(w.norm() / fit.calibration.gyro_per_deg_h / 3600.0);
  }
  chart.series.push_back(rate);
  for (size_t p = 0; p < fit.poses.size(); ++p)
    chart.bands.push_back({fit.poses[p].t_begin_s, fit.poses[p].t_end_s, std::to_string(p + 1)});
  for (const ImuRotation& r : fit.rotations)
    if (r.left_out) chart.bands.push_back({r.t_begin_s, r.t_end_s, "left out"});
  return chart.Render(1000, 420);
}

namespace {

J ExpectedSigmasOf(const ImuExpectedSigmas& e) {
  const auto axes = [](const std::array<double, 3>& v) {
    J d;
    for (int i = 0; i < 3; ++i) d[kTriadAxisNames[i]] = v[i];
    return d;
  };
  return {{"poses", e.poses},
          {"session_s", e.session_s},
          {"acc_scale_ppm", axes(e.acc_scale_ppm)},
          {"acc_bias_m_s2", axes(e.acc_bias_m_s2)},
          {"acc_angle_mrad", axes(e.acc_angle_mrad)},
          {"gyro_eps_K_ppm", axes(e.gyro_eps_K_ppm)},
          {"gyro_ia_mrad", axes(e.gyro_ia_mrad)},
          {"gyro_bias_deg_h", axes(e.gyro_bias_deg_h)},
          {"gyro_g_deg_h_per_g", axes(e.gyro_g_deg_h_per_g)},
          {"refused", e.refused},
          {"refused_why", e.refused_why}};
}

}  // namespace

J ImuPlanCheckJson(const ImuPlanCheck& check) {
  J by_poses = J::array();
  for (const ImuExpectedSigmas& e : check.by_poses) by_poses.push_back(ExpectedSigmasOf(e));
  return {{"at_plan", ExpectedSigmasOf(check.at_plan)},
          {"by_poses", by_poses},
          {"acc_noise_m_s2", check.acc_noise_m_s2}};
}


std::string ImuPlanCheckTable(const ImuPlanCheck& c, const ImuPlan& plan) {
  const ImuExpectedSigmas& e = c.at_plan;
  char line[240];
  std::string out;
  std::snprintf(line, sizeof line,
                "expected 1-sigma of a session of %d poses of %g s, turns to %g deg/s, %.0f s in all "
                "(rms over sessions simulated from the nominal; the accelerometers' noise %g m/s^2 per sample):\n",
                e.poses, plan.session.pose_s, plan.session.rotation_deg_s, e.session_s, c.acc_noise_m_s2);
  out += line;
  std::snprintf(line, sizeof line, "%-30s %12s %12s %12s\n", "", "x", "y", "z");
  out += line;
  auto row = [&](const char* name, const std::array<double, 3>& v, const char* fmt) {
    char cells[3][32];
    for (int i = 0; i < 3; ++i) std::snprintf(cells[i], sizeof cells[i], fmt, v[i]);
    std::snprintf(line, sizeof line, "%-30s %12s %12s %12s\n", name, cells[0], cells[1], cells[2]);
    out += line;
  };
  row("accelerometer scale, ppm", e.acc_scale_ppm, "%.3g");
  row("accelerometer bias, m/s^2", e.acc_bias_m_s2, "%.2g");
  row("accelerometer angles, mrad", e.acc_angle_mrad, "%.2g");  // y.ia_X, z.ia_X, z.ia_Y
  row("gyro eps_K, ppm", e.gyro_eps_K_ppm, "%.3g");
  row("gyro input axis (each ia), mrad", e.gyro_ia_mrad, "%.2g");
  row("gyro bias, deg/h", e.gyro_bias_deg_h, "%.3g");
  row("gyro g-term along IA, deg/h/g", e.gyro_g_deg_h_per_g, "%.3g");
  if (e.refused)
    out += "  (" + std::to_string(e.refused) + " of the simulated sessions were refused: " + PlainText(e.refused_why) + ")\n";
  out += "by number of poses (the gyros' eps_K and ia, the accelerometers' scale, rms over x, y, z):\n";
  std::snprintf(line, sizeof line, "%8s %10s %14s %12s %16s\n", "poses", "session_s", "gyro eps_K ppm", "gyro ia mrad",
                "acc scale ppm");
  out += line;
  auto mean = [](const std::array<double, 3>& v) { return std::sqrt((v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) / 3); };
  for (const ImuExpectedSigmas& b : c.by_poses) {
    if (b.gyro_eps_K_ppm[0] == 0) {  // the reason whole: a fixed buffer would cut a long one and the line's end
      std::snprintf(line, sizeof line, "%8d %10.0f   refused: ", b.poses, b.session_s);
      out += line + PlainText(b.refused_why) + "\n";
      continue;
    }
    std::snprintf(line, sizeof line, "%8d %10.0f %14.3g %12.2g %16.3g\n", b.poses, b.session_s, mean(b.gyro_eps_K_ppm),
                  mean(b.gyro_ia_mrad), mean(b.acc_scale_ppm));
    out += line;
  }
  return out;
}

}  // namespace gyrocal
