#include "estimators/thermal_lag_fit.h"

#include <Eigen/QR>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "calib/simulate.h"
#include "calib/thermal_lag.h"
#include "estimators/fit_checks.h"
#include "estimators/noise_likelihood.h"
#include "estimators/noise_model.h"
#include "estimators/state_space_whitening.h"

namespace gyrocal {

namespace {

// The coarse grid the profile starts from, s: octaves from 15 s to about
// 2 h, and no lag.
constexpr std::array<double, 11> kLagGrid_s = {0, 15, 30, 60, 120, 240, 480, 960, 1920, 3840, 7680};

// The fit's own bin covariance (it rests on the bins' times and scatter,
// not their temperatures, so one serves every lag) and its whitening.
struct Problem {
  const Plan& plan;
  const std::vector<Bin>& chamber_bins;
  const Spec* nominal;
  double T_ref_C, full_scale_deg_h;
  Whitening W;
  Eigen::MatrixXd Whiten(const Eigen::MatrixXd& X) const {
    if (W.structural) return W.structural->Apply(X);
    if (W.diagonal()) return W.inv_sigma.asDiagonal() * X;
    return W.W.triangularView<Eigen::Lower>() * X;
  }
};

Whitening WhiteningFor(const Plan& plan, const std::vector<Bin>& bins, const Spec* nominal,
                       const FitOptions& options) {
  const std::vector<std::string> ids = plan.StationIds();
  std::optional<NoiseTerms> noise = options.noise_model;
  if (!noise && nominal) noise = NoiseOf(*nominal);
  return WhiteningOf(CovarianceOfBins(bins, noise, ids));
}

// chi2 at one lag, minimised over the parameters `ref` determines: one
// Gauss-Newton step from ref's solution (the model is linear in its
// parameters to ppm, so the step lands on the minimum), and the parameters
// there (file units, ref.id.determined's order).
struct ProfilePoint {
  double chi2 = INFINITY;
  Eigen::VectorXd theta;
};
ProfilePoint ProfileAt(const Problem& p, const FitResult& ref, double lag_s) {
  Eigen::VectorXd r;
  Eigen::MatrixXd J;
  RawResidualsAndJacobian(LaggedBins(p.chamber_bins, lag_s), ref, p.T_ref_C, p.full_scale_deg_h, &r, &J);
  const Eigen::VectorXd rw = p.Whiten(r);
  const Eigen::MatrixXd Jw = p.Whiten(J);
  // Columns normalised: file units span many decades.
  const Eigen::VectorXd scale = Jw.colwise().norm().transpose().cwiseMax(1e-300);
  const Eigen::VectorXd step =
      (Jw * scale.cwiseInverse().asDiagonal()).colPivHouseholderQr().solve(rw).cwiseQuotient(scale);
  ProfilePoint out;
  out.chi2 = (rw - Jw * step).squaredNorm();
  out.theta = step;
  for (int a = 0; a < static_cast<int>(ref.id.determined.size()); ++a)
    out.theta(a) += FileValue(ref.blocks, ref.id.determined[a]);
  return out;
}

// Value and slope, at x, and curvature of the parabola through three points.
struct Parabola {
  double slope = 0, curvature = 0;
};
Parabola ParabolaAt(const std::array<double, 3>& x, const std::array<double, 3>& y, double at) {
  const double d01 = (y[1] - y[0]) / (x[1] - x[0]), d12 = (y[2] - y[1]) / (x[2] - x[1]);
  Parabola p;
  p.curvature = 2.0 * (d12 - d01) / (x[2] - x[0]);
  p.slope = d01 + 0.5 * p.curvature * (2 * at - x[0] - x[1]);
  return p;
}

// Three lags about `lag_s`, h apart, none below 0.
std::array<double, 3> StencilAbout(double lag_s, double h) {
  if (lag_s >= h) return {lag_s - h, lag_s, lag_s + h};
  return {lag_s, lag_s + h, lag_s + 2 * h};
}

// The lag of least chi2 and a step of about its sigma: the grid's least,
// then parabolas through three lags about the current one (chi2 is near
// quadratic in the lag there), each step about one sigma once one is known.
struct Minimum {
  double lag_s = 0, step_s = 1, chi2_without_lag = 0;
};
Minimum ProfileMinimum(const Problem& p, const FitResult& ref) {
  std::array<double, kLagGrid_s.size()> chi2{};
  size_t best = 0;
  for (size_t i = 0; i < kLagGrid_s.size(); ++i) {
    chi2[i] = ProfileAt(p, ref, kLagGrid_s[i]).chi2;
    if (chi2[i] < chi2[best]) best = i;
  }
  Minimum m;
  m.chi2_without_lag = chi2[0];
  double x = kLagGrid_s[best], h = std::max(0.3 * x, 0.5 * kLagGrid_s[1]);
  for (int it = 0; it < 20; ++it) {
    const std::array<double, 3> s = StencilAbout(x, h);
    const std::array<double, 3> y = {ProfileAt(p, ref, s[0]).chi2, ProfileAt(p, ref, s[1]).chi2,
                                     ProfileAt(p, ref, s[2]).chi2};
    const Parabola c = ParabolaAt(s, y, x);
    if (!std::isfinite(c.curvature) || !(c.curvature > 0)) break;
    const double sigma = std::sqrt(2.0 / c.curvature);
    // Past the grid's last lag the profile is a valley, not a minimum: a lag
    // of hours lags the temperature into a slow ramp, and bias_Tdot over the
    // lag then stands in for bias_T1 (a clean run walked to 42 h with
    // bias_Tdot 27 deg/h/(degC/min)); the lag stays within the grid.
    const double next =
        std::clamp(x - c.slope / c.curvature, std::max(0.0, s[0] - h), std::min(s[2] + h, kLagGrid_s.back()));
    const bool settled = std::abs(next - x) < 0.01 * sigma;
    x = next;
    h = std::clamp(sigma, 0.5, std::max(2.0, 0.5 * x));
    if (settled) break;
  }
  m.lag_s = x;
  m.step_s = h;
  return m;
}

// The lag's variance (chi2's curvature along the profile, times the fit's
// inflation) and each determined parameter's drift along the profile; the
// joint covariance is the conditional one plus their outer product
// (exact for a model linear near the solution: the Schur complement).
void AddLagToCovariance(const Problem& p, const Minimum& at, FitResult* fit) {
  ThermalLagEstimate lag;
  lag.value_s = at.lag_s;
  lag.chi2_without_lag = at.chi2_without_lag;
  const int m = static_cast<int>(fit->id.determined.size());
  const std::array<double, 3> x = StencilAbout(at.lag_s, at.step_s);
  const std::array<ProfilePoint, 3> f = {ProfileAt(p, *fit, x[0]), ProfileAt(p, *fit, x[1]), ProfileAt(p, *fit, x[2])};
  const Parabola c = ParabolaAt(x, {f[0].chi2, f[1].chi2, f[2].chi2}, at.lag_s);
  lag.covariance_with_params = Eigen::VectorXd::Zero(m);
  if (std::isfinite(c.curvature) && c.curvature > 0) {
    const double var = 2.0 / c.curvature * fit->sigma_scale * fit->sigma_scale;
    Eigen::VectorXd g(m);
    for (int a = 0; a < m; ++a) g(a) = ParabolaAt(x, {f[0].theta(a), f[1].theta(a), f[2].theta(a)}, at.lag_s).slope;
    lag.sigma_s = std::sqrt(var);
    fit->id.covariance += g * g.transpose() * var;
    lag.covariance_with_params = g * var;
    for (int a = 0; a < m; ++a) fit->sigma[fit->id.determined[a]] = std::sqrt(fit->id.covariance(a, a));
  }
  fit->thermal_lag = lag;
}

}  // namespace

// The profile is searched with every optional term estimated, by
// Gauss-Newton steps from a full fit (no solve a lag), and again from a full
// fit at the lag found; the spec's fit at that lag then chooses its terms,
// and its covariance takes the lag's share along the profile of that model.
LagFit FitThermalLag(const Plan& plan, const std::vector<Bin>& chamber_bins, const Spec* nominal, double T_ref_C,
                     double full_scale_deg_h, const FitOptions& options) {
  const Problem p{plan, chamber_bins, nominal, T_ref_C, full_scale_deg_h,
                  WhiteningFor(plan, chamber_bins, nominal, options)};
  FitOptions every_term = options;
  every_term.select_terms = false;
  LagFit out;
  Minimum at;
  for (int pass = 0; pass < 2; ++pass) {
    const FitResult ref =
        FitBins(plan, LaggedBins(chamber_bins, at.lag_s), nominal, T_ref_C, full_scale_deg_h, every_term);
    if (!ref.converged) {
      out.fit = ref;
      return out;
    }
    at = ProfileMinimum(p, ref);
  }
  out.bins = LaggedBins(chamber_bins, at.lag_s);
  out.fit = FitBins(plan, out.bins, nominal, T_ref_C, full_scale_deg_h, options);
  if (!out.fit.converged) return out;
  AddLagToCovariance(p, at, &out.fit);
  return out;
}

namespace {

// Whether any bin's temperature moves (a ramp, or a soak's approach).
bool TemperatureMoves(const std::vector<Bin>& bins) {
  for (const Bin& b : bins)
    if (std::abs(b.dTdt_C_per_min) > 0.01) return true;
  return false;
}

// The share of chi2's station part carried by the stations whose
// temperature moves, and their names.
double RampShare(const Plan& plan, const FitResult& fit, std::string* names) {
  double all = 0, ramps = 0;
  for (const StationResidual& s : fit.stations) {
    const double z2 = s.normalized * s.normalized;
    all += z2;
    const int si = plan.FindStation(s.id);
    if (si >= 0 && plan.stations[si].temp_ramp_C_per_min != 0.0) {
      ramps += z2;
      *names += (names->empty() ? "" : ", ") + s.id;
    }
  }
  return all > 0 ? ramps / all : 0.0;
}

// Whether the log has temp_chamber_C beside temp_C.
bool HasChamberColumn(const std::vector<Bin>& bins) {
  for (const Bin& b : bins)
    if (b.HasChamber()) return true;
  return false;
}

// The fix the diagnosis names. With temp_chamber_C beside temp_C the plan's
// source: chamber is refused (temp_C would be the chamber's twice), so the
// fix is the log's: the gyro's own sensor in temp_C, or one chamber column.
std::string LagFixText(const std::vector<Bin>& bins) {
  if (!HasChamberColumn(bins)) return "set temperature: {source: chamber} in the plan to fit the lag";
  return "temp_chamber_C is the chamber's beside it, so the chamber's thermometer looks logged in both columns: log "
         "the gyro's own temperature sensor in temp_C (the fit then measures the lag from the two columns), or drop "
         "the temp_chamber_C column and set temperature: {source: chamber} in the plan to fit the lag (with both "
         "columns that key is refused)";
}

// -2 l (plain likelihood) of the bins at `lag_s` with the parameters `ref`
// determines, at the better of B and K (those not held) at its best value
// for these residuals: the noise the residual search would look for.
double MinusTwoLogLikelihoodAtLag(const Plan& plan, const std::vector<Bin>& bins, const NoiseTerms& held,
                                  const FitResult& ref, double lag_s, double T_ref_C, double full_scale_deg_h) {
  const std::vector<Bin> lagged = LaggedBins(bins, lag_s);
  Eigen::VectorXd r;
  Eigen::MatrixXd J;
  RawResidualsAndJacobian(lagged, ref, T_ref_C, full_scale_deg_h, &r, &J);
  const std::vector<std::string> ids = plan.StationIds();
  double best = INFINITY;
  for (NoiseIndex term : {kB_deg_h, kK_deg_h_rt_h})
    if (!(held[term] > 0))
      best = std::min(best, CorrelatedTermOfResiduals(lagged, held, term, J, r, ids, false).minus_two_l);
  return best;
}

}  // namespace

LagDiagnosis DiagnoseThermalLag(const Plan& plan, const std::vector<Bin>& bins, const FitResult& fit,
                                const Spec* nominal, double T_ref_C, double full_scale_deg_h,
                                const FitOptions& options) {
  LagDiagnosis d;
  d.chi2 = fit.chi2;
  d.dof = fit.dof;
  if (plan.temperature_source != TemperatureSource::kSensor || !TemperatureMoves(bins)) return d;
  const LagFit lagged = FitThermalLag(plan, bins, nominal, T_ref_C, full_scale_deg_h, options);
  if (!lagged.fit.converged || !lagged.fit.thermal_lag) return d;
  d.lag_s = lagged.fit.thermal_lag->value_s;
  d.lag_sigma_s = lagged.fit.thermal_lag->sigma_s.value_or(0.0);
  d.chi2_with_lag = lagged.fit.chi2;
  // The gain in units of the lagged fit's own chi2/dof where that exceeds
  // 1: coloured noise inflates every chi2 difference as it inflates chi2.
  const double per_dof = lagged.fit.dof > 0 ? std::max(1.0, lagged.fit.chi2 / lagged.fit.dof) : 1.0;
  // And the lag must explain the misfit: a slow coloured drift the noise
  // model lacks also lowers chi2 with a lag, but leaves it beyond the noise.
  d.fired = d.lag_s > 0 && (fit.chi2 - lagged.fit.chi2) / per_dof >= kLagDiagnosisChi2 &&
            !Chi2BeyondNoise(lagged.fit.chi2, lagged.fit.dof);
  if (!d.fired) return d;
  // Against the correlated noise the residual search would carry, too: a
  // slow drift (a random walk, flicker) on the long ramps is partly a lag's
  // shape, and beats white noise alone by far, but not that noise.
  // Both models have the lagged fit's parameters, each its own best B or
  // K; plain likelihoods, since REML's log det (J' S^-1 J) moves with the
  // lag (a long one shrinks the ramps' temperature span) and favours long
  // lags.
  // With a nominal its noise terms are the model: nothing is searched.
  if (const std::optional<NoiseTerms> held =
          nominal ? std::nullopt : HeldForResidualSearch(bins, plan.sample_rate_hz, options.noise_model)) {
    d.chi2_gain_correlated =
        MinusTwoLogLikelihoodAtLag(plan, bins, *held, lagged.fit, 0.0, T_ref_C, full_scale_deg_h) -
        MinusTwoLogLikelihoodAtLag(plan, bins, *held, lagged.fit, d.lag_s, T_ref_C, full_scale_deg_h);
    d.fired = *d.chi2_gain_correlated >= kLagDiagnosisChi2;
  }
  if (!d.fired) return d;
  std::string ramps;
  const double share = RampShare(plan, fit, &ramps);
  char where[400] = "";
  if (!ramps.empty())
    std::snprintf(where, sizeof where, "; the ramps %s carry %.0f%% of the stations' misfit", ramps.c_str(),
                  100 * share);
  char text[1200];
  std::snprintf(text, sizeof text,
                "temp_C looks like the chamber's temperature%s, not the gyro's: with the gyro's temperature lagging "
                "temp_C by %.0f +/- %.0f s the fit's chi2 falls by %.1f (chi2/dof %.2f to %.2f: five sigma of a "
                "likelihood ratio)%s; %s, or give --accept-misfit to write this spec anyway",
                HasChamberColumn(bins) ? " too" : "", d.lag_s, d.lag_sigma_s, fit.chi2 - lagged.fit.chi2,
                fit.dof > 0 ? fit.chi2 / fit.dof : 0.0, lagged.fit.dof > 0 ? lagged.fit.chi2 / lagged.fit.dof : 0.0,
                where, LagFixText(bins).c_str());
  d.message = text;
  return d;
}

}  // namespace gyrocal
