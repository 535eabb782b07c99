// Honesty and efficiency of the fit over many seeds: the normalized errors
// (estimate - truth) / sigma of every estimated parameter, their rms (1 for
// an honest sigma), and the mean sigma over plan check's bound (the
// Cramer-Rao bound of the true model); how often each optional term is kept
// (the false-alarm rate for a gyro without it, the power for one with it,
// beside its true z: value / its all-terms sigma); how often the bins'
// residuals put B or K into the noise model; runs the fit refused (named on
// stderr, left out of the tally).
//
//   gyrocal_fit_honesty SEEDS NOISE NOMINAL [PLAN] [TRUTH]
//     NOISE   white | markov | flicker | flicker-sim | rw
//             (flicker: FFT 1/f noise, tests/independent_noise.h; flicker-sim:
//             the simulator's own sum of Markov processes)
//     NOMINAL 1: the fit gets the true noise terms (--nominal); 0: it does not
//     PLAN    default testplans/acceptance_campaign.yaml
//     TRUTH   default data/specs/table1_fog.yaml (no optional terms)
//     SCALE   the truth's optional terms multiplied by it (default 1), for the power
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "calib/error.h"
#include "calib/observations.h"
#include "calib/simulate.h"
#include "estimators/campaign.h"
#include "estimators/fit.h"
#include "independent_noise.h"
#include "io/plan_io.h"
#include "io/spec_io.h"

namespace {

using namespace gyrocal;

struct Tally {
  std::array<double, kParams.size()> z2{}, ratio{};
  std::array<int, kParams.size()> estimated{}, kept{}, tested{};
  std::array<double, kParams.size()> true_z{};  // truth / sigma of the all-terms bound
  int residual_B = 0, residual_K = 0;  // runs whose noise model took B or K from the bins' residuals
  int refused = 0;                     // runs the fit refused (an Error), left out of the rest
};

void Report(const Tally& t, int seeds, const std::string& kind, bool nominal, const std::string& plan) {
  std::printf("%s, %d seeds (%d refused), %s noise, %s\n", plan.c_str(), seeds, t.refused, kind.c_str(),
              nominal ? "nominal noise terms given" : "no nominal");
  std::printf("%-27s %9s %9s %12s %8s %10s\n", "parameter", "estimated", "rms(z)", "sigma/bound", "kept", "true z");
  for (size_t k = 0; k < kParams.size(); ++k) {
    if (t.estimated[k] == 0 && t.tested[k] == 0) continue;
    std::printf("%-27s %9d %9.3f %12.3f", kParams[k].key, t.estimated[k],
                t.estimated[k] ? std::sqrt(t.z2[k] / t.estimated[k]) : NAN,
                t.estimated[k] ? t.ratio[k] / t.estimated[k] : NAN);
    if (t.tested[k] > 0) std::printf(" %7.1f%% %10.2f", 100.0 * t.kept[k] / t.tested[k], t.true_z[k]);
    std::printf("\n");
  }
  std::printf("noise model from the bins' residuals: B in %.1f%%, K in %.1f%% of runs\n", 100.0 * t.residual_B / (seeds - t.refused),
              100.0 * t.residual_K / (seeds - t.refused));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: gyrocal_fit_honesty SEEDS white|markov|flicker|flicker-sim|rw 0|1 [PLAN] [TRUTH] [SCALE]\n");
    return 2;
  }
  const int seeds = std::atoi(argv[1]);
  const std::string kind = argv[2];
  const bool with_nominal = std::atoi(argv[3]) != 0;
  const std::string src = GYROCAL_SOURCE_DIR;
  const std::string plan_path = argc > 4 ? argv[4] : src + "/testplans/acceptance_campaign.yaml";
  Spec truth = ReadSpec(argc > 5 ? argv[5] : src + "/data/specs/table1_fog.yaml");
  testing::SetHonestyNoise(kind, &truth);
  const double scale = argc > 6 ? std::atof(argv[6]) : 1.0;
  for (int k = kNumCoreParams; k < kNumParams; ++k) truth.parameters[k].value *= scale;
  const Plan plan = ReadPlan(plan_path);
  Spec nominal;  // the true noise terms, the ideal gyro
  nominal.T_ref_C = truth.T_ref_C;
  nominal.full_scale_deg_s = truth.full_scale_deg_s;
  nominal.noise = truth.noise;
  const PlanCheck bound = CheckPlan(plan, truth, ObservationOptions{});
  Tally tally;
  for (int s = 1; s <= seeds; ++s) {
    CampaignFit fit;
    try {
      fit = testing::SimulateAndFitCampaign(truth, plan, 500000 + s, with_nominal ? &nominal : nullptr,
                                            kind == "flicker");
    } catch (const Error& e) {  // a refusal (the thermal lag's diagnosis): counted, named, not in the tally
      tally.refused += 1;
      std::fprintf(stderr, "seed %d refused: %.160s\n", s, e.what());
      continue;
    }
    if (!fit.converged) {
      std::fprintf(stderr, "seed %d did not converge: %s\n", s, fit.solver_report.c_str());
      return 1;
    }
    const std::string& used = fit.runs.front().fit.noise_model;
    tally.residual_B += used.find("; B = ") != std::string::npos;
    tally.residual_K += used.find("; K = ") != std::string::npos;
    for (size_t k = 0; k < kParams.size(); ++k) {
      const TermTest& test = fit.runs.front().fit.tests[k];
      if (test.tested) {
        tally.tested[k] += 1;
        tally.kept[k] += !test.dropped;
        if (bound.sigma_all_terms[k]) tally.true_z[k] = truth.parameters[k].value / *bound.sigma_all_terms[k];
      }
      const Estimate& e = fit.spec.parameters[k];
      if (!e.sigma || e.fixed) continue;
      const double z = (e.value - truth.parameters[k].value) / *e.sigma;
      tally.z2[k] += z * z;
      tally.estimated[k] += 1;
      if (bound.sigma_all_terms[k]) tally.ratio[k] += *e.sigma / *(bound.sigma[k] ? bound.sigma[k] : bound.sigma_all_terms[k]);
    }
  }
  Report(tally, seeds, kind, with_nominal, plan_path);
  return 0;
}
