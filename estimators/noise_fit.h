// noise_fit.h: the Annex C noise terms from an Allan deviation.
//
// sigma^2(tau) = c_Q tau^-2 + c_N tau^-1 + c_B + c_K tau + c_R tau^2 [+ Gauss-Markov]
// is fitted to ln of the Allan variance by generalized least squares: the
// points' errors have standard deviations sqrt(2/edf) (of ln of a
// chi-square variance estimate; its bias -1/edf is taken out) and the
// correlation of overlapping estimates (allan_covariance.h) of the
// best-fitting model's noise mix. The coefficients are fitted as logarithms,
// so they stay positive. Terms are then selected: of every subset whose
// terms are each 2 sigma from zero and visible somewhere (the term's share of
// the variance at a tau exceeds twice the estimate's relative scatter there,
// 2 sqrt(2/edf)), the one of least chi^2 / c + 6.63 (parameters) wins (a term
// must lower chi^2 by the 1% point of chi^2(1); c the overdispersion). A term
// the data does not show gets no value. A Gauss-Markov term (sigma_M, T_c)
// joins subsets of up to three power-law terms, with T_c inside the analysed
// taus. Past a sensor filter's region the filter's mark on the white term is
// fitted with it (NoiseFitResult::filter_T_s).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "calib/params.h"
#include "estimators/allan.h"

namespace gyrocal {

struct NoiseFitResult {
  // Indexed by NoiseIndex, in file units (calib/params.h kNoise): a term the
  // data shows has a value, a sigma and the taus where it is visible
  // (tau_range_s); the others are undetermined.
  std::array<Estimate, kNoiseSize> terms;
  NoiseFitResult() {
    for (Estimate& e : terms) e.undetermined = true;
  }
  double chi2 = 0;
  int points = 0;
  // Annex C slope-line read-outs, as a cross-check: N on the -1/2 line at
  // tau = 1 h, K on the +1/2 line at tau = 3 h, each from one contiguous run
  // of taus whose local slope is within 0.15 of the line's, with its sigma
  // and the run's taus; B = flat minimum / 0.664.
  std::optional<double> N_slope_deg_rt_h, K_slope_deg_h_rt_h;
  std::optional<double> N_slope_sigma, K_slope_sigma;
  std::array<double, 2> N_slope_taus_s{}, K_slope_taus_s{};
  double B_floor_deg_h = 0;
  // How large B can be: the flicker floor 0.664 B lies under the curve at
  // every tau, so B <= (68% upper bound of the lowest point) / 0.664.
  std::optional<double> B_upper_bound_deg_h;
  std::optional<double> B_upper_bound_k2_deg_h;  // the same at coverage k = 2 (AdevUpperAtK)
  // How large each power-law term can be (NoiseIndex Q..R, file units): its
  // Allan variance alone stays under the 68% upper bound of every fitted
  // point, so the bound is the least over the points of the term's value
  // through that bound (for K, the +1/2 line through the upper bounds; for B,
  // the least upper bound / 0.664). The spec gives it an undetermined term.
  std::array<std::optional<double>, 5> upper_bounds{};
  std::array<std::optional<double>, 5> upper_bounds_k2{};  // the same at coverage k = 2
  // The taus the terms were fitted over, and why the shorter ones were left
  // out (empty when none were).
  std::array<double, 2> fitted_tau_range_s{};
  std::string excluded_why;
  // When shorter taus were left out as the sensor filter's, the filter's
  // mark on the white term past them, fitted with it: N's Allan variance
  // there is (60 N)^2 (1/tau - T_f/tau^2) (exact for a moving average over
  // 2 T_f; T_f = 1.5 T_c for a first-order low-pass), with its sigma.
  std::optional<double> filter_T_s, filter_T_sigma;
  // When the bias-instability floor is seen to rise to its level inside the
  // taus, B's cut-off f0 (IEEE 952 Annex C: flicker below f0, none above;
  // calib/noise.h FlickerCutoffShareT), with its sigma. B is the floor's
  // level, 0.664 B at taus well past 1/f0, as without it.
  std::optional<double> B_cutoff_f0_Hz, B_cutoff_f0_sigma;
  // Another set of terms that fits nearly as well (its score within 6.63 of
  // the chosen one's, which has the fewer terms or the better score), as
  // text; empty when none does.
  std::string alternative;
};

// Which short taus the fit leaves out.
//  - By default, the sensor's own bandwidth: when the shortest point lies
//    below the white-noise (-1/2) line through the next three octaves by more
//    than three of its standard deviations and 3%, an internal low-pass filter
//    or decimation is there; the points more than 5% below the line are left
//    out and the filter's mark on the rest is fitted. (Quantization lies
//    above that line: it is a term.)
//  - tau_min_s: the taus below it, instead.
struct NoiseFitOptions {
  std::optional<double> tau_min_s;
  bool detect_bandwidth = true;
};

// adev in the data's rate unit; rate_to_deg_h converts that unit to deg/h.
NoiseFitResult FitNoiseTerms(const std::vector<AdevPoint>& adev, double rate_to_deg_h,
                             const NoiseFitOptions& options = NoiseFitOptions{});

// How the fitted terms meet the data, tau by tau: the model's deviation
// over the data's, and whether it lies inside the point's 68% bounds, or
// misses the data: further from it than chance allows at any of the
// curve's taus, so that a curve its model fits is named in about 0.1% of
// records (the chi-square tail of the point's edf under the model below
// 0.1% over the number of fitted taus).
struct TauCheck {
  double tau_s = 0, data_deg_h = 0, model_deg_h = 0;  // model NaN below the taus a filter's mark was fitted over
  bool inside = true, missed = false;
  bool fitted = true;  // inside the fitted tau range
  double Ratio() const { return data_deg_h > 0 ? model_deg_h / data_deg_h : 0; }
};
struct NoiseModelCheck {
  std::vector<TauCheck> taus;
  int outside = 0, missed = 0;
  std::optional<double> chi2_per_dof;  // of the fit, over its points
  // The taus missed, as text ("0.01 s (model/data 1.4), ..."); empty when none.
  std::string MissedText() const;
};
NoiseModelCheck CheckNoiseModel(const std::vector<AdevPoint>& adev, double rate_to_deg_h, const NoiseFitResult& fit);

// Allan variance (deg/h)^2 of one fitted term (NoiseIndex; the Markov term
// under kMarkovSigma_deg_h) and of the model, at tau: their sum, less the
// sensor filter's mark on the white term (filter_T_s) where one was fitted.
double TermAvar_deg_h2(const NoiseFitResult& fit, int term, double tau_s);
double ModelAvar_deg_h2(const NoiseFitResult& fit, double tau_s);
// The detected terms as values (undetected ones 0).
struct NoiseTerms;
NoiseTerms DetectedTerms(const NoiseFitResult& fit);

// "terms fitted over taus A to B s" and, when shorter taus were left out, why.
std::string FittedRangeText(const NoiseFitResult& fit);

// The fit's terms, each undetermined one with its bounds at k = 1 and 2
// where the curve gives them (B's that of a flat floor, B_upper_bound_deg_h).
std::array<Estimate, kNoiseSize> NoiseTermsWithBounds(const NoiseFitResult& fit);

// The spec's noise section from a fit: detected terms with value, sigma and
// tau range; the others undetermined ("not shown by the data"); every note
// names the source and the fitted tau range.
struct Spec;
void ApplyNoiseFit(const NoiseFitResult& fit, const std::string& source, Spec* spec);

}  // namespace gyrocal
