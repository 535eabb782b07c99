// The Ferraris method (procedure: known_rotations; Ferraris, Grimaldi and
// Parvis, "Procedure for effortless in-field calibration of three-axis rate
// gyros and accelerometers", Sensors and Materials 7(5), 1995): holds with a
// known case axis up, and turns about a known case axis by a known angle.
//
//  1. The accelerometers from the holds: raw = AccelRaw(p, g R u_case), with
//     R = exp(r) the small turn from the case to the accelerometers' frame
//     (12 parameters, 3 equations per hold).
//  2. Each gyro's drift from the holds, as for free rotation.
//  3. Each turn's integrated output S_r (deg, drift taken out) against the
//     turn's vector v_r = theta_r R a_r in the frame: S_ri = w_i . v_r with
//     w_i = a_i / (1 + eps_i). theta_r's size is the plan's, its sense the
//     data's (the sign of S_r along the turn's axis). w_i by weighted least
//     squares over the turns; the weights and the covariance from the
//     integrated white noise (the holds' sample scatter times sqrt(dt T))
//     and the drift's sigma times T.
#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "calib/error.h"
#include "calib/frames.h"
#include "calib/units.h"
#include "estimators/imu_fit_detail.h"
#include "estimators/imu_residuals.h"

namespace gyrocal::imu_detail {

namespace {

struct Segment {
  int64_t begin = -1, end = -1;  // samples [begin, end)
};

// Each plan station's samples: one contiguous run of its name in the log.
std::vector<Segment> StationSegments(const ImuPlan& plan, const ImuSamples& s) {
  if (s.station.empty()) throw Error(s.path, 0, "known_rotations needs a station column naming the holds and turns");
  std::vector<Segment> out(plan.stations.size());
  for (size_t j = 0; j < plan.stations.size(); ++j) {
    const auto it = std::find(s.station_names.begin(), s.station_names.end(), plan.stations[j].id);
    if (it == s.station_names.end())
      throw Error(s.path, 0, "station '" + plan.stations[j].id + "' of the plan is not in the log");
    const int index = static_cast<int>(it - s.station_names.begin());
    Segment& seg = out[j];
    for (int64_t k = 0; k < static_cast<int64_t>(s.size()); ++k) {
      if (s.station[k] != index) continue;
      if (seg.end >= 0 && seg.end != k)
        throw Error(s.path, static_cast<int>(s.line.empty() ? 0 : s.line[k]),
                    "station '" + plan.stations[j].id + "' comes back after another: one run per station");
      if (seg.begin < 0) seg.begin = k;
      seg.end = k + 1;
    }
    if (seg.end - seg.begin < 10) throw Error(s.path, 0, "station '" + plan.stations[j].id + "' has under 10 samples");
  }
  return out;
}

struct HoldsFit {
  AccelTriadFit accel;
  Eigen::Vector3d case_to_frame = Eigen::Vector3d::Zero();  // r, rad
  Eigen::Matrix3d case_to_frame_cov = Eigen::Matrix3d::Zero();
};

Eigen::Matrix3d CaseToFrame(const Eigen::Vector3d& r) {
  const double a = r.norm();
  return a > 0 ? Eigen::AngleAxisd(a, r / a).toRotationMatrix() : Eigen::Matrix3d::Identity();
}

HoldsFit FitHolds(const ImuPlan& plan, const ImuSamples& s, const std::vector<StaticPose>& holds,
                  const std::vector<Eigen::Vector3d>& up_case) {
  HoldsFit out;
  const double k0 = NominalAccelScale(s.acc_unit, plan);
  const double zero = s.acc_unit == AccelUnit::kCounts ? plan.zero_counts : 0.0;
  std::array<double, kAccelParams> p = AccelStart(holds, plan.gravity_m_s2, k0, zero);
  if (!(p[0] > 0 && p[1] > 0 && p[2] > 0)) throw Error(s.path, 0, "the holds do not give the accelerometers a start");
  double r[3] = {0, 0, 0};
  ceres::Problem problem;
  const double unit = (p[0] + p[1] + p[2]) / 3.0;
  for (size_t h = 0; h < holds.size(); ++h)
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<KnownHoldResidual, 3, kAccelParams, 3>(
                                 new KnownHoldResidual{holds[h].acc_mean, up_case[h], plan.gravity_m_s2, unit}),
                             nullptr, p.data(), r);
  ceres::Solver::Summary summary;
  ceres::Solve(SolverOptions(), &problem, &summary);
  Eigen::VectorXd rv;
  const Eigen::MatrixXd J = DenseJacobian(&problem, &rv);
  const int dof = static_cast<int>(rv.size()) - kAccelParams - 3;
  const Eigen::MatrixXd cov = rv.squaredNorm() / std::max(1, dof) * std::pow(OneSigmaT(dof), 2) *
                              (J.transpose() * J).ldlt().solve(Eigen::MatrixXd::Identity(J.cols(), J.cols()));
  out.accel.p = p, out.accel.nominal_scale = k0, out.accel.dof = dof;
  out.accel.covariance = cov.topLeftCorner<kAccelParams, kAccelParams>();
  out.accel.rms_m_s2 = std::sqrt(rv.squaredNorm() / static_cast<double>(rv.size()));
  out.case_to_frame = Eigen::Vector3d(r[0], r[1], r[2]);
  out.case_to_frame_cov = cov.bottomRightCorner<3, 3>();
  return out;
}

// Each gyro's white noise per sample (deg/h) from the holds' successive
// differences, pooled.
Eigen::Vector3d SampleNoise_deg_h(const ImuSamples& s, const std::vector<StaticPose>& holds, double per_deg_h) {
  Eigen::Vector3d out;
  for (int i = 0; i < 3; ++i) {
    std::vector<double> d;
    for (const StaticPose& h : holds)
      for (int64_t k = h.begin + 1; k < h.end; ++k) d.push_back(std::abs(s.rate[i][k] - s.rate[i][k - 1]) / per_deg_h);
    std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
    out(i) = 1.4826 * d[d.size() / 2] / std::sqrt(2.0);
  }
  return out;
}

struct TurnData {
  Eigen::Vector3d S_deg = Eigen::Vector3d::Zero();  // each gyro's integrated output, drift out
  double T_s = 0, dt_s = 0;
  Eigen::Vector3d v_deg = Eigen::Vector3d::Zero();  // the turn in the frame, signed
};

TurnData IntegrateTurn(const ImuSamples& s, const Segment& seg, const ImuCalibration& outputs_terms) {
  TurnData t;
  auto offset = [&](int64_t k) {
    const Eigen::Vector3d f = AccelForce_m_s2(outputs_terms.accel.data(), Eigen::Vector3d(s.acc[0][k], s.acc[1][k], s.acc[2][k]));
    return Eigen::Vector3d(GyroDrift_deg_h(outputs_terms, f));
  };
  Eigen::Vector3d prev = Eigen::Vector3d(s.rate[0][seg.begin], s.rate[1][seg.begin], s.rate[2][seg.begin]) /
                             outputs_terms.gyro_per_deg_h - offset(seg.begin);
  for (int64_t k = seg.begin; k + 1 < seg.end; ++k) {
    const Eigen::Vector3d next =
        Eigen::Vector3d(s.rate[0][k + 1], s.rate[1][k + 1], s.rate[2][k + 1]) / outputs_terms.gyro_per_deg_h -
        offset(k + 1);
    t.S_deg += 0.5 * (prev + next) * (s.t_s[k + 1] - s.t_s[k]) / units::kSecondsPerHour;
    prev = next;
  }
  t.T_s = s.t_s[seg.end - 1] - s.t_s[seg.begin];
  t.dt_s = t.T_s / static_cast<double>(seg.end - seg.begin - 1);
  return t;
}

// (eps_K ppm, theta_x rad, theta_y rad) of gyro i from w_i = a_i / (1 + eps).
Eigen::Vector3d GyroOfW(int i, const Eigen::Vector3d& w) {
  const double scale = 1.0 / w.norm();  // 1 + eps
  const Eigen::Vector3d a = w * scale;
  const std::array<int, 3> c = GyroCaseAxes(i);
  const Eigen::Vector3d a_RA(a(c[0]), a(c[1]), a(c[2]));
  return Eigen::Vector3d(1e6 * (scale - 1.0), std::atan2(-a_RA(1), a_RA(2)), std::asin(std::clamp(a_RA(0), -1.0, 1.0)));
}

// Stage 2 over the holds at the current gyro parameters g (output terms).
std::array<DriftFit, 3> HoldDrifts(const ImuPlan& plan, const ImuSamples& s, const std::vector<StaticPose>& holds,
                                   const std::vector<Eigen::Vector3d>& up_U, const double* g, double per_deg_h,
                                   const ImuFitOptions& options) {
  std::array<DriftFit, 3> out;
  const double vertical_deg_h = EarthRate_L_deg_h(plan.latitude_deg)(2);
  const int n = static_cast<int>(holds.size());
  for (int i = 0; i < 3; ++i) {
    Eigen::MatrixXd X(n, 4);
    Eigen::VectorXd y(n);
    const Eigen::Vector3d a = GyroInputAxis_U(i, g + 3 * i + 1);
    for (int h = 0; h < n; ++h) {
      const ModelConditions c = GyroConditions(i, up_U[h] * plan.gravity_m_s2);
      X.row(h) << 1.0, c.f_g(0), c.f_g(1), c.f_g(2);
      y(h) = holds[h].rate_mean(i) / per_deg_h - vertical_deg_h * a.dot(up_U[h]) / units::OnePlusPpm(g[3 * i]);
    }
    out[i] = FitGyroDrift(X, y, plan.g_sensitivity != GSensitivity::kNone && n >= 6, options.select_terms);
  }
  (void)s;
  return out;
}

struct TurnsFit {
  std::array<double, kGyroParams> g{};
  Eigen::Matrix<double, kGyroParams, kGyroParams> covariance = Eigen::Matrix<double, kGyroParams, kGyroParams>::Zero();
  std::vector<double> misfit_mrad;
};

// Stage 3: w_i by weighted least squares over the turns, then (eps, theta)
// and their covariance through the Jacobian of GyroOfW.
TurnsFit FitTurns(const std::vector<TurnData>& turns, const Eigen::Vector3d& white_deg_h,
                  const std::array<DriftFit, 3>& drift) {
  TurnsFit out;
  Eigen::Matrix3d W;
  for (int i = 0; i < 3; ++i) {
    Eigen::Matrix3d N = Eigen::Matrix3d::Zero();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    std::vector<double> var(turns.size());
    for (size_t r = 0; r < turns.size(); ++r) {
      const TurnData& t = turns[r];
      // The turn's offset is one more draw of what a hold shows: the fit's
      // sigma and a hold's scatter about it (flicker, the Earth's part).
      const double offset_sigma = std::hypot(drift[i].terms[0].sigma.value_or(0.0), drift[i].scatter_deg_h);
      var[r] = (std::pow(white_deg_h(i), 2) * t.dt_s * t.T_s + std::pow(offset_sigma * t.T_s, 2)) /
               std::pow(units::kSecondsPerHour, 2);
      N += t.v_deg * t.v_deg.transpose() / var[r];
      b += t.v_deg * t.S_deg(i) / var[r];
    }
    const Eigen::Matrix3d Ninv = N.inverse();
    const Eigen::Vector3d w = Ninv * b;
    W.row(i) = w.transpose();
    double chi2 = 0;
    for (size_t r = 0; r < turns.size(); ++r) chi2 += std::pow(turns[r].S_deg(i) - w.dot(turns[r].v_deg), 2) / var[r];
    const int dof = static_cast<int>(turns.size()) - 3;
    const Eigen::Matrix3d cov_w = Ninv * (dof > 0 ? std::max(1.0, chi2 / dof) : 1.0);
    const Eigen::Vector3d p = GyroOfW(i, w);
    Eigen::Matrix3d J;
    for (int k = 0; k < 3; ++k) {
      const double h = 1e-7 * std::max(1e-3, std::abs(w(k)));
      Eigen::Vector3d up = w, down = w;
      up(k) += h, down(k) -= h;
      J.col(k) = (GyroOfW(i, up) - GyroOfW(i, down)) / (2 * h);
    }
    for (int k = 0; k < 3; ++k) out.g[3 * i + k] = p(k);
    out.covariance.block<3, 3>(3 * i, 3 * i) = J * cov_w * J.transpose();
  }
  for (const TurnData& t : turns) out.misfit_mrad.push_back(units::DegToRad(1e3 * (t.S_deg - W * t.v_deg).norm()));
  return out;
}

// The turns' vectors in the frame: the plan's size, the sense the data show
// (the integrated output along the turn's axis).
void SignTurns(const ImuPlan& plan, const std::vector<int>& turn_stations, const Eigen::Matrix3d& R,
               std::vector<TurnData>* turns) {
  for (size_t r = 0; r < turns->size(); ++r) {
    const ImuStation& st = plan.stations[turn_stations[r]];
    const Eigen::Vector3d axis = R * st.axis_case;
    const double sense = (*turns)[r].S_deg.dot(axis) < 0 ? -1.0 : 1.0;
    (*turns)[r].v_deg = sense * st.angle_deg * axis;
  }
}

// Each turn's integrated output at nominal scale (the drift out) against
// the plan: its size within kTurnAngleTolerance of the plan's angle (a plan
// of 180 deg for a full turn would halve every gyro's scale), and mostly in
// the gyro of the turn's axis (the case axes lie within a few mrad of the
// frame's).
constexpr double kTurnAngleTolerance = 0.05;
constexpr double kTurnOnAxis = 0.9;  // |S| along the turn's gyro over |S|: 26 deg
int CaseAxisIndex(const Eigen::Vector3d& axis) {
  int j = 0;
  axis.cwiseAbs().maxCoeff(&j);
  return j;
}

void CheckTurnAngles(const ImuPlan& plan, const std::string& path, const std::vector<int>& turn_stations,
                     const std::vector<TurnData>& turns) {
  for (size_t r = 0; r < turns.size(); ++r) {
    const ImuStation& st = plan.stations[turn_stations[r]];
    const double angle = turns[r].S_deg.norm(), ratio = angle / st.angle_deg;
    if (std::abs(ratio - 1.0) <= kTurnAngleTolerance) continue;
    throw Error(path, 0,
                "turn " + st.id + ": the gyros integrate " + Fmt("%.1f deg", angle) +
                    " (at their nominal scale, the drift taken out), the plan's angle_deg is " +
                    Fmt("%g", st.angle_deg) + " (" + Fmt("%.3g", ratio) + " times it; " +
                    Fmt("%g%%", 100 * kTurnAngleTolerance) + " allowed): the plan's angle wrong, the turn " +
                    "stopped short or made more than once, or the rate column's unit or the plan's nominal " +
                    "wrong; nothing written");
  }
}

void CheckTurnAxes(const ImuPlan& plan, const std::string& path, const std::vector<int>& turn_stations,
                   const std::vector<TurnData>& turns) {
  Eigen::Matrix3d F = Eigen::Matrix3d::Zero();  // F(i, c): a turn about case axis c shows in gyro column i
  std::string shows, first_off;
  for (size_t r = 0; r < turns.size(); ++r) {
    const ImuStation& st = plan.stations[turn_stations[r]];
    const int c = CaseAxisIndex(st.axis_case);
    int i = 0;
    turns[r].S_deg.cwiseAbs().maxCoeff(&i);
    F(i, c) = 1.0;
    const std::string text = "turn " + st.id + " (about " + kUnitAxisNames[c] + ") shows in gyro " +
                             kTriadAxisNames[i] + " (" + Fmt("%.1f", std::abs(turns[r].S_deg(i))) + " of its " +
                             Fmt("%.1f deg", turns[r].S_deg.norm()) + ")";
    shows += (shows.empty() ? "" : ", ") + text;
    if (first_off.empty() && !(std::abs(turns[r].S_deg(c)) >= kTurnOnAxis * turns[r].S_deg.norm())) first_off = text;
  }
  if (first_off.empty()) return;
  // Every axis's turns in one gyro each, a different one: the columns' order.
  if ((F * F.transpose()).isIdentity() && !F.isIdentity())
    throw Error(path, 0, DescribeColumnFault(F, "gyro") + ": " + shows + "; nothing written");
  throw Error(path, 0,
              first_off + ", not mostly in the gyro of its axis: the turn made about another axis than the plan's, "
                          "or the gyro columns in another order; nothing written");
}

// Each hold's gravity, from the accelerometers' start (the ellipsoid through
// the holds, which knows no direction), against its mount, before the fit
// that assumes it. A fault of the accelerometer columns moves every hold
// alike and is named as such; else the first hold that disagrees.
constexpr double kHoldCos = 0.9;  // 26 deg: the case lies within a few mrad of the frame
void CheckHolds(const ImuPlan& plan, const ImuSamples& s, const std::vector<StaticPose>& holds,
                const std::vector<Eigen::Vector3d>& up_case, const std::vector<std::string>& ids) {
  const double zero = s.acc_unit == AccelUnit::kCounts ? plan.zero_counts : 0.0;
  const std::array<double, kAccelParams> p =
      AccelStart(holds, plan.gravity_m_s2, NominalAccelScale(s.acc_unit, plan), zero);
  if (!(p[0] > 0 && p[1] > 0 && p[2] > 0)) return;  // FitHolds names it
  std::vector<Eigen::Vector3d> up;
  for (const StaticPose& h : holds) up.push_back(AccelForce_m_s2(p.data(), h.acc_mean).normalized());
  auto measured = [&](size_t h) {
    const Eigen::Vector3d& u = up[h];
    return "the accelerometers measure up along " + AxisName(u) + " (" + Fmt("%+.3f", u(0)) + ", " +
           Fmt("%+.3f", u(1)) + ", " + Fmt("%+.3f", u(2)) + ")";
  };
  for (const Eigen::Matrix3d& M : SignedPermutations()) {
    bool all = true;
    for (size_t h = 0; h < holds.size() && all; ++h) all = (M * up_case[h]).dot(up[h]) > kHoldCos;
    if (!all) continue;
    if (M.isIdentity()) return;
    size_t h = 0;
    while ((up_case[h] - M * up_case[h]).norm() < 1e-9) ++h;  // a hold the fault moved
    throw Error(s.path, 0,
                DescribeColumnFault(M, "accelerometer") + ": every hold's gravity matches its mount only so (hold " +
                    ids[h] + ", mount " + AxisName(up_case[h]) + " up: " + measured(h) + "); nothing written");
  }
  for (size_t h = 0; h < holds.size(); ++h) {
    const double cos = up_case[h].dot(up[h]);
    if (cos > kHoldCos) continue;
    throw Error(s.path, 0,
                "hold " + ids[h] + ": its mount " + AxisName(up_case[h]) + " up, but " + measured(h) + ", " +
                    Fmt("%.0f deg", units::RadToDeg(std::acos(std::clamp(cos, -1.0, 1.0)))) +
                    " from the mount: the log's station names and the plan's mounts disagree, or the unit was held "
                    "another way; nothing written");
  }
}

// A clipped turn is integrated short, a clipped hold's mean is wrong; with
// three turns for three axes and six holds, none can be left out.
void CheckSaturation(const ImuPlan& plan, const ImuSamples& s) {
  std::vector<std::string> labels(s.size());
  for (size_t k = 0; k < s.size(); ++k)
    if (s.station[k] >= 0) labels[k] = s.station_names[s.station[k]];
  for (const SaturationRun& r : ImuSaturation(s, labels)) {
    const auto st = std::find_if(plan.stations.begin(), plan.stations.end(),
                                 [&](const ImuStation& x) { return x.id == r.label; });
    if (st == plan.stations.end()) continue;  // samples the fit does not use
    if (st->rotation && r.column.rfind("rate_", 0) != 0) continue;  // a turn's accelerometers are not used
    throw Error(s.path, 0,
                ClipNote(r) + (st->rotation ? ": the turn was faster than the gyros' range and is integrated short; "
                                              "turn more slowly"
                                            : ": the hold's mean is clipped") +
                    "; nothing written");
  }
}

void KnownRotationNotes(const ImuPlan& plan, const HoldsFit& hf, const std::vector<int>& turn_stations,
                        int hand_moves, ImuFit* fit) {
  auto& n = fit->notes;
  n.push_back("known rotations (the Ferraris method): " + std::to_string(fit->poses.size()) + " holds, " +
              std::to_string(fit->rotations.size()) + " turns; the accelerometers fit the holds' known directions to " +
              Fmt("%.2e m/s^2 rms", fit->accel.rms_m_s2));
  std::string senses;
  for (size_t r = 0; r < fit->rotations.size(); ++r)
    senses += (r ? ", " : "") + plan.stations[turn_stations[r]].id + " " + Fmt("%+.0f deg", fit->rotations[r].angle_deg);
  n.push_back("each turn's sense from the data (the plan gives its size): " + senses +
              (hand_moves > 0 ? "; each gyro's sign checked against the accelerometers by the " +
                                    std::to_string(hand_moves) + " hand moves between holds"
                              : "; no hand move between holds is logged, so a gyro counting the other way cannot be "
                                "told from a turn made the other way about the vertical"));
  const Eigen::Vector3d r = 1e3 * hf.case_to_frame;
  n.push_back("the case axes lie " + Fmt("%.2f", r.norm()) + " mrad from the accelerometers' frame (rotation vector " +
              Fmt("%.2f", r(0)) + ", " + Fmt("%.2f", r(1)) + ", " + Fmt("%.2f", r(2)) + " mrad)");
  n.push_back("gravity " + Fmt("%.5f m/s^2", plan.gravity_m_s2) + " (" + plan.gravity_source + ")");
  n.push_back("not determined without a table's temperatures and rates (held at 0): the temperature terms, asymmetry "
              "and nonlinearity of the scale factors");
}

struct KnownSession {
  std::vector<StaticPose> holds;
  std::vector<Eigen::Vector3d> up_case;
  std::vector<Segment> turns;
  std::vector<int> turn_stations;
  std::vector<std::string> hold_ids;
  std::vector<int> hold_stations;
};

KnownSession SplitStations(const ImuPlan& plan, const ImuSamples& s) {
  KnownSession k;
  const std::vector<Segment> segs = StationSegments(plan, s);
  for (size_t j = 0; j < segs.size(); ++j) {
    const Segment& g = segs[j];
    if (plan.stations[j].rotation) {
      k.turns.push_back(g), k.turn_stations.push_back(static_cast<int>(j));
      continue;
    }
    const int64_t trim = (g.end - g.begin) / 10;  // the hold's settling ends
    k.holds.push_back(PoseOf(s, g.begin + trim, g.end - trim));
    k.up_case.push_back(plan.stations[j].up_case);
    k.hold_ids.push_back(plan.stations[j].id);
    k.hold_stations.push_back(static_cast<int>(j));
  }
  if (k.holds.size() < 5)
    throw Error(plan.path, 0, "known_rotations needs 5 holds or more (the accelerometers' 12 unknowns), the plan has " +
                                  std::to_string(k.holds.size()));
  Eigen::Matrix3d span = Eigen::Matrix3d::Zero();
  for (int j : k.turn_stations) span += plan.stations[j].axis_case * plan.stations[j].axis_case.transpose();
  if (k.turns.size() < 3 || span.determinant() < 1e-6)
    throw Error(plan.path, 0, "known_rotations needs turns about each of X, Y and Z");
  return k;
}

// A turn's rate at its label's ends may be this share of its peak: a turn
// labelled from still to still starts and ends at the drift.
constexpr double kTurnEndShare = 0.05;

// |rate| (data unit) averaged over samples [from, to).
double MeanRateNorm(const ImuSamples& s, int64_t from, int64_t to) {
  double sum = 0;
  for (int64_t k = from; k < to; ++k) sum += std::hypot(s.rate[0][k], s.rate[1][k], s.rate[2][k]);
  return to > from ? sum / static_cast<double>(to - from) : 0.0;
}

// Each turn whole: its label from still to still (a label cut while the
// unit still turned at 10 deg/s integrated 7 884 ppm into eps_K), and no
// gap inside (a turn cannot be integrated across one; a frozen stream's
// rows are one). With three turns for three axes none can be left out.
void CheckTurnsWhole(const ImuPlan& plan, const ImuSamples& s, const KnownSession& k) {
  const double dt_s = MedianInterval_s(s.t_s);
  const double per_deg_s = NominalGyroScalePerDegH(s.rate_unit, plan) * units::kSecondsPerHour;
  for (size_t r = 0; r < k.turns.size(); ++r) {
    const Segment& g = k.turns[r];
    const std::string& id = plan.stations[k.turn_stations[r]].id;
    for (int64_t j = g.begin; j + 1 < g.end; ++j)
      if (s.t_s[j + 1] - s.t_s[j] > kGapSteps * dt_s)
        throw Error(s.path, static_cast<int>(s.line.empty() ? 0 : s.line[j + 1]),
                    "turn " + id + ": a gap of " + Fmt("%.3f s", s.t_s[j + 1] - s.t_s[j]) + " at " +
                        Fmt("%.2f s", s.t_s[j]) + ": a turn cannot be integrated across it; log the turn again; "
                        "nothing written");
    double peak = 0;
    for (int64_t j = g.begin; j < g.end; ++j)
      peak = std::max(peak, std::hypot(s.rate[0][j], s.rate[1][j], s.rate[2][j]));
    const int64_t n = std::min<int64_t>(5, (g.end - g.begin) / 4);
    const double first = MeanRateNorm(s, g.begin, g.begin + n), last = MeanRateNorm(s, g.end - n, g.end);
    const double end = std::max(first, last);
    if (!(end > kTurnEndShare * peak)) continue;
    throw Error(s.path, 0,
                "turn " + id + ": its label " + (last >= first ? "ends" : "starts") + " while the gyros turn at " +
                    Fmt("%.3g deg/s", end / per_deg_s) + " (its peak " + Fmt("%.3g deg/s", peak / per_deg_s) +
                    ", at the nominal scale): the turn's label cut while the unit turned, so its angle is "
                    "integrated short; label each turn from still to still; nothing written");
  }
}

// Which consecutive holds a hand move alone joins: adjacent stations of the
// plan (no turn between) and no gap in the log between them (a log of the
// stations' rows alone has no move to integrate).
std::vector<char> HandMoves(const ImuPlan& plan, const ImuSamples& s, const KnownSession& k) {
  const double longest_step_s = 10.0 / plan.sample_rate_hz;
  std::vector<char> moves;
  for (size_t m = 0; m + 1 < k.holds.size(); ++m) {
    bool joined = k.hold_stations[m + 1] == k.hold_stations[m] + 1;
    for (int64_t j = k.holds[m].end - 1; joined && j < k.holds[m + 1].begin; ++j)
      joined = s.t_s[j + 1] - s.t_s[j] <= longest_step_s;
    moves.push_back(joined);
  }
  return moves;
}

}  // namespace

ImuFit FitKnownRotations(const ImuPlan& plan, const ImuSamples& s, const ImuFitOptions& options) {
  const KnownSession ks = SplitStations(plan, s);
  CheckSaturation(plan, s);
  CheckTurnsWhole(plan, s, ks);
  CheckHolds(plan, s, ks.holds, ks.up_case, ks.hold_ids);
  const HoldsFit hf = FitHolds(plan, s, ks.holds, ks.up_case);
  CheckAccelScale(s.path, hf.accel);  // a column in g read as counts: 1.6e10 ppm, exit 0
  const std::vector<char> moves = HandMoves(plan, s, ks);
  CheckSignsByHandMoves(plan, s, ks.holds, moves, hf.accel);
  ImuFit fit;
  fit.gravity_m_s2 = plan.gravity_m_s2, fit.accel = hf.accel, fit.poses = ks.holds;
  ImuCalibration& cal = fit.calibration;
  cal.acc_unit = s.acc_unit, cal.rate_unit = s.rate_unit, cal.accel = hf.accel.p;
  cal.gyro_per_deg_h = NominalGyroScalePerDegH(s.rate_unit, plan);
  size_t longest = 0;
  for (size_t h = 0; h < ks.holds.size(); ++h)
    if (ks.holds[h].samples() > ks.holds[longest].samples()) longest = h;
  std::vector<std::string> density_warnings;
  cal.acc_noise_density_m_s2_rt_hz = AccelNoiseDensity(s, ks.holds[longest], hf.accel, &density_warnings);
  std::vector<Eigen::Vector3d> up_U;
  for (const StaticPose& h : ks.holds) up_U.push_back(AccelForce_m_s2(cal.accel.data(), h.acc_mean).normalized());
  const Eigen::Vector3d white = SampleNoise_deg_h(s, ks.holds, cal.gyro_per_deg_h);
  std::array<DriftFit, 3> drift;
  TurnsFit tf;
  for (int pass = 0; pass < 2; ++pass) {  // the drift at the fitted scale and axes the second time
    drift = HoldDrifts(plan, s, ks.holds, up_U, tf.g.data(), cal.gyro_per_deg_h, options);
    ImuCalibration outputs_terms = cal;
    for (int i = 0; i < 3; ++i) outputs_terms.gyro_drift[i] = DriftBlock(drift[i]);
    std::vector<TurnData> turns;
    for (const Segment& g : ks.turns) turns.push_back(IntegrateTurn(s, g, outputs_terms));
    if (pass == 0) {
      CheckTurnAngles(plan, s.path, ks.turn_stations, turns);
      CheckTurnAxes(plan, s.path, ks.turn_stations, turns);
    }
    SignTurns(plan, ks.turn_stations, CaseToFrame(hf.case_to_frame), &turns);
    tf = FitTurns(turns, white, drift);
    for (size_t r = 0; r < turns.size() && pass == 1; ++r) {
      ImuRotation rot;
      rot.from_pose = static_cast<int>(r), rot.to_pose = static_cast<int>(r);
      rot.t_begin_s = s.t_s[ks.turns[r].begin], rot.t_end_s = s.t_s[ks.turns[r].end - 1];
      rot.angle_deg = turns[r].v_deg.dot(CaseToFrame(hf.case_to_frame) * plan.stations[ks.turn_stations[r]].axis_case);
      rot.misfit_mrad = tf.misfit_mrad[r];
      fit.rotations.push_back(rot);
    }
  }
  cal.gyro = tf.g;
  fit.gyro_covariance = tf.covariance;
  for (int i = 0; i < 3; ++i) {
    cal.gyro_drift[i] = DriftBlock(drift[i]);
    for (double& d : cal.gyro_drift[i]) d *= units::OnePlusPpm(cal.gyro[3 * i]);
  }
  std::vector<std::string> noise_warnings;
  for (int i = 0; i < 3; ++i)
    fit.gyros.axes[i] = WithInitialNoise(GyroSpecOf(i, plan, fit, drift[i]), s, ks.holds[longest], i,
                                         cal.gyro_per_deg_h, &noise_warnings, "the longest hold");
  DeriveTriadTerms(&fit.gyros);
  KnownRotationNotes(plan, hf, ks.turn_stations, static_cast<int>(std::count(moves.begin(), moves.end(), 1)), &fit);
  for (const std::string& w : noise_warnings) Warn(&fit, w);
  for (const std::string& w : density_warnings) Warn(&fit, w);
  return fit;
}

}  // namespace gyrocal::imu_detail
