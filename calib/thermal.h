// thermal.h: a spec's fitted temperature curves (bias and scale-factor
// error against temperature) with their 1-sigma from the covariance, and
// the temperature span the fit saw. What the thermal limits judge
// (calib/accept.h) and the sheet draws; the curves themselves are the
// model's (calib/model.h ThermalBias_deg_h, ThermalScaleFactorError_ppm).
#pragma once

#include <Eigen/Core>

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "calib/spec.h"

namespace gyrocal {

enum class ThermalCurveKind { kBias, kScaleFactorError };

struct ThermalCurvePoint {
  double value = 0;             // the curve's unit: deg/h or ppm
  std::optional<double> sigma;  // none: a term without an uncertainty
};

// One curve of a spec. Its terms (bias: bias_deg_h, bias_T1_deg_h_per_C,
// bias_T2_deg_h_per_C2; scale-factor error: eps_K_ppm, eps_K_T1_ppm_per_C)
// enter as follows:
//  - estimated: its value; the sigma of the estimated terms together is
//    sqrt(g' C g), g the curve's gradient (the model evaluated at each
//    term's unit vector: the curve is linear in its terms) and C the spec's
//    covariance; a term the covariance lacks (a hand-written spec) makes
//    their sigmas add linearly, sum |g_k| sigma_k, true for any correlation;
//  - not shown by the data (`not_significant`): the value and sigma of the
//    fit that included it, as every acceptance row takes them; its
//    |g_k| sigma_k adds linearly (its correlations are not in the covariance);
//  - fixed by the user: its value, exactly;
//  - undetermined: the curve is undetermined and `undetermined_term` names it;
//  - without a sigma and without a reason (neither fixed nor tested): in a
//    spec whose other terms have sigmas, or a fitted one, the term was not
//    shown to be tested, and the curve is undetermined too (a missing term
//    is zero only when the spec says its test dropped it); in a nominal spec
//    (no sigma anywhere) the curve is its value, without a sigma.
struct ThermalCurve {
  ThermalCurveKind kind = ThermalCurveKind::kBias;
  double T_ref_C = 25;
  std::string undetermined_term;  // the first term the tests did not determine (empty: none)
  bool held_at_nominal = false;   // that term is held at the nominal's value
  bool untested = false;          // that term has no sigma and no reason to have none
  bool has_sigma = true;          // false: a term has neither a sigma nor a reason to have none
  std::string basis;              // how its terms entered, when not all estimated
  ModelBlocks values;             // each term's value as above, the others 0
  std::vector<int> covariance_terms;  // kParams indices, in covariance order
  Eigen::MatrixXd covariance;
  std::vector<std::pair<int, double>> linear_terms;  // kParams index, sigma: added linearly
  bool Determined() const { return undetermined_term.empty(); }
  ThermalCurvePoint At(double T_C) const;
  const char* Unit() const { return kind == ThermalCurveKind::kBias ? "deg/h" : "ppm"; }
};

// The curve of `kind` of the spec (the parameters of a nominal spec give
// its value, without a sigma).
ThermalCurve ThermalCurveOf(const Spec& spec, ThermalCurveKind kind);

// The temperatures the fit saw, [lowest, highest] degC over its stations'
// bins (each station's `temp_span_C`, or its mean `temp_C` in a spec written
// before it); none without fitted stations.
std::optional<std::array<double, 2>> FitTemperatureSpan_C(const Spec& spec);

}  // namespace gyrocal
