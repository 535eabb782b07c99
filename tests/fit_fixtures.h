// fit_fixtures.h: simulated campaigns for the fit tests and the validation program.
#pragma once

#include <string>

#include "calib/observations.h"
#include "calib/plan.h"
#include "calib/simulate.h"
#include "calib/spec.h"
#include "estimators/fit.h"
#include "io/spec_io.h"
#include "io/observations_io.h"
#include "pipeline/simulate_files.h"

namespace gyrocal::testing {

// The Table I gyro with every deterministic term non-zero
// (data/specs/all_terms_fog.yaml).
inline Spec AllTermsTruth(const std::string& source_dir) {
  return ReadSpec(source_dir + "/data/specs/all_terms_fog.yaml");
}

// The nominal a lab would give: the noise terms of the truth, the ideal gyro
// for every parameter (so the fit starts from zero).
inline Spec NoiseOnlyNominal(const Spec& truth) {
  Spec n;
  n.T_ref_C = truth.T_ref_C;
  n.full_scale_deg_s = truth.full_scale_deg_s;
  n.noise = truth.noise;
  return n;
}

inline double TrueValue(const Spec& truth, int k) { return truth.parameters[k].value; }

// The fit of every term the plan determines, without the term selection:
// the estimator the mechanics tests check (term selection has its own).
inline FitOptions AllTerms() {
  FitOptions o;
  o.select_terms = false;
  return o;
}

// Reads a data file into bins and fits it with the nominal's noise model.
inline FitResult FitFile(const Plan& plan, const std::string& csv_path, const Spec* nominal,
                         Observations* observations = nullptr, const FitOptions& options = AllTerms()) {
  Observations obs = ReadObservations(plan, csv_path, ObservationOptions{});
  const FitResult f = FitBins(plan, obs.bins, nominal, plan.T_ref_C,
                              units::DegSToDegH(FullScaleFor_deg_s(plan, nominal)), options);
  if (observations) *observations = std::move(obs);
  return f;
}

// The fitted value of a parameter, in file units.
inline double FittedValue(const FitResult& f, const char* key) {
  Spec fitted;
  fitted.SetBlocks(f.blocks);
  return fitted.Param(key).value;
}

// Simulates plan with truth and seed, reads it back into bins, fits.
inline FitResult SimulateAndFit(const Spec& truth, const Plan& plan, uint64_t seed, const Spec* nominal,
                                const std::string& csv_path, bool noise = true) {
  SimulateOptions sim;
  sim.seed = seed;
  sim.noise = noise;
  SimulateToCsv(truth, plan, sim, csv_path, "");
  return FitFile(plan, csv_path, nominal);
}

}  // namespace gyrocal::testing
