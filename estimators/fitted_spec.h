// fitted_spec.h: one or several runs' fits -> the fitted spec (DESIGN §4).
#pragma once

#include <string>
#include <vector>

#include "calib/observations.h"
#include "calib/spec.h"
#include "estimators/fit.h"
#include "estimators/noise_fit.h"

namespace gyrocal {

struct RunFit {
  Observations observations;  // a chamber's log: its bins at the gyro's temperature through the fitted lag
  FitResult fit;
  std::vector<Bin> chamber_bins;  // a chamber's log: its bins as read (the chamber's temperature)
};

// The noise terms from the Allan analysis of a run's `allan: true` station.
struct AllanNoise {
  std::string station;
  NoiseFitResult fit;
  std::vector<std::string> notes;     // of its analysis (allan_analysis.h): outliers, runs, misfit
  std::vector<std::string> warnings;  // the same analysis' warnings
};

// Several runs of one plan (turn-on to turn-on): the spec's value is the mean
// of the runs' estimates, its 1-sigma the larger of (scatter across runs) /
// sqrt(runs) and the runs' own sigmas combined, sqrt(sum sigma_i^2) / runs;
// the covariance keeps the runs' mean correlation, scaled to those sigmas. A
// parameter undetermined in any run is undetermined. One run is just itself.
struct CampaignEstimate {
  std::array<Estimate, kParams.size()> parameters{};
  std::vector<int> determined;     // kParams indices, order of the covariance
  Eigen::MatrixXd covariance;      // file units
  // Standard deviation across runs (2 or more runs).
  std::optional<double> bias_repeatability_deg_h, eps_K_repeatability_ppm;
};
// Held terms take the value the first run's fit held them at.
CampaignEstimate CombineRuns(const std::vector<RunFit>& runs);

struct Provenance {
  std::string plan_path;
  std::string nominal_path;  // empty when none
  std::string command;
  std::string time_utc;      // ISO 8601, when the fit runs
  std::string test_date;     // given by the user; used when the data carry no absolute time
  std::string lot;           // fit --db D --lot L: the unit's lot, recorded with the spec; empty: none given
};

// The IEEE 952 figures of a run as the spec carries them, with the cos loss
// of the fitted spec's misalignment (none when the tests did not give it).
Ieee952Section Ieee952Of(const Ieee952Figures& figures, const Spec& fitted);

// The fitted spec: parameters, covariance, fit quality, per-station
// residuals, IEEE 952 figures, per-run estimates and provenance. The noise
// section comes from the Allan analysis of the plan's `allan: true` station
// when there is one, else from the nominal spec (marked "not estimated"), else
// it is left undetermined.
Spec MakeFittedSpec(const Plan& plan, const Spec* nominal, const std::vector<RunFit>& runs,
                    const CampaignEstimate& estimate, double full_scale_deg_s, const Provenance& provenance,
                    const FitOptions& options, const AllanNoise* allan = nullptr);

}  // namespace gyrocal
