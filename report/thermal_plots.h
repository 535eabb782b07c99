// thermal_plots.h: the spec sheet's thermal plots: bias and scale-factor
// error against temperature (the fitted curve, its 2-sigma band from the
// covariance, the stations' points) and the stations' residuals against
// temperature and against the temperature rate.
#pragma once

#include <string>
#include <vector>

#include "calib/spec.h"

namespace gyrocal {

// The per-station residuals of a one-run fit; none in a nominal spec, nor for
// several runs (whose residuals differ run to run).
const std::vector<StationFitRow>& FittedStations(const Spec& spec);

// A station's 1-sigma: its residual over its normalized residual (0 when
// the residual is exactly 0, as in noise-free data).
double StationSigma_deg_h(const StationFitRow& st);

// Bias against temperature: the static stations' measured bias (the
// fitted model's steady bias curve at the station's temperature plus its
// residual: the g- and rate-parts of the model taken out), the fitted curve
// D_F + D_T1 dT + D_T2 dT^2 and its 2-sigma band (calib/thermal.h).
std::string BiasTemperaturePlot(const Spec& spec);
// Scale-factor error against temperature: the rate-table stations'
// eps_K (the fitted eps_K0 + eps_K_T1 dT at the station's temperature, less
// its residual over its input in ppm: a positive residual is a larger
// output, a smaller eps_K), the curve and its 2-sigma band.
std::string ScaleFactorTemperaturePlot(const Spec& spec);
// Each station's residual (measured - model, deg/h, 1-sigma bars) against
// its mean temperature, and against its mean temperature rate (degC/min).
std::string ResidualTemperaturePlot(const Spec& spec);
std::string ResidualTemperatureRatePlot(const Spec& spec);

// The spec's thermal hysteresis (its `thermal_hysteresis` section) as a
// table: heating minus cooling at equal temperature, D_Tdot's part and
// what is beyond the model, each rounded to its sigma; "" without it.
// Throws nlohmann::json::exception on a section of the wrong shape.
std::string ThermalHysteresisHtml(const Spec& spec);

}  // namespace gyrocal
