// sensor_lag.h: the gyro's thermal lag measured from two temperature
// columns, the gyro's own sensor (temp_C) and the chamber's
// (temp_chamber_C), logged side by side.
//
// A first-order filter fit of the sensor's bin means on the chamber's bin
// lines, through the filter's one home (LaggedBins, calib/thermal_lag.h):
//
//   T_sensor = Lag(T_chamber, thermal_lag_s) + offset      (bin means)
//
// with the offset the two thermometers' difference (and the gyro's own
// heating). A temperature sensor's residual is not white (the chamber's
// control cycles, a housing that is not one time constant), so the lag's
// sigma is the largest of three: the white-residual one; a sandwich whose
// middle sums the scores' autocovariance over neighbouring bins
// (Newey-West, Bartlett kernel, its width from the residuals' lag-1
// autocorrelation by Andrews' AR(1) rule); and the sandwich of an AR(1) of
// the residuals at that autocorrelation. A lag that does not show against
// none (the optional terms' likelihood-ratio test) is reported undetermined
// with its bounds, and columns that are the same readings without one.
// docs/fit.md "The lag from two temperature columns".
#pragma once

#include <string>
#include <vector>

#include "calib/observations.h"

namespace gyrocal {

// One direction's fit: the response's bin means on the driver's lines.
struct LagFitOfColumns {
  bool determined = false;  // the driver moved enough that chi2 curves along the lag
  double lag_s = 0;
  double sigma_s = 0;        // the largest of the three below
  double white_sigma_s = 0;  // as if the residuals were white
  double newey_west_sigma_s = 0;  // the sandwich of the residuals' autocovariances (Bartlett)
  double ar1_sigma_s = 0;         // the sandwich of an AR(1) of the residuals
  double offset_C = 0, offset_sigma_C = 0;  // response minus the lagged driver
  double residual_rms_C = 0;
  double residual_rho = 0;  // lag-1 autocorrelation of the residuals, bins in time order
  int bandwidth_bins = 0;   // the kernel's reach
  double ssr = 0;           // weighted sum of squared residuals at the lag
  int bins = 0;
  // The two columns differ by no more than a constant (within
  // kSameReadings_C rms at no lag): one thermometer logged twice, whose
  // difference has no noise to scale a lag's sigma by; no lag is told.
  bool same_readings = false;
  // The lag shows against none: determined, not the same readings, and
  // (lag_s / sigma_s)^2 at least kTermTestChi2, the likelihood-ratio test
  // of the optional terms (1% false alarm). Otherwise the lag is reported
  // undetermined, bounded by upper_bound_s (k = 1) and upper_bound_k2_s
  // (k = 2, 95%) where the data give a sigma (not with the same readings).
  bool shown = false;
  double upper_bound_s = 0, upper_bound_k2_s = 0;
  bool bounded() const { return determined && !same_readings && !shown; }
};

// The rms, about their mean, below which two temperature columns are the
// same readings: a thousandth of the finest thermometer's millikelvin
// resolution, far above the rounding of degC written to 1e-9.
inline constexpr double kSameReadings_C = 1e-6;

struct SensorLag {
  LagFitOfColumns forward;  // temp_C on temp_chamber_C: the lag reported
  LagFitOfColumns reverse;  // temp_chamber_C on temp_C: a chamber that lags the sensor
  // The reverse fits better with a lag beyond kChamberLagsZ of its sigma:
  // temp_chamber_C does not lead temp_C (a negative lag, or the columns
  // swapped), which the fit refuses.
  bool chamber_lags_sensor = false;
};

// The reverse lag's z past which the chamber is taken to lag the sensor:
// five sigma, as the lag diagnosis asks of a chamber's log called the
// sensor's (estimators/thermal_lag_fit.h, chi2 lower by 25). At 3.29 sigma
// (one-sided 0.05% were the lag's estimate normal at the boundary) 1 of 200
// gyros without a lag was refused.
inline constexpr double kChamberLagsZ = 5.0;

// The bins with a chamber line (Bin::HasChamber); others are left out.
// Weighted by their samples.
SensorLag MeasureSensorLag(const std::vector<Bin>& bins);

// What the spec's fit.notes say of the measurement.
std::string SensorLagNote(const SensorLag& lag);
// The refusal's text for a chamber that lags the sensor.
std::string ChamberLagsSensorMessage(const SensorLag& lag);

}  // namespace gyrocal
