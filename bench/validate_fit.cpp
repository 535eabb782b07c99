// Validation of the fit's uncertainties (not part of the test run):
//   build/bench/gyrocal_validate_fit [seeds=200] [markov_sigma_deg_h=0]
// Simulates the acceptance campaign with the all-terms gyro over many
// seeds, fits each run, and prints per parameter the mean and standard
// deviation of (estimate - truth) / sigma and the RMS error over the
// Cramer-Rao bound that `plan check` predicts.
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "calib/observations.h"
#include "calib/simulate.h"
#include "calib/units.h"
#include "estimators/fit.h"
#include "io/plan_io.h"
#include "io/spec_io.h"

int main(int argc, char** argv) {
  using namespace gyrocal;
  const int seeds = argc > 1 ? std::atoi(argv[1]) : 200;
  const double markov = argc > 2 ? std::atof(argv[2]) : 0.0;
  const std::string src = GYROCAL_SOURCE_DIR;
  Spec truth = ReadSpec(src + "/data/specs/all_terms_fog.yaml");
  truth.noise[kMarkovSigma_deg_h].value = markov;
  // The nominal a lab would give: the truth's noise terms, the ideal gyro.
  Spec nominal;
  nominal.T_ref_C = truth.T_ref_C;
  nominal.full_scale_deg_s = truth.full_scale_deg_s;
  nominal.noise = truth.noise;
  const Plan plan = ReadPlan(src + "/testplans/acceptance_campaign.yaml");
  const PlanCheck crb = CheckPlan(plan, truth, ObservationOptions{});
  FitOptions all_terms;  // the truth has every term: the estimator itself is checked
  all_terms.select_terms = false;
  std::array<double, kParams.size()> sz{}, sz2{}, se{};
  for (int s = 1; s <= seeds; ++s) {
    SimulateOptions sim;
    sim.seed = 100000 + s;
    const Observations obs = SimulateObservations(truth, plan, sim, ObservationOptions{});
    const FitResult f = FitBins(plan, obs.bins, &nominal, plan.T_ref_C,
                                units::DegSToDegH(FullScaleFor_deg_s(plan, &nominal)), all_terms);
    if (!f.converged) {
      std::fprintf(stderr, "seed %d did not converge\n", s);
      return 1;
    }
    Spec fitted;
    fitted.SetBlocks(f.blocks);
    for (size_t k = 0; k < kParams.size(); ++k) {
      const double err = fitted.parameters[k].value - truth.parameters[k].value;
      const double z = err / *f.sigma[k];
      sz[k] += z;
      sz2[k] += z * z;
      se[k] += err * err;
    }
  }
  std::printf("acceptance campaign, %d seeds, N = 0.6 deg/sqrt(h), Markov sigma %g deg/h T_c 1000 s\n", seeds, markov);
  std::printf("%-27s %10s %10s %12s\n", "parameter", "mean(z)", "sd(z)", "RMS/CRB");
  for (size_t k = 0; k < kParams.size(); ++k) {
    const double m = sz[k] / seeds, sd = std::sqrt(sz2[k] / seeds - m * m);
    std::printf("%-27s %10.3f %10.3f %12.3f\n", kParams[k].key, m, sd,
                crb.sigma[k] ? std::sqrt(se[k] / seeds) / *crb.sigma[k] : NAN);
  }
  return 0;
}
