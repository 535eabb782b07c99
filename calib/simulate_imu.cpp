#include "calib/simulate_imu.h"

#include <Eigen/Geometry>
#include <cmath>
#include <memory>

#include "calib/frames.h"
#include "calib/noise.h"
#include "calib/rng.h"
#include "calib/units.h"

namespace gyrocal {

namespace {

using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;

Mat3 ExpMap(const Vec3& v) {
  const double a = v.norm();
  if (a < 1e-300) return Mat3::Identity();
  return Eigen::AngleAxisd(a, v / a).toRotationMatrix();
}

Vec3 LogMap(const Mat3& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

Mat3 RandomRotation(Rng& rng) {
  Eigen::Quaterniond q(rng.Normal(), rng.Normal(), rng.Normal(), rng.Normal());
  return q.normalized().toRotationMatrix();
}

// A pose with body axis `face` (0..5: +X, -X, +Y, -Y, +Z, -Z) tilted up to
// 35 deg from up, at a random heading: the body-to-level rotation.
Mat3 FacePose(int face, Rng& rng) {
  Vec3 up_b = Vec3::Zero();
  up_b(face / 2) = face % 2 ? -1.0 : 1.0;
  const Vec3 tilt(rng.Normal(), rng.Normal(), rng.Normal());
  up_b = (up_b + std::tan(units::DegToRad(35.0 * rng.Uniform())) * tilt.cross(up_b).normalized()).normalized();
  // The rotation taking up_b to level up, then a heading about up.
  const Mat3 R0 = Eigen::Quaterniond::FromTwoVectors(up_b, Vec3::UnitZ()).toRotationMatrix();
  return ExpMap(Vec3(0, 0, 2 * units::kPi * rng.Uniform())) * R0;
}

// A hold with body axis `face` exactly up, at a random heading.
Mat3 LevelFacePose(int face, Rng& rng) {
  Vec3 up_b = Vec3::Zero();
  up_b(face / 2) = face % 2 ? -1.0 : 1.0;
  const Mat3 R0 = Eigen::Quaterniond::FromTwoVectors(up_b, Vec3::UnitZ()).toRotationMatrix();
  return ExpMap(Vec3(0, 0, 2 * units::kPi * rng.Uniform())) * R0;
}

struct Turn {
  double t0 = 0, T = 1;
  Mat3 from;
  Vec3 rotvec_b, wobble_b;  // the turn, and the wobble's peak, body axes
  double skew = 0;
  Mat3 At(double t) const {
    const double s = std::clamp((t - t0) / T, 0.0, 1.0);
    const double w = std::abs(skew) < 1e-9 ? s : std::expm1(skew * s) / std::expm1(skew);
    const double progress = w - std::sin(2 * units::kPi * w) / (2 * units::kPi);
    const double wob = std::pow(std::sin(units::kPi * s), 2);
    return from * ExpMap(progress * rotvec_b) * ExpMap(wob * wobble_b);
  }
};

// The attitude path: still poses and the turns between them.
struct Path {
  std::vector<std::pair<double, Mat3>> still;  // (start time, attitude) of each pose
  std::vector<Turn> turns;                     // turns[k] leaves pose k
  double end_s = 0;
  struct Label {
    double t0, t1;
    std::string name;
  };
  std::vector<Label> labels;  // known_rotations: the stations
  int LabelAt(double t) const {
    for (size_t k = 0; k < labels.size(); ++k)
      if (t >= labels[k].t0 && t <= labels[k].t1) return static_cast<int>(k);
    return -1;
  }
  bool IsStill(double t) const {
    for (const Turn& turn : turns)
      if (t >= turn.t0 && t <= turn.t0 + turn.T) return false;
    return true;
  }
  Mat3 At(double t) const {
    for (size_t k = 0; k < turns.size(); ++k) {
      if (t < turns[k].t0) return still[k].second;
      if (t <= turns[k].t0 + turns[k].T) return turns[k].At(t);
    }
    return still.back().second;
  }
};

// A hand turn from R to `next` starting at t; returns its end.
double AddHandTurn(const ImuSessionOptions& o, Rng& rng, const Mat3& R, const Mat3& next, double t, Path* path) {
  Turn turn;
  turn.t0 = t, turn.from = R;
  turn.rotvec_b = LogMap(R.transpose() * next);
  const double peak = units::DegToRad(o.peak_rate_deg_s) * (0.7 + 0.6 * rng.Uniform());
  turn.T = std::max(0.4, 2.0 * turn.rotvec_b.norm() / peak);
  turn.skew = 3.0 * (rng.Uniform() - 0.5);
  turn.wobble_b = 0.15 * Vec3(rng.Normal(), rng.Normal(), rng.Normal());
  path->turns.push_back(turn);
  path->still.push_back({t + turn.T, next});
  return t + turn.T;
}

// The Ferraris session: six holds, then a full turn about each axis held up.
Path MakeFerrarisPath(const ImuSessionOptions& o, Rng& rng) {
  Path path;
  const char* faces[6] = {"z_up", "z_down", "x_up", "x_down", "y_up", "y_down"};
  const int face_index[6] = {4, 5, 0, 1, 2, 3};
  Mat3 R = LevelFacePose(4, rng);
  path.still.push_back({0.0, R});
  double t = 0;
  for (int h = 0; h < 6; ++h) {
    if (h > 0) {
      const Mat3 next = LevelFacePose(face_index[h], rng);
      t = AddHandTurn(o, rng, R, next, t, &path) + 0.5;
      R = next;
    }
    const double hold = h == 0 ? o.initial_s : o.pose_s;
    path.labels.push_back({t, t + hold, faces[h]});
    t += hold + 0.5;
  }
  const char* rots[3] = {"x_rot", "y_rot", "z_rot"};
  for (int a = 0; a < 3; ++a) {
    const Mat3 next = LevelFacePose(2 * a, rng);
    t = AddHandTurn(o, rng, R, next, t, &path) + 2.0;
    R = next;
    Turn turn;  // about the vertical, which is body axis a
    turn.t0 = t, turn.from = R;
    turn.rotvec_b = Vec3::Unit(a) * (rng.Uniform() < 0.5 ? -2.0 : 2.0) * units::kPi;
    turn.T = 2.0 * turn.rotvec_b.norm() / (units::DegToRad(o.peak_rate_deg_s) * (0.7 + 0.6 * rng.Uniform()));
    turn.skew = 2.0 * (rng.Uniform() - 0.5);
    turn.wobble_b = Vec3::Zero();
    path.turns.push_back(turn);
    path.still.push_back({t + turn.T, R});
    path.labels.push_back({t - 1.0, t + turn.T + 1.0, rots[a]});
    t += turn.T + 2.0;
  }
  path.end_s = t + 1.0;
  return path;
}

Path MakePath(const ImuSessionOptions& o, Rng& rng) {
  Path path;
  double t = 0;
  Mat3 R = FacePose(4, rng);  // the start: Z up
  path.still.push_back({t, R});
  t += o.initial_s;
  for (int p = 1; p < o.poses; ++p) {
    int face = (p + p / 6) % 6;
    if (face == o.skip_face) face = face ^ 1;  // the opposite face instead
    const Mat3 next = p < 30 || o.skip_face >= 0 ? FacePose(face, rng) : RandomRotation(rng);
    Turn turn;
    turn.t0 = t, turn.from = R;
    turn.rotvec_b = LogMap(R.transpose() * next);
    const double peak = units::DegToRad(o.peak_rate_deg_s) * (0.7 + 0.6 * rng.Uniform());
    turn.T = std::max(0.4, 2.0 * turn.rotvec_b.norm() / peak);  // the profile's peak is twice its mean
    turn.skew = 3.0 * (rng.Uniform() - 0.5);
    turn.wobble_b = 0.15 * Vec3(rng.Normal(), rng.Normal(), rng.Normal());
    path.turns.push_back(turn);
    t += turn.T;
    path.still.push_back({t, next});
    t += o.pose_s * (0.7 + 0.6 * rng.Uniform());
    R = next;
  }
  path.end_s = t;
  return path;
}

// The body rate (rad/s) and specific force (m/s^2) at t, body axes, from
// the path by central differences (no integration).
void Motion(const Path& path, const ImuSessionOptions& o, const Vec3& lever_b, double t, Vec3* w_b, Vec3* f_b) {
  const double h = 1e-5, h2 = 1e-3;
  const Mat3 R = path.At(t);
  *w_b = LogMap(path.At(t - h).transpose() * path.At(t + h)) / (2 * h);
  const Vec3 a_L = (path.At(t + h2) * lever_b - 2.0 * R * lever_b + path.At(t - h2) * lever_b) / (h2 * h2);
  *w_b += R.transpose() * EarthRate_L_rad_s(o.latitude_deg);
  *f_b = R.transpose() * (a_L + Vec3(0, 0, o.gravity_m_s2));
}

double GyroOutput_deg_h(const ImuCalibration& c, int i, const Vec3& w_b_rad_s, const Vec3& f_b, double noise_deg_h) {
  const std::array<int, 3> axes = GyroCaseAxes(i);
  const Vec3 w_deg_h = w_b_rad_s * units::RadSToDegH(1.0);
  const Vec3 w_case(w_deg_h(axes[0]), w_deg_h(axes[1]), w_deg_h(axes[2]));
  double sf[kSfSize] = {};
  sf[kEpsK0_ppm] = c.gyro[3 * i];
  const double input = InertialInput_deg_h(InputAxis_RA(&c.gyro[3 * i + 1]), w_case);
  return OutputFromInput_deg_h(sf, c.gyro_drift[i].data(), input, GyroConditions(i, f_b), noise_deg_h);
}

}  // namespace

ImuSamples SimulateImuSession(const ImuTruth& truth, const ImuSessionOptions& o, std::array<double, 3>* mean_drift_deg_h) {
  Rng rng(o.seed);
  const Path path = o.known_rotations ? MakeFerrarisPath(o, rng) : MakePath(o, rng);
  const Vec3 lever_b = o.lever_m * Vec3(rng.Normal(), rng.Normal(), rng.Normal()).normalized();
  NoiseTerms terms;
  terms[kN_deg_rt_h] = truth.gyro_N_deg_rt_h;
  terms[kB_deg_h] = truth.gyro_B_deg_h;
  const auto range = FlickerRange_s(path.end_s);
  std::array<std::unique_ptr<RandomDrift>, 3> drift;
  for (int i = 0; i < 3; ++i)
    drift[i] = std::make_unique<RandomDrift>(terms, o.sample_rate_hz, range[0], range[1], o.seed * 7 + i + 1);
  const ImuCalibration& c = truth.calibration;
  const bool acc_counts = c.acc_unit == AccelUnit::kCounts, rate_counts = c.rate_unit == GyroUnit::kCounts;
  ImuSamples s;
  s.path = "(simulated)", s.acc_unit = c.acc_unit, s.rate_unit = c.rate_unit;
  const double dt = 1.0 / o.sample_rate_hz;
  std::array<double, 3> still_drift{};
  int64_t still = 0;
  for (int64_t k = 0; k * dt < path.end_s; ++k) {
    const double t = k * dt + o.jitter_fraction * dt * std::clamp(rng.Normal(), -3.0, 3.0);
    Vec3 w_b, f_b;
    Motion(path, o, lever_b, t, &w_b, &f_b);
    const Vec3 acc = AccelRaw(c.accel.data(), f_b);
    s.t_s.push_back(t);
    if (o.known_rotations) s.station.push_back(path.LabelAt(t));
    const bool is_still = path.IsStill(t);
    still += is_still;
    for (int i = 0; i < 3; ++i) {
      const double a = acc(i) + truth.acc_noise * rng.Normal();
      const double d = drift[i]->Next_deg_h();
      if (is_still) still_drift[i] += d;
      const double r = GyroOutput_deg_h(c, i, w_b, f_b, d) * c.gyro_per_deg_h;
      s.acc[i].push_back(acc_counts ? std::round(a) : a);
      s.rate[i].push_back(rate_counts ? std::round(r) : r);
    }
  }
  for (const Path::Label& l : path.labels) s.station_names.push_back(l.name);
  if (mean_drift_deg_h)
    for (int i = 0; i < 3; ++i) (*mean_drift_deg_h)[i] = still_drift[i] / static_cast<double>(std::max<int64_t>(1, still));
  return s;
}

}  // namespace gyrocal
