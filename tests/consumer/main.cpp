// Fits a rate-table campaign held in memory: a plan built in code, a gyro
// simulated with the noise-free model, its samples reduced to bins, and the
// campaign fit. Exits 0 when eps_K, bias and both misalignments come back to
// the values the gyro was made with.
#include <cmath>
#include <cstdio>

#include "calib/frames.h"
#include "calib/observations.h"
#include "calib/plan.h"
#include "calib/simulate.h"
#include "calib/spec.h"
#include "estimators/campaign.h"

namespace {

gyrocal::Station RateStation(const char* id, gyrocal::CaseAxis up_axis, gyrocal::CaseAxis east_axis,
                             double rate_deg_s) {
  using gyrocal::DirectionInL;
  gyrocal::Station st;
  st.id = id;
  std::string why;
  st.C_L_RA0 = *gyrocal::MountRotation(up_axis, *DirectionInL("up"), east_axis, *DirectionInL("east"), &why);
  st.table_rate_deg_s = rate_deg_s;
  st.duration_s = 20;
  st.settle_s = 1;
  st.temp_C = 25;
  return st;
}

}  // namespace

int main() {
  using gyrocal::CaseAxis;
  gyrocal::Plan plan;
  plan.name = "in-memory rate table";
  plan.latitude_deg = -26.18;
  plan.sample_rate_hz = 10;
  for (double rate : {-100.0, -10.0, 10.0, 100.0})
    plan.Append(RateStation(rate > 0 ? "ira+" : "ira-", CaseAxis::kIRA, CaseAxis::kIRX, rate));
  plan.Append(RateStation("irx-up", CaseAxis::kIRX, CaseAxis::kIRY, 100.0));
  plan.Append(RateStation("iry-up", CaseAxis::kIRY, CaseAxis::kIRA, 100.0));

  gyrocal::Spec truth;
  truth.Param("eps_K_ppm").value = 2000;
  truth.Param("bias_deg_h").value = 6;
  truth.Param("theta_x_mrad").value = 5;
  truth.Param("theta_y_mrad").value = -5;
  gyrocal::SimulateOptions sim;
  sim.noise = false;
  std::vector<gyrocal::Observations> runs;
  runs.push_back(gyrocal::SimulateObservations(truth, plan, sim, gyrocal::ObservationOptions{}));

  gyrocal::CampaignInputs in;
  in.plan = &plan;
  const gyrocal::CampaignFit fit = gyrocal::FitCampaign(in, std::move(runs));
  if (!fit.converged) {
    std::fprintf(stderr, "consumer: the fit did not converge: %s\n", fit.solver_report.c_str());
    return 1;
  }
  int bad = 0;
  for (const char* key : {"eps_K_ppm", "bias_deg_h", "theta_x_mrad", "theta_y_mrad"}) {
    const double got = fit.spec.Param(key).value, want = truth.Param(key).value;
    std::printf("%-14s %12.6f (made with %g)\n", key, got, want);
    if (!(std::abs(got - want) < 1e-6 * std::max(1.0, std::abs(want)))) ++bad;
  }
  return bad == 0 ? 0 : 1;
}
