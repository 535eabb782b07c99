#include "calib/plausibility.h"

#include <Eigen/LU>
#include <Eigen/QR>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "calib/error.h"
#include "calib/triad.h"
#include "calib/units.h"

namespace gyrocal {

namespace {

constexpr double kMinReference_deg_h = 3600.0;  // 1 deg/s: a bias cannot blur the ratio
constexpr double kTolerance = 0.05;  // eps_K under 1%, bias over 1 deg/s under 3%
// The Earth-rate gain test of a static plan: at least 4 degrees of freedom
// (a t of 4 dof lies below -6 in 0.2% of sound runs, and the gain must also
// be off by a factor of 4 or more: a unit, never a scale-factor error).
constexpr int kMinEarthGainDof = 4;
constexpr double kEarthGainSigmas = 6.0;
constexpr double kEarthGainOff = 4.0;

struct Suspect {
  double factor;
  const char* hint;
};

// The factors a mislabelled column gives, and what each one suggests.
const Suspect kSuspects[] = {
    {3600.0, "deg/h and deg/s mixed up: a rate_deg_s column holding deg/h? (unit)"},
    {1.0 / 3600.0, "deg/s and deg/h mixed up: a rate_deg_h column holding deg/s? (unit)"},
    {180.0 / units::kPi, "rad/s and deg/s mixed up: a rate_deg_s column holding rad/s, or rate_rad_s holding deg/s? (unit)"},
    {units::kPi / 180.0, "deg/s and rad/s mixed up: a rate_rad_s column holding deg/s, or rate_deg_s holding rad/s? (unit)"},
    {180.0 / units::kPi * 3600.0, "rad/s and deg/h mixed up? (unit)"},
    {units::kPi / 180.0 / 3600.0, "deg/h and rad/s mixed up? (unit)"},
    {60.0, "per-minute and per-second (or per-hour and per-minute) units mixed up? (unit)"},
    {1.0 / 60.0, "per-second and per-minute (or per-minute and per-hour) units mixed up? (unit)"},
    {-1.0, "opposite sign: a gyro or table counting the other way? negate that column (sign)"},
};

}  // namespace

std::vector<StationRatio> OutputToReferenceRatios(const std::vector<Bin>& bins) {
  std::vector<StationRatio> out;
  std::vector<double> samples;
  for (const Bin& b : bins) {
    if (out.empty() || out.back().station != b.station) {
      out.push_back({b.station, 0, 0, 0});
      samples.push_back(0);
    }
    // Sample-weighted sums; divided below.
    out.back().reference_deg_h += b.omega_RA_deg_h(2) * b.samples;
    out.back().output_deg_h += b.mean_output_deg_h * b.samples;
    samples.back() += b.samples;
  }
  std::vector<StationRatio> rated;
  for (size_t i = 0; i < out.size(); ++i) {
    StationRatio r = out[i];
    if (!(samples[i] > 0)) continue;
    r.reference_deg_h /= samples[i];
    r.output_deg_h /= samples[i];
    if (std::abs(r.reference_deg_h) < kMinReference_deg_h) continue;
    r.ratio = r.output_deg_h / r.reference_deg_h;
    rated.push_back(r);
  }
  return rated;
}

// The suspect factor nearest the ratio (in log, and of the same sign), when
// it lies within the tolerance; 57.3 and 60 are 5% apart, so nearest wins.
const Suspect* NearestSuspect(double ratio) {
  const Suspect* best = nullptr;
  double best_distance = std::log1p(kTolerance);
  for (const Suspect& s : kSuspects) {
    if ((ratio > 0) != (s.factor > 0)) continue;
    const double distance = std::abs(std::log(ratio / s.factor));
    if (distance < best_distance) {
      best_distance = distance;
      best = &s;
    }
  }
  return best;
}

std::string UnitSlipClause(const std::vector<double>& observed_deg_s, const std::vector<double>& planned_deg_s) {
  constexpr double kStill_deg_s = 1e-3;  // a plateau of the table at rest says nothing of a unit
  int moving = 0, best = 0;
  const Suspect* best_suspect = nullptr;
  for (const double x : observed_deg_s) moving += std::abs(x) > kStill_deg_s;
  for (const Suspect& s : kSuspects) {
    if (s.factor < 0) continue;  // the sign checks name a reversed rate
    int hits = 0;
    for (const double x : observed_deg_s) {
      bool hit = false;
      for (const double e : planned_deg_s)
        hit = hit || (std::abs(x) > kStill_deg_s && e != 0 && x / e > 0 &&
                      std::abs(std::log(x / (s.factor * e))) < std::log1p(kTolerance));
      hits += hit;
    }
    if (hits > best) best = hits, best_suspect = &s;
  }
  if (!best_suspect || best < 2 || 2 * best < moving) return "";
  return "; " + std::to_string(best) + " of the " + std::to_string(moving) + " moving plateaus are " +
         MessageNumber(best_suspect->factor) + " times a plan's rate: " + best_suspect->hint;
}

// Every rate station's output a common factor of at least 2 (or at most
// 1/2) off its reference: no gyro's scale-factor error is that large, so the
// output is in another unit (mV, counts, a scaled rate). Returns the factor.
std::optional<double> CommonFactor(const std::vector<StationRatio>& ratios) {
  if (ratios.empty()) return std::nullopt;
  std::vector<double> r;
  for (const StationRatio& s : ratios) r.push_back(s.ratio);
  std::sort(r.begin(), r.end());
  const double median = r[r.size() / 2];
  if (!(median > 0) || std::abs(std::log(median)) < std::log(2.0)) return std::nullopt;
  for (double x : r)
    if (std::abs(std::log(x / median)) > std::log1p(kTolerance)) return std::nullopt;
  return median;
}

std::string GyroOf(const Plan& plan) {
  return plan.triad_axis >= 0 ? std::string("gyro ") + kTriadAxisNames[plan.triad_axis] + ": " : "";
}

// A static plan's only reference is the Earth rate: each station's mean
// output regressed on the Earth rate's share along IRA, with a bias and the
// three g-terms beside it (gravity moves with the positions too), gives the
// output's gain on the Earth rate, its sigma from the stations' own scatter
// about the fit (coloured noise and a misfit widen it). The g-terms only
// where the plan's model has them. Near 1 for a sound gyro; none where the
// plan cannot tell it (too few stations, the Earth rate's share not moving,
// or moving with gravity alone).
struct EarthGain {
  double gain = 0, sigma = 0;
  int stations = 0;
};
std::optional<EarthGain> EarthRateGain(const std::vector<Bin>& bins, bool g_terms) {
  std::vector<Eigen::Matrix<double, 6, 1>> stations;  // sample-weighted means: output, omega_IRA, f (3), weight
  std::vector<int> ids;
  for (const Bin& b : bins) {
    if (ids.empty() || ids.back() != b.station) {
      ids.push_back(b.station);
      stations.push_back(Eigen::Matrix<double, 6, 1>::Zero());
    }
    Eigen::Matrix<double, 6, 1> row;
    row << b.mean_output_deg_h, b.omega_RA_deg_h(2), b.f_RA_g(0), b.f_RA_g(1), b.f_RA_g(2), 1.0;
    stations.back() += static_cast<double>(b.samples) * row;
  }
  const int n = static_cast<int>(stations.size()), p = g_terms ? 5 : 2;
  if (n - p < kMinEarthGainDof) return std::nullopt;
  Eigen::MatrixXd X(n, p);
  Eigen::VectorXd y(n);
  for (int i = 0; i < n; ++i) {
    const Eigen::Matrix<double, 6, 1> m = stations[i] / stations[i](5);
    y(i) = m(0);
    X(i, 0) = 1.0, X(i, 1) = m(1);
    if (g_terms) X(i, 2) = m(2), X(i, 3) = m(3), X(i, 4) = m(4);
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(X);
  if (qr.rank() < p) return std::nullopt;  // the Earth rate's share moves with gravity: g-terms would take it
  const Eigen::VectorXd beta = qr.solve(y);
  const double s2 = (y - X * beta).squaredNorm() / (n - p);
  const Eigen::MatrixXd cov = s2 * (X.transpose() * X).inverse();
  return EarthGain{beta(1), std::sqrt(cov(1, 1)), n};
}

// A static plan's output that does not follow the Earth rate (a gain far
// from 1, beyond its own sigma): the output is in another unit. The fit
// would hide it in misalignments of radians and not converge.
void CheckEarthRateGain(const Plan& plan, const std::vector<Bin>& bins, const std::string& data_path) {
  const std::optional<EarthGain> g = EarthRateGain(bins, plan.g_sensitivity != GSensitivity::kNone);
  if (!g || !(std::abs(g->gain - 1.0) > kEarthGainSigmas * g->sigma)) return;
  if (g->gain > 1.0 / kEarthGainOff && g->gain < kEarthGainOff) return;  // a slip is a factor, not a shade
  const Suspect* s = NearestSuspect(g->gain);
  const std::string hint = s ? s->hint
                             : g->gain < 0 ? "the output falls where the Earth rate along the input axis rises: a "
                                             "negated column? (sign)"
                             : g->gain < 1 ? "the output is smaller than a rate in its column's unit: deg/s under a "
                                             "deg/h header, or counts or mV? (unit)"
                                           : "the output is larger than a rate in its column's unit: deg/h under a "
                                             "deg/s header, or counts or mV? (unit)";
  char text[200];
  std::snprintf(text, sizeof text, "the output follows the Earth rate with a gain of %.3g +/- %.2g, not 1 (%d stations "
                "of the plan's static positions)", g->gain, g->sigma, g->stations);
  throw Error(data_path, 0, GyroOf(plan) + text + ": " + hint + "; nothing written");
}

void CheckOutputScale(const Plan& plan, const std::vector<Bin>& bins, const std::string& data_path) {
  const std::vector<StationRatio> ratios = OutputToReferenceRatios(bins);
  if (ratios.empty()) CheckEarthRateGain(plan, bins, data_path);
  for (const StationRatio& r : ratios) {
    const Suspect* s = NearestSuspect(r.ratio);
    if (!s) continue;
    const std::string how = s->factor < 0   ? "has the opposite sign of"
                            : s->factor > 1 ? "is " + MessageNumber(s->factor) + "x larger than"
                                            : "is " + MessageNumber(1.0 / s->factor) + "x smaller than";
    throw Error(data_path, 0,
                GyroOf(plan) + "station " + plan.stations[r.station].id + ": the output (mean " +
                    MessageNumber(r.output_deg_h) + " deg/h) " + how + " the reference rate about the input axis (" + MessageNumber(r.reference_deg_h) +
                    " deg/h): " + s->hint + "; nothing written");
  }
  if (const std::optional<double> factor = CommonFactor(ratios))
    throw Error(data_path, 0,
                GyroOf(plan) + "at every rate station the output is " + MessageNumber(*factor) +
                    " times the reference rate about the input axis (station " + plan.stations[ratios[0].station].id +
                    ": mean " + MessageNumber(ratios[0].output_deg_h) + " deg/h against " +
                    MessageNumber(ratios[0].reference_deg_h) +
                    " deg/h): the output column is in another unit (mV or counts? scale it on import with --scale "
                    "rate=K:UNIT) (unit); nothing written");
}

std::optional<int> ImplausibleParameter(const std::array<double, kParams.size()>& values,
                                        const std::array<bool, kParams.size()>& determined, Grade grade,
                                        const std::array<double, kParams.size()>* sigmas) {
  for (size_t k = 0; k < kParams.size(); ++k) {
    const double slack = sigmas ? kImplausibleSigmas * (*sigmas)[k] : 0.0;
    if (determined[k] && !(std::abs(values[k]) - slack <= PlausibleAbs(static_cast<int>(k), grade)))
      return static_cast<int>(k);
  }
  return std::nullopt;
}

// A fitted value no real gyro has: the data's unit or sign is wrong (or the
// plan does not match the data), though the model fits.
std::optional<int> ImplausibleSpecParameter(const Spec& spec, Grade grade) {
  std::array<double, kParams.size()> values{}, sigmas{};
  std::array<bool, kParams.size()> determined{};
  for (size_t k = 0; k < kParams.size(); ++k) {
    values[k] = spec.parameters[k].value;
    determined[k] = !spec.parameters[k].undetermined && spec.parameters[k].sigma.has_value();
    sigmas[k] = determined[k] ? *spec.parameters[k].sigma : 0.0;
  }
  return ImplausibleParameter(values, determined, grade, &sigmas);
}

void RefuseImplausibleSpec(const Spec& spec, Grade grade, const std::string& data_path, const std::string& who,
                           int triad_axis) {
  const std::optional<int> k = ImplausibleSpecParameter(spec, grade);
  if (!k) return;
  std::array<double, kParams.size()> values{}, sigmas{};
  for (size_t j = 0; j < kParams.size(); ++j) {
    values[j] = spec.parameters[j].value;
    sigmas[j] = spec.parameters[j].sigma.value_or(0.0);
  }
  // For the scale factor, the ratio of output to input it stands for (a
  // unit mistake shows as 60, 3600, 57.3 or their inverses, a sign as -1).
  char ratio[200] = "";
  if (*k == ParamIndex("eps_K_ppm") && units::OnePlusPpm(values[*k]) != 0.0)
    std::snprintf(ratio, sizeof ratio, " (the output is %.4g times the input)", 1.0 / units::OnePlusPpm(values[*k]));
  // An input axis a quarter turn off: the column is another gyro's, or the
  // plan's mounts name the faces wrong (no gyro is built 90 deg askew).
  if (kParams[*k].block == Block::kMisalignment &&
      std::abs(std::abs(values[*k]) - 1e3 * units::kPi / 2) < 0.15 * 1e3 * units::kPi / 2)
    std::snprintf(ratio, sizeof ratio, " (%.0f deg: the column follows another axis: two gyros' columns swapped, "
                  "or the plan's mounts naming the faces wrong?)", values[*k] * 1e-3 * 180 / units::kPi);
  const std::string key =
      triad_axis >= 0 ? std::string(kTriadAxisNames[triad_axis]) + "." + TriadKey(triad_axis, *k) : kParams[*k].key;
  char text[640];
  std::snprintf(text, sizeof text,
                "the fit gives %s = %.6g +/- %.2g %s%s, outside its plausible range for a %s gyro (|value| <= %g %s) by "
                "more than 3 sigma: a unit "
                "or sign mistake in the data, or data that does not match the plan? (a gyro of a lower grade: set "
                "the plan's grade: navigation, tactical, industrial or consumer) nothing written",
                key.c_str(), values[*k], sigmas[*k], kParams[*k].unit, ratio, GradeName(grade), PlausibleAbs(*k, grade),
                kParams[*k].unit);
  const std::string lead = who.empty() && triad_axis >= 0 ? "gyro " + std::string(kTriadAxisNames[triad_axis]) + ": " : who;
  throw Error(data_path, 0, lead + text);
}

}  // namespace gyrocal
