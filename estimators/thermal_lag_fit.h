// thermal_lag_fit.h: the gyro's thermal lag behind the chamber, fitted with
// the model's parameters, and the diagnosis of a chamber's temperature
// logged as the sensor's.
//
// The lag moves the temperature every bin is evaluated at (LaggedBins,
// calib/thermal_lag.h), so it is fitted as a profile: the whole fit at each
// lag, the lag where chi2 is least, and the joint covariance from the
// profile's curvature and the parameters' drift along it (docs/fit.md "The
// thermal lag"). The sigmas are never conditional on the lag.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "calib/observations.h"
#include "calib/plan.h"
#include "calib/spec.h"
#include "estimators/fit.h"

namespace gyrocal {

struct LagFit {
  FitResult fit;          // at the fitted lag, thermal_lag set, sigmas joint with it
  std::vector<Bin> bins;  // the bins at the gyro's temperature through that lag
};

// The bins' temperatures are the chamber's. Throws Error as FitBins does;
// fit.converged false when a fit at the lag found did not converge.
LagFit FitThermalLag(const Plan& plan, const std::vector<Bin>& chamber_bins, const Spec* nominal, double T_ref_C,
                     double full_scale_deg_h, const FitOptions& options);

// The threshold of the diagnosis: the lag must lower chi2 by 25 (five sigma
// of a likelihood ratio, as the sign check asks; in units of the lagged
// fit's chi2/dof where that exceeds 1). The 99.9% point of chi2(1), 10.83,
// fired on a Gauss-Markov drift the noise model missed (docs/fit.md).
inline constexpr double kLagDiagnosisChi2 = 25.0;

// When the plan says temp_C is the sensor's and the temperature moves: the
// same bins fitted as a chamber's log, the likelihood-ratio test of the lag.
// Fires when the lag lowers chi2 by kLagDiagnosisChi2 or more and leaves it
// inside the noise's 99.9% point, and, without a nominal, still lowers -2
// log L by kLagDiagnosisChi2 where each model carries the flicker or random
// walk its residuals show best (what the residual search would add after
// the diagnosis, noise_likelihood.h); the message
// names the likely mistake, the lag and the key that fixes it (with
// temp_chamber_C beside temp_C, where that key is refused, the log's fix). Not fired on
// data without temperature changes or with the chamber's source.
struct LagDiagnosis {
  bool fired = false;
  double lag_s = 0, lag_sigma_s = 0, chi2 = 0, chi2_with_lag = 0;
  // That drop of -2 log L against the correlated noise (unset with a
  // nominal, or with B and K both in the noise model).
  std::optional<double> chi2_gain_correlated;
  int dof = 0;
  std::string message;
};
LagDiagnosis DiagnoseThermalLag(const Plan& plan, const std::vector<Bin>& bins, const FitResult& fit,
                                const Spec* nominal, double T_ref_C, double full_scale_deg_h,
                                const FitOptions& options);

}  // namespace gyrocal
