// noise_fit.cpp: the noise fit's entry points (noise_fit.h): the terms
// fitted to an Allan curve and put in file units, the model checked against
// the curve tau by tau, its Allan variance, and the spec's noise section.
// Its pieces: the fitted taus (fitted_taus.h), one set of terms fitted
// (allan_term_fit.h), the choice among sets (term_selector.h) and the
// Annex C read-outs (allan_read_outs.h).
#include "estimators/noise_fit.h"

#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/normal.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "calib/noise.h"
#include "calib/params.h"
#include "calib/spec.h"
#include "estimators/allan_covariance.h"
#include "estimators/allan_read_outs.h"
#include "estimators/allan_term_fit.h"
#include "estimators/fitted_taus.h"
#include "estimators/term_selector.h"

namespace gyrocal {

using noise_fit_detail::AnnexCReadOuts;
using noise_fit_detail::DropFilteredPoints;
using noise_fit_detail::Factors;
using noise_fit_detail::Fit;
using noise_fit_detail::FittedPoints;
using noise_fit_detail::kBCutoff;
using noise_fit_detail::kFilterT;
using noise_fit_detail::kMarkovTc;
using noise_fit_detail::kMarkovVar;
using noise_fit_detail::kPowerTerms;
using noise_fit_detail::ModelAvar;
using noise_fit_detail::SampleInterval_s;
using noise_fit_detail::TermAvar;
using noise_fit_detail::TermSelector;
using noise_fit_detail::TermsOf;
using noise_fit_detail::UpperBounds;

namespace {

// The chosen fit's terms in file units (calib/noise.h), each with its sigma
// and the taus where it is visible (MaxVisibility).
void ToTermEstimates(const Fit& best, const std::vector<AdevPoint>& pts, NoiseFitResult* out) {
  for (int k = 0; k <= kMarkovVar; ++k) {
    if (!best.on[k]) continue;
    Estimate& e = out->terms[k];
    e.undetermined = false;
    e.value = k < kPowerTerms ? TermValueFromAvarCoefficient(static_cast<NoiseIndex>(k), std::exp(best.p[k]))
                              : std::sqrt(std::exp(best.p[kMarkovVar]));
    // The value goes as the square root of the coefficient.
    e.sigma = 0.5 * best.sd[k] * e.value;
    double lo = INFINITY, hi = 0;
    for (const auto& p : pts) {  // where it is visible (MaxVisibility)
      if (TermAvar(best, k, p.tau_s) >= 2 * std::sqrt(2 / p.edf) * ModelAvar(best, p.tau_s)) {
        lo = std::min(lo, p.tau_s);
        hi = std::max(hi, p.tau_s);
      }
    }
    if (hi > 0) e.tau_range_s = std::array<double, 2>{lo, hi};
  }
  if (best.on[kFilterT] && best.on[kN_deg_rt_h]) {
    out->filter_T_s = best.p[kFilterT];
    out->filter_T_sigma = best.sd[kFilterT];
  }
  if (best.on[kBCutoff] && best.on[kB_deg_h]) {
    out->B_cutoff_f0_Hz = std::exp(best.p[kBCutoff]);
    out->B_cutoff_f0_sigma = best.sd[kBCutoff] * *out->B_cutoff_f0_Hz;
  }
  if (best.on[kMarkovVar]) {
    Estimate& t = out->terms[kMarkovTau_s];
    t.undetermined = false;
    t.value = std::exp(best.p[kMarkovTc]);
    t.sigma = best.sd[kMarkovTc] * t.value;
    t.tau_range_s = out->terms[kMarkovSigma_deg_h].tau_range_s;
  }
}

}  // namespace

NoiseFitResult FitNoiseTerms(const std::vector<AdevPoint>& adev, double rate_to_deg_h, const NoiseFitOptions& options) {
  NoiseFitResult out;
  bool model_filter = false;
  std::vector<AdevPoint> pts = FittedPoints(adev, options, &out.excluded_why, &model_filter);
  out.points = static_cast<int>(pts.size());
  if (!pts.empty()) out.fitted_tau_range_s = {pts.front().tau_s, pts.back().tau_s};
  if (pts.size() < 2) return out;
  TermSelector selector(pts, rate_to_deg_h, model_filter);
  Fit best = selector.Choose();
  out.alternative = selector.ChoiceNote(best);
  // Where the filter's mark is fitted, the points past the cut are its to
  // explain: dropping those below the model of the points above them would
  // choose the realizations whose mark looks smallest, and bias N.
  if (options.detect_bandwidth && !options.tau_min_s && !model_filter)
    best = DropFilteredPoints(rate_to_deg_h, model_filter, best, selector.Correlation(), &pts, &out);
  out.chi2 = best.chi2;
  ToTermEstimates(best, pts, &out);
  // The read-outs' sigmas under the chosen model's correlation.
  AnnexCReadOuts(pts, rate_to_deg_h, AvarCorrelation(Factors(pts), SampleInterval_s(pts), TermsOf(best)), &out);
  UpperBounds(pts, rate_to_deg_h, &out);
  return out;
}

namespace {

// The chance, over a whole curve, that a model which is the truth misses one
// of its taus, by the Bonferroni bound below. A tenth of the 1% a run may
// have: a triad's or an IMU's run holds three curves, and the equivalent
// chi-square of an overlapping estimate (matched in mean and variance) is
// thinner in the far tail than the estimate (bench/warning_rates.cpp
// measures the rates per shipped plan, docs/fit.md).
constexpr double kCurveFalseAlarm = 0.001;

// Whether the data's deviation is further from the model's than chance
// allows at one of `taus` points: under the model, edf (data/model)^2 is
// chi-square with the point's edf, and the point is missed when its
// two-sided tail lies below kCurveFalseAlarm / taus (Bonferroni over the
// curve's taus, which are positively correlated). Without an edf (a curve given as a table without
// one), beyond the same normal quantile's multiple of its 68% half-width.
bool MissedAtCurveLevel(double edf, double model, double data, double lo, double hi, int taus) {
  if (!std::isfinite(model) || !(data > 0)) return false;
  if (!(model > 0)) return true;
  const double tail = kCurveFalseAlarm / std::max(1, taus) / 2;
  if (!(edf > 0)) {
    const double k = boost::math::quantile(boost::math::complement(boost::math::normal(), tail));
    return model < data - k * (data - lo) || model > data + k * (hi - data);
  }
  const boost::math::chi_squared chi2(edf);
  const double x = edf * (data / model) * (data / model);
  return boost::math::cdf(chi2, x) < tail || boost::math::cdf(boost::math::complement(chi2, x)) < tail;
}

// The noise type (allan.h's alpha) of the model's largest term at tau: a
// Gauss-Markov term is a random walk well below its correlation time and
// white above it, a ramp is taken as a random walk.
int ModelAlpha(const NoiseFitResult& fit, double tau_s) {
  static constexpr int kAlphaOfTerm[kPowerLawTerms] = {2, 0, -1, -2, -2};  // Q, N, B, K, R
  int alpha = 0;
  double largest = 0;
  for (int k = 0; k < kPowerLawTerms; ++k) {
    const double v = fit.terms[k].undetermined ? 0.0 : TermAvar_deg_h2(fit, k, tau_s);
    if (v > largest) largest = v, alpha = kAlphaOfTerm[k];
  }
  const Estimate& tc = fit.terms[kMarkovTau_s];
  if (!fit.terms[kMarkovSigma_deg_h].undetermined && TermAvar_deg_h2(fit, kMarkovSigma_deg_h, tau_s) > largest)
    alpha = tau_s < tc.value ? -2 : 0;
  return alpha;
}

// The edf a point would have if the model were the truth, where that is
// the fewer: the data's own identification of the type can take a chance
// dip of a white curve for a phase noise and give it ten times the edf; a
// check against the model rests on the model's type.
double EdfUnderModel(const AdevPoint& p, const NoiseFitResult& fit) {
  if (!(p.edf > 0) || p.m < 1 || p.clusters < 1) return p.edf;
  return std::min(p.edf, std::max(1.0, GreenhallEdf(ModelAlpha(fit, p.tau_s), p.m, p.clusters + 2 * p.m)));
}

}  // namespace

NoiseModelCheck CheckNoiseModel(const std::vector<AdevPoint>& adev, double rate_to_deg_h, const NoiseFitResult& fit) {
  NoiseModelCheck c;
  int terms = 0;
  for (const Estimate& e : fit.terms) terms += e.undetermined ? 0 : 1;
  if (fit.points > terms && terms > 0) c.chi2_per_dof = fit.chi2 / (fit.points - terms);
  int fitted_taus = 0;
  for (const AdevPoint& p : adev) fitted_taus += p.tau_s >= fit.fitted_tau_range_s[0] * (1 - 1e-9) ? 1 : 0;
  for (const AdevPoint& p : adev) {
    TauCheck t;
    t.tau_s = p.tau_s;
    t.data_deg_h = p.adev * rate_to_deg_h;
    t.fitted = p.tau_s >= fit.fitted_tau_range_s[0] * (1 - 1e-9);
    // A fitted filter's mark holds past the fitted taus only.
    t.model_deg_h = t.fitted || !fit.filter_T_s ? std::sqrt(ModelAvar_deg_h2(fit, p.tau_s)) : NAN;
    const double lo = p.adev_lo * rate_to_deg_h, hi = p.adev_hi * rate_to_deg_h;
    t.inside = t.model_deg_h >= lo && t.model_deg_h <= hi;
    t.missed = MissedAtCurveLevel(EdfUnderModel(p, fit), t.model_deg_h, t.data_deg_h, lo, hi, fitted_taus);
    // The sensor-filter region is left out of the fit, and out of its check.
    c.outside += t.inside || !t.fitted ? 0 : 1;
    c.missed += t.missed && t.fitted ? 1 : 0;
    c.taus.push_back(t);
  }
  return c;
}

std::string NoiseModelCheck::MissedText() const {
  std::string out;
  char b[96];
  for (const TauCheck& t : taus) {
    if (!t.missed || !t.fitted) continue;
    std::snprintf(b, sizeof b, "%s%.4g s (model/data %.3g)", out.empty() ? "" : ", ", t.tau_s, t.Ratio());
    out += b;
  }
  return out;
}

NoiseTerms DetectedTerms(const NoiseFitResult& fit) {
  NoiseTerms t;
  for (int k = 0; k < kNoiseSize; ++k)
    if (!fit.terms[k].undetermined) t.value[k] = fit.terms[k].value;
  return t;
}

double TermAvar_deg_h2(const NoiseFitResult& fit, int term, double tau) {
  const double avar = TermAvar_deg_h2(DetectedTerms(fit), static_cast<NoiseIndex>(term), tau);
  return term == kB_deg_h && fit.B_cutoff_f0_Hz ? avar * FlickerRolloffShare(*fit.B_cutoff_f0_Hz, tau) : avar;
}

double ModelAvar_deg_h2(const NoiseFitResult& fit, double tau) {
  const NoiseTerms terms = DetectedTerms(fit);
  AvarModelT<double> m;
  for (int k = 0; k < kPowerLawTerms; ++k) m.c[k] = AvarCoefficient(static_cast<NoiseIndex>(k), terms.value[k]);
  m.rolloff = fit.B_cutoff_f0_Hz.has_value();
  m.two_pi_f0 = 2.0 * 3.14159265358979323846 * fit.B_cutoff_f0_Hz.value_or(0.0);
  m.markov = terms[kMarkovSigma_deg_h] > 0 && terms[kMarkovTau_s] > 0;
  m.sigma2 = terms[kMarkovSigma_deg_h] * terms[kMarkovSigma_deg_h], m.tau_c = m.markov ? terms[kMarkovTau_s] : 1.0;
  m.filter = fit.filter_T_s.has_value();
  m.t_f = fit.filter_T_s.value_or(0.0);
  return m.At(tau);
}

std::string FittedRangeText(const NoiseFitResult& fit) {
  char text[96];
  std::snprintf(text, sizeof text, "terms fitted over taus %.4g to %.4g s", fit.fitted_tau_range_s[0],
                fit.fitted_tau_range_s[1]);
  std::string out = text + (fit.excluded_why.empty() ? std::string() : " (" + fit.excluded_why + ")");
  if (fit.filter_T_s) {
    std::snprintf(text, sizeof text, "; the sensor filter's mark on the white term fitted: T_f %.3g s", *fit.filter_T_s);
    out += text;
  }
  return out;
}

std::array<Estimate, kNoiseSize> NoiseTermsWithBounds(const NoiseFitResult& fit) {
  std::array<Estimate, kNoiseSize> terms = fit.terms;
  for (int k = 0; k < kPowerLawTerms; ++k) {
    Estimate& e = terms[k];
    if (!e.undetermined) continue;
    if (k == kB_deg_h) {
      e.upper_bound = fit.B_upper_bound_deg_h, e.upper_bound_k2 = fit.B_upper_bound_k2_deg_h;
    } else {
      e.upper_bound = fit.upper_bounds[k], e.upper_bound_k2 = fit.upper_bounds_k2[k];
    }
  }
  return terms;
}

void ApplyNoiseFit(const NoiseFitResult& fit, const std::string& given_source, Spec* spec) {
  const std::string source = given_source + "; " + FittedRangeText(fit);
  const std::array<Estimate, kNoiseSize> terms = NoiseTermsWithBounds(fit);
  for (int k = 0; k < kNoiseSize; ++k) {
    Estimate e = terms[k];
    e.note = e.undetermined ? "not shown by the data (" + source + ")" : source;
    if (k == kB_deg_h && !e.undetermined && fit.B_cutoff_f0_Hz) {
      char text[200];
      std::snprintf(text, sizeof text,
                    "; the floor's rise fitted as B's roll-off (flicker 1/f below f0, 1/f^2 above): f0 %.3g +- %.2g "
                    "Hz, the floor 0.664 B three quarters reached at %.3g s",
                    *fit.B_cutoff_f0_Hz, fit.B_cutoff_f0_sigma.value_or(0.0), 5.0 / (2 * M_PI * *fit.B_cutoff_f0_Hz));
      e.note += text;
    }
    if (e.undetermined) e.value = 0;
    spec->noise[k] = e;
  }
}

}  // namespace gyrocal
