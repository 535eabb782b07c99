// thermal_hysteresis.h: the bias difference at equal temperature between a
// plan's heating and cooling ramps, with its sigma (docs/fit.md "Thermal
// hysteresis").
#pragma once

#include <string>
#include <vector>

#include "calib/observations.h"
#include "calib/plan.h"

namespace gyrocal {

// With static ramp stations heating (temp_ramp_C_per_min > 0) and cooling
// (< 0), over the temperatures both ramps' bins cover:
//
//   H = mean_heat(d) - mean_cool(d),   d_i = y_i - f_i + D_Tdot dT/dt_i
//
// (sample-weighted means over the bins, y_i the bin's measured mean, f_i the
// fitted model's prediction): each bin's measured bias with the model's
// steady bias curve (and input, g-part) taken out, so bins at different
// temperatures compare as if at one. Its sigma: the bins' noise covariance
// (times the fit's sigma_scale) and the fitted curve's covariance through
// what is left of it when the two ramps' temperatures differ, added in
// quadrature. Beside it, the model's part D_Tdot (rate_heat - rate_cool)
// (2 D_Tdot |dT/dt| for opposite ramps of one speed) and what is beyond the
// model, mean_heat(r) - mean_cool(r) over the residuals r = y - f, with the
// bins' noise alone as its sigma.
struct HysteresisFigure {
  bool ramps = false;       // the plan has static heating and cooling ramps
  bool available = false;   // and they share temperatures: the figure below
  std::string why_not;
  double T_lo_C = 0, T_hi_C = 0;  // the common temperatures
  int heating_bins = 0, cooling_bins = 0;
  double heating_rate_C_per_min = 0, cooling_rate_C_per_min = 0;  // their mean rates
  double measured_deg_h = 0, measured_sigma_deg_h = 0;
  // D_Tdot's part; none when D_Tdot is undetermined (model_note says why).
  bool model_available = false;
  double model_deg_h = 0, model_sigma_deg_h = 0;
  std::string model_note;
  double beyond_model_deg_h = 0, beyond_model_sigma_deg_h = 0;
};

struct BinCovariance;
struct FitResult;
struct RunFit;
struct Spec;
HysteresisFigure HysteresisFromBins(const Plan& plan, const std::vector<Bin>& bins, const BinCovariance& bin_cov,
                                    const FitResult& fit, double T_ref_C, double full_scale_deg_h);

// The spec's `thermal_hysteresis` section (docs/formats.md) from the runs'
// figures (several runs: their mean, sigma sqrt(sum sigma^2) / n), when the
// plan has heating and cooling ramps; and a warning in the fit's notes when
// the part beyond the model exceeds kHysteresisWarnSigmas of its sigma.
inline constexpr double kHysteresisWarnSigmas = 3.29;  // two-sided 0.1% of a normal
void RecordThermalHysteresis(const std::vector<RunFit>& runs, Spec* spec);

}  // namespace gyrocal
