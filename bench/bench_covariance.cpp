// Time of plan check and of a fit with correlated noise (Gauss-Markov,
// flicker, random walk) as the number of bins grows: the dense covariance up
// to 2000 bins, the state-space whitening past it.
//   gyrocal_bench_covariance
#include <chrono>
#include <cstdio>

#include "calib/simulate.h"
#include "calib/units.h"
#include "estimators/fit.h"
#include "io/plan_io.h"
#include "io/spec_io.h"

int main() {
  using namespace gyrocal;
  const std::string src = GYROCAL_SOURCE_DIR;
  const Plan plan = ReadPlan(src + "/testplans/thermal_rates.yaml");
  Spec spec = ReadSpec(src + "/data/specs/table1_fog.yaml");
  spec.Param("theta_x_mrad").value = spec.Param("theta_y_mrad").value = 0;
  spec.noise[kN_deg_rt_h].value = 0.02;
  spec.noise[kB_deg_h].value = 0.05;
  spec.noise[kK_deg_h_rt_h].value = 0.03;
  spec.noise[kMarkovSigma_deg_h].value = 0.1;
  spec.noise[kMarkovTau_s].value = 400;
  Spec nominal;
  nominal.noise = spec.noise;
  std::printf("%8s %8s %14s %10s %14s\n", "bin_s", "bins", "plan check s", "fit s", "eps_K sigma");
  for (double bin_s : {60.0, 10.0, 5.0, 2.0, 1.0, 0.5}) {
    ObservationOptions o;
    o.bin_s = bin_s;
    auto t0 = std::chrono::steady_clock::now();
    const PlanCheck c = CheckPlan(plan, spec, o);
    const double check_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    SimulateOptions sim;
    const Observations obs = SimulateObservations(spec, plan, sim, o);
    t0 = std::chrono::steady_clock::now();
    const FitResult f = FitBins(plan, obs.bins, &nominal, plan.T_ref_C,
                                units::DegSToDegH(FullScaleFor_deg_s(plan, &nominal)), FitOptions{});
    const double fit_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("%8g %8d %14.3f %10.3f %14.4g%s\n", bin_s, c.bins, check_s, fit_s,
                f.sigma[0] ? *f.sigma[0] : 0.0, f.converged ? "" : " (not converged)");
  }
  return 0;
}
