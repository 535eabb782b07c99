// Honesty and efficiency of the triad fit over many seeds (docs/triad.md):
// per gyro and parameter, the rms of (estimate - truth) / sigma (1 for an
// honest sigma) and the mean sigma over plan check's bound for the true
// model (the Cramer-Rao bound); how often each optional term is kept (the
// false-alarm rate for terms the truth lacks); the inter-axis angles' rms z;
// the runs with a warning, any and by kind (bench/warning_kinds.h; a triad's
// three gyros count as one run), and those whose noise model took B or K
// from the bins' residuals.
//
//   gyrocal_triad_honesty SEEDS G [PLAN] [NOISE] [ALLAN]
//     G     1: the truth has g-terms of 5-50 deg/h/g; 0: none (false alarms)
//     PLAN  default testplans/mems_imu_acceptance.yaml
//     NOISE flicker-sim (default): N 0.3 deg/sqrt(h), B 8 deg/h, the
//             simulator's own sum of Markov processes;
//           white: N 0.3 deg/sqrt(h) only;
//           flicker: N 0.15 deg/sqrt(h), B 8 deg/h drawn by the FFT
//             generator (tests/independent_noise.h), crossing near 3 s;
//           rw: N 0.3 deg/sqrt(h), K 6 deg/h/sqrt(h), crossing near 310 s,
//             which a 20 min Allan station just sees
//     ALLAN 1 (default): the plan as written; 0: its Allan stations dropped
//           (the noise model then comes from the bins alone)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "calib/error.h"
#include "calib/simulate.h"
#include "calib/triad.h"
#include "estimators/triad_fit.h"
#include "independent_noise.h"
#include "io/plan_io.h"
#include "warning_kinds.h"

namespace {

using namespace gyrocal;

struct Setting {
  bool g_terms = true;
  std::string noise = "flicker-sim";
  bool allan = true;
  bool FftFlicker() const { return noise == "flicker"; }
};

void SetNoise(const std::string& noise, Spec* s) {
  s->noise[kN_deg_rt_h].value = noise == "flicker" ? 0.15 : 0.3;
  if (noise == "flicker" || noise == "flicker-sim") s->noise[kB_deg_h].value = 8;
  if (noise == "rw") s->noise[kK_deg_h_rt_h].value = 6;
}

TriadSpec Truth(const Setting& setting) {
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
    if (setting.g_terms) {
      s.Param("g_IRX_deg_h_per_g").value = g[i][0];
      s.Param("g_IRY_deg_h_per_g").value = g[i][1];
      s.Param("g_IRA_deg_h_per_g").value = g[i][2];
    }
    SetNoise(setting.noise, &s);
  }
  DeriveTriadTerms(&t);
  return t;
}

// The plan without its Allan stations, the others back to back as before.
Plan WithoutAllanStations(const Plan& plan) {
  Plan out = plan;
  out.stations.clear();
  for (const Station& s : plan.stations)
    if (!s.allan) out.Append(s);
  return out;
}

// One seed's three gyros. With FFT flicker the simulator draws no B of its
// own: the independent generator's samples are added instead.
std::array<std::vector<Observations>, kTriadAxes> SimulateRuns(const TriadSpec& truth, const Plan& plan, int seed,
                                                              bool fft_flicker) {
  std::array<std::vector<Observations>, kTriadAxes> runs;
  for (int i = 0; i < kTriadAxes; ++i) {
    const Plan gyro_plan = GyroPlan(plan, i);
    SimulateOptions o;
    o.seed = 1000 * seed + i;
    Spec simulated = truth.axes[i];
    std::vector<double> flicker;
    if (fft_flicker) {
      simulated.noise[kB_deg_h].value = 0;
      flicker = testing::FlickerNoise_deg_h(truth.axes[i].noise[kB_deg_h].value, gyro_plan.TotalSamples(),
                                            gyro_plan.sample_rate_hz, o.seed + 1000003);
      o.added_drift_deg_h = [&flicker](int64_t k) { return flicker[static_cast<size_t>(k)]; };
    }
    runs[i].push_back(SimulateObservations(simulated, gyro_plan, o, ObservationOptions{}));
  }
  return runs;
}

struct Tally {
  double z2 = 0, ratio = 0;
  int estimated = 0, kept = 0, tested = 0;
};

struct Tallies {
  std::array<std::array<Tally, kParams.size()>, kTriadAxes> params{};
  std::array<double, 3> angle_z2{};
  std::array<int, 3> angle_n{};
  int fitted = 0, refused = 0, not_converged = 0;
  int warned = 0, residual_B = 0, residual_K = 0;
  std::map<std::string, int> kinds;  // runs with a warning of each kind
};

void AddParameters(const TriadCampaignFit& fit, const TriadSpec& truth, const std::array<PlanCheck, kTriadAxes>& bound,
                   Tallies* t) {
  for (int i = 0; i < kTriadAxes; ++i) {
    const FitResult& f = fit.axes[i].runs.front().fit;
    for (int k = 0; k < kNumParams; ++k) {
      Tally& p = t->params[i][k];
      if (f.tests[k].tested) ++p.tested;
      if (f.tests[k].tested && !f.tests[k].dropped) ++p.kept;
      const Estimate& e = fit.spec.axes[i].parameters[k];
      if (!e.sigma || e.not_significant || e.undetermined) continue;
      ++p.estimated;
      p.z2 += std::pow((e.value - truth.axes[i].parameters[k].value) / *e.sigma, 2);
      if (bound[i].sigma_all_terms[k]) p.ratio += *e.sigma / *(bound[i].sigma[k] ? bound[i].sigma[k] : bound[i].sigma_all_terms[k]);
    }
  }
  for (int p = 0; p < 3; ++p) {
    const Estimate& a = fit.spec.inter_axis_angles_deg[p];
    if (!a.sigma) continue;
    t->angle_z2[p] += std::pow((a.value - truth.inter_axis_angles_deg[p].value) / *a.sigma, 2);
    ++t->angle_n[p];
  }
}

// Warnings and the residuals' noise terms, once per run for the three gyros.
void AddWarnings(const TriadCampaignFit& fit, Tallies* t) {
  std::map<std::string, bool> seen;
  bool B = false, K = false;
  for (int i = 0; i < kTriadAxes; ++i) {
    for (const std::string& w : bench::Warnings(fit.spec.axes[i].fit->notes)) seen[bench::KindOf(w)] = true;
    const std::string& used = fit.axes[i].runs.front().fit.noise_model;
    B = B || used.find("; B = ") != std::string::npos;
    K = K || used.find("; K = ") != std::string::npos;
  }
  t->warned += !seen.empty();
  for (const auto& [kind, on] : seen) ++t->kinds[kind];
  t->residual_B += B, t->residual_K += K;
}

void Report(const Tallies& t, const Plan& plan, int seeds, const Setting& s) {
  const double runs = std::max(1, t.fitted);
  std::printf("%s%s, %d seeds, %s noise, truth %s g-terms; runs with a warning %d, with B / K from the residuals "
              "%d / %d (of %d fitted)\n",
              plan.path.c_str(), s.allan ? "" : " without its Allan station", seeds, s.noise.c_str(),
              s.g_terms ? "with" : "without", t.warned, t.residual_B, t.residual_K, t.fitted);
  std::printf("%-4s %-22s %9s %8s %12s %8s\n", "gyro", "parameter", "estimated", "rms(z)", "sigma/bound", "kept");
  for (int i = 0; i < kTriadAxes; ++i)
    for (int k = 0; k < kNumParams; ++k) {
      const Tally& p = t.params[i][k];
      if (p.estimated == 0 && p.tested == 0) continue;
      std::printf("%-4s %-22s %9d %8.3f %12.3f", kTriadAxisNames[i], TriadKey(i, k).c_str(), p.estimated,
                  p.estimated ? std::sqrt(p.z2 / p.estimated) : NAN, p.estimated ? p.ratio / p.estimated : NAN);
      if (p.tested) std::printf(" %7.1f%%", 100.0 * p.kept / p.tested);
      std::printf("\n");
    }
  const char* pairs[] = {"xy", "xz", "yz"};
  for (int p = 0; p < 3; ++p)
    std::printf("inter-axis angle %s: rms(z) %.3f\n", pairs[p], std::sqrt(t.angle_z2[p] / std::max(1, t.angle_n[p])));
  std::printf("runs refused %d, not converged %d; a warning in %.1f%%; B from the residuals in %.1f%%, K in %.1f%%\n",
              t.refused, t.not_converged, 100.0 * t.warned / runs, 100.0 * t.residual_B / runs,
              100.0 * t.residual_K / runs);
  for (const auto& [kind, n] : t.kinds) std::printf("    %-34s %4d (%.1f%%)\n", kind.c_str(), n, 100.0 * n / runs);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: gyrocal_triad_honesty SEEDS 0|1 [PLAN] [flicker-sim|white|flicker|rw] [1|0]\n");
    return 2;
  }
  const int seeds = std::atoi(argv[1]);
  Setting setting;
  setting.g_terms = std::atoi(argv[2]) != 0;
  if (argc > 4) setting.noise = argv[4];
  if (argc > 5) setting.allan = std::atoi(argv[5]) != 0;
  if (setting.noise != "flicker-sim" && setting.noise != "white" && setting.noise != "flicker" && setting.noise != "rw") {
    std::fprintf(stderr, "unknown noise '%s'\n", setting.noise.c_str());
    return 2;
  }
  const Plan written = ReadPlan(argc > 3 ? argv[3] : GYROCAL_SOURCE_DIR "/testplans/mems_imu_acceptance.yaml");
  const Plan plan = setting.allan ? written : WithoutAllanStations(written);
  const TriadSpec truth = Truth(setting);
  std::array<PlanCheck, kTriadAxes> bound;
  for (int i = 0; i < kTriadAxes; ++i) bound[i] = CheckPlan(GyroPlan(plan, i), truth.axes[i], ObservationOptions{});
  Tallies tallies;
  for (int seed = 1; seed <= seeds; ++seed) {
    CampaignInputs in;
    in.plan = &plan;
    in.options.terms = plan.fit_terms;
    TriadCampaignFit fit;
    try {
      fit = FitTriadCampaign(in, {nullptr, nullptr, nullptr}, SimulateRuns(truth, plan, seed, setting.FftFlicker()));
    } catch (const Error& e) {  // a refusal: counted, named, not in the tally
      ++tallies.refused;
      std::fprintf(stderr, "seed %d refused: %.160s\n", seed, e.what());
      continue;
    }
    if (!fit.converged) {
      ++tallies.not_converged;
      continue;
    }
    ++tallies.fitted;
    AddParameters(fit, truth, bound, &tallies);
    AddWarnings(fit, &tallies);
    if (seed % 10 == 0) std::fprintf(stderr, "%d seeds\n", seed);
  }
  Report(tallies, plan, seeds, setting);
  return 0;
}
