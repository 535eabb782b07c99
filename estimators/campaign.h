// campaign.h: a whole calibration campaign fitted in memory. One or several
// runs of one plan (their data already reduced to bins), the noise terms from
// the Allan analysis of the plan's `allan: true` station, and the fitted
// spec made of both. The `fit` command is this plus the files.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "calib/observations.h"
#include "calib/plan.h"
#include "calib/spec.h"
#include "estimators/fit.h"
#include "estimators/fitted_spec.h"

namespace gyrocal {

struct CampaignInputs {
  const Plan* plan = nullptr;
  const Spec* nominal = nullptr;  // optional: start values, held values, noise model
  FitOptions options;
  Provenance provenance;
  int allan_threads = 2;
  // Write the spec even where the fit names a misfit it refuses (a lag
  // that explains the ramps, estimators/thermal_lag_fit.h): it then carries
  // the misfit as a warning.
  bool accept_misfit = false;
  // What the runs were read with: the outlier clip (which the Allan
  // station's analysis uses too) and the exclusions, for the record.
  ObservationOptions observation_options;
};

struct CampaignFit {
  bool converged = false;
  // When a run did not converge: its data path and the solver's report.
  std::string failed_data_path, solver_report;
  std::vector<RunFit> runs;
  CampaignEstimate estimate;
  std::optional<AllanNoise> allan;  // from the first run's longest allan station
  Spec spec;                        // the fitted spec (empty unless converged)
};

// Fits every run (the runs' Allan samples are consumed by the noise
// analysis). Throws Error for input problems.
CampaignFit FitCampaign(const CampaignInputs& in, std::vector<Observations> runs);

}  // namespace gyrocal
