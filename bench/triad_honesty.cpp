// Honesty and efficiency of the triad fit over many seeds (docs/triad.md):
// per gyro and parameter, the rms of (estimate - truth) / sigma (1 for an
// honest sigma) and the mean sigma over plan check's bound for the true
// model (the Cramer-Rao bound); how often each optional term is kept (the
// false-alarm rate for terms the truth lacks); the inter-axis angles' rms z.
//
//   gyrocal_triad_honesty SEEDS G [PLAN] [NOISE]
//     G     1: the truth has g-terms of 5-50 deg/h/g; 0: none (false alarms)
//     PLAN  default testplans/mems_imu_acceptance.yaml
//     NOISE flicker (default: N 0.3 deg/sqrt(h), B 8 deg/h), white (N 0.3
//           only) or rw (N 0.3, K 20 deg/h/sqrt(h): crossing near 90 s)
// Also the runs with a misfit warning, and with flicker the bins' residuals
// put into the noise model.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "calib/simulate.h"
#include "calib/triad.h"
#include "estimators/triad_fit.h"
#include "io/plan_io.h"

namespace {

using namespace gyrocal;

TriadSpec Truth(bool g_terms, const std::string& noise) {
  TriadSpec t;
  const double eps[3] = {300, -250, 400}, bias[3] = {288, -150, 40};
  const double tx[3] = {1.0, -3.0, -1.5}, ty[3] = {2.0, 0.5, -2.5};
  const double g[3][3] = {{5, -12, 30}, {-20, 0, 50}, {0, 0, 12}};  // g_IRX, g_IRY, g_IRA
  for (int i = 0; i < 3; ++i) {
    Spec& s = t.axes[i];
    s.Param("eps_K_ppm").value = eps[i];
    s.Param("bias_deg_h").value = bias[i];
    s.Param("theta_x_mrad").value = tx[i];
    s.Param("theta_y_mrad").value = ty[i];
    if (g_terms) {
      s.Param("g_IRX_deg_h_per_g").value = g[i][0];
      s.Param("g_IRY_deg_h_per_g").value = g[i][1];
      s.Param("g_IRA_deg_h_per_g").value = g[i][2];
    }
    s.noise[kN_deg_rt_h].value = 0.3;
    if (noise == "flicker") s.noise[kB_deg_h].value = 8;
    if (noise == "rw") s.noise[kK_deg_h_rt_h].value = 20;
  }
  DeriveTriadTerms(&t);
  return t;
}

struct Tally {
  double z2 = 0, ratio = 0;
  int estimated = 0, kept = 0, tested = 0;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: gyrocal_triad_honesty SEEDS 0|1 [PLAN] [flicker|white|rw]\n");
    return 2;
  }
  const int seeds = std::atoi(argv[1]);
  const bool g_terms = std::atoi(argv[2]) != 0;
  const Plan plan = ReadPlan(argc > 3 ? argv[3] : GYROCAL_SOURCE_DIR "/testplans/mems_imu_acceptance.yaml");
  const std::string noise = argc > 4 ? argv[4] : "flicker";
  const TriadSpec truth = Truth(g_terms, noise);
  int warned = 0, flicker_added = 0, fitted = 0;
  std::array<std::array<Tally, kParams.size()>, kTriadAxes> tally{};
  std::array<PlanCheck, kTriadAxes> bound;
  for (int i = 0; i < kTriadAxes; ++i) bound[i] = CheckPlan(GyroPlan(plan, i), truth.axes[i], ObservationOptions{});
  std::array<double, 3> angle_z2{};
  for (int seed = 1; seed <= seeds; ++seed) {
    std::array<std::vector<Observations>, kTriadAxes> runs;
    for (int i = 0; i < kTriadAxes; ++i) {
      SimulateOptions o;
      o.seed = 1000 * seed + i;
      runs[i].push_back(SimulateObservations(truth.axes[i], GyroPlan(plan, i), o, ObservationOptions{}));
    }
    CampaignInputs in;
    in.plan = &plan;
    in.options.terms = plan.fit_terms;
    const TriadCampaignFit fit = FitTriadCampaign(in, {nullptr, nullptr, nullptr}, std::move(runs));
    if (!fit.converged) continue;
    ++fitted;
    bool warning = false, flicker = false;
    for (int i = 0; i < kTriadAxes; ++i) {
      for (const std::string& n : fit.spec.axes[i].fit->notes) warning = warning || n.rfind("WARNING", 0) == 0;
      flicker = flicker || fit.axes[i].runs.front().fit.noise_model.find("from the bins' residuals") != std::string::npos;
    }
    warned += warning, flicker_added += flicker;
    for (int i = 0; i < kTriadAxes; ++i) {
      const FitResult& f = fit.axes[i].runs.front().fit;
      for (int k = 0; k < kNumParams; ++k) {
        Tally& t = tally[i][k];
        if (f.tests[k].tested) ++t.tested;
        if (f.tests[k].tested && !f.tests[k].dropped) ++t.kept;
        const Estimate& e = fit.spec.axes[i].parameters[k];
        if (!e.sigma || e.not_significant || e.undetermined) continue;
        ++t.estimated;
        t.z2 += std::pow((e.value - truth.axes[i].parameters[k].value) / *e.sigma, 2);
        if (bound[i].sigma_all_terms[k]) t.ratio += *e.sigma / *(bound[i].sigma[k] ? bound[i].sigma[k] : bound[i].sigma_all_terms[k]);
      }
    }
    for (int p = 0; p < 3; ++p) {
      const Estimate& a = fit.spec.inter_axis_angles_deg[p];
      if (a.sigma) angle_z2[p] += std::pow((a.value - truth.inter_axis_angles_deg[p].value) / *a.sigma, 2);
    }
    if (seed % 10 == 0) std::fprintf(stderr, "%d seeds\n", seed);
  }
  std::printf("%s, %d seeds, %s noise, truth %s g-terms; runs with a warning %d, with flicker from the residuals %d "
              "(of %d fitted)\n",
              plan.path.c_str(), seeds, noise.c_str(), g_terms ? "with" : "without", warned, flicker_added, fitted);
  std::printf("%-4s %-22s %9s %8s %12s %8s\n", "gyro", "parameter", "estimated", "rms(z)", "sigma/bound", "kept");
  for (int i = 0; i < kTriadAxes; ++i)
    for (int k = 0; k < kNumParams; ++k) {
      const Tally& t = tally[i][k];
      if (t.estimated == 0 && t.tested == 0) continue;
      std::printf("%-4s %-22s %9d %8.3f %12.3f", kTriadAxisNames[i], TriadKey(i, k).c_str(), t.estimated,
                  t.estimated ? std::sqrt(t.z2 / t.estimated) : NAN, t.estimated ? t.ratio / t.estimated : NAN);
      if (t.tested) std::printf(" %7.1f%%", 100.0 * t.kept / t.tested);
      std::printf("\n");
    }
  const char* pairs[] = {"xy", "xz", "yz"};
  for (int p = 0; p < 3; ++p) std::printf("inter-axis angle %s: rms(z) %.3f\n", pairs[p], std::sqrt(angle_z2[p] / seeds));
  return 0;
}
