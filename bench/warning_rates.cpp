// The false-alarm rate of every warning of the fit (docs/fit.md): each plan
// simulated with pure white noise, a unit the model fits exactly, and fitted
// without a nominal, as a lab fits its first unit. A warning on such a run is
// a false alarm; each kind is counted once per run (a triad's three gyros
// count as one run). Also counted: how often the bins' residuals put flicker
// into the noise model (its false inclusions), and the mean bias sigma over
// the white model's Cramer-Rao bound (plan check with the truth).
//
//   gyrocal_warning_rates RUNS PLAN...   (seeds 700001..700000+RUNS)
//   WARNING_TEXT=1 gyrocal_warning_rates ...   also the first text of each kind
//
// The truths: a single gyro is data/specs/table1_fog.yaml with white noise
// N 0.05 deg/sqrt(h) and nothing else (tests/independent_noise.h); a triad,
// a consumer MEMS unit (N 0.3 deg/sqrt(h)); an IMU plan (sensor: imu), the
// hand or Ferraris session of bench/imu_honesty.cpp in raw counts, without
// flicker.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "calib/error.h"
#include "calib/simulate.h"
#include "calib/simulate_imu.h"
#include "calib/triad.h"
#include "estimators/campaign.h"
#include "estimators/imu_fit.h"
#include "estimators/triad_fit.h"
#include "independent_noise.h"
#include "io/imu_io.h"
#include "io/plan_io.h"
#include "io/spec_io.h"
#include "warning_kinds.h"

namespace {

using namespace gyrocal;
using bench::KindOf;
using bench::Warnings;

constexpr uint64_t kFirstSeed = 700000;

struct Rates {
  int runs = 0, any = 0, flicker_added = 0, failed = 0;
  double bias_ratio = 0, bias_ratio_a = 0;
  int bias_n = 0;
  std::map<std::string, int> kinds;
  std::map<std::string, int> first_seed;
  std::map<std::string, std::string> first_text;
  // One run's warnings, each kind once.
  void Add(const std::vector<std::string>& warnings, int seed) {
    ++runs;
    std::map<std::string, bool> seen;
    for (const std::string& w : warnings) {
      if (!seen[KindOf(w)] && !kinds.count(KindOf(w))) first_text[KindOf(w)] = w;
      seen[KindOf(w)] = true;
    }
    any += seen.empty() ? 0 : 1;
    for (const auto& [k, on] : seen) {
      if (kinds[k]++ == 0) first_seed[k] = seed;
    }
  }
};

bool FlickerFromResiduals(const CampaignFit& f) {
  return !f.runs.empty() && f.runs.front().fit.noise_model.find("from the bins' residuals") != std::string::npos;
}

// The data's own (type A) share of a parameter's sigma: the spec's
// uncertainty budget gives it where held terms or the equipment add theirs
// (a term the plan cannot determine, held at 0, widens the bias it moves);
// the bound holds every other term at the truth, so it compares with this.
double TypeASigma(const Spec& spec, const char* key, double sigma) {
  for (const auto& [section, text] : spec.extra) {
    if (section != "uncertainty_budget") continue;
    const nlohmann::json j = nlohmann::json::parse(text);
    if (j["parameters"].contains(key)) return j["parameters"][key]["type_a"].get<double>();
  }
  return sigma;
}

void AddBiasRatio(const Spec& spec, const PlanCheck& bound, Rates* r) {
  const int k = ParamIndex("bias_deg_h");
  const Estimate& e = spec.parameters[k];
  const std::optional<double>& b = bound.sigma[k] ? bound.sigma[k] : bound.sigma_all_terms[k];
  if (!e.sigma || !b) return;
  r->bias_ratio += *e.sigma / *b;
  r->bias_ratio_a += TypeASigma(spec, "bias_deg_h", *e.sigma) / *b;
  ++r->bias_n;
}

Rates SingleRates(const Plan& plan, int runs) {
  Spec truth = ReadSpec(GYROCAL_SOURCE_DIR "/data/specs/table1_fog.yaml");
  testing::SetHonestyNoise("white", &truth);
  const PlanCheck bound = CheckPlan(plan, truth, ObservationOptions{});
  Rates r;
  for (int s = 1; s <= runs; ++s) {
    CampaignFit fit;
    try {
      fit = testing::SimulateAndFitCampaign(truth, plan, kFirstSeed + s, nullptr, false);
    } catch (const Error& e) {  // a refusal (a value beyond its plausible range) is no warning
      ++r.failed;
      if (r.failed == 1) std::fprintf(stderr, "%s seed %d: %s\n", plan.path.c_str(), s, e.what());
      continue;
    }
    if (!fit.converged) {
      ++r.failed;
      continue;
    }
    r.Add(Warnings(fit.spec.fit->notes), s);
    r.flicker_added += FlickerFromResiduals(fit);
    AddBiasRatio(fit.spec, bound, &r);
  }
  return r;
}

TriadSpec TriadTruth() {
  TriadSpec t;
  const double eps[3] = {300, -250, 400}, bias[3] = {288, -150, 40};
  const double tx[3] = {1.0, -3.0, -1.5}, ty[3] = {2.0, 0.5, -2.5};
  for (int i = 0; i < 3; ++i) {
    Spec& s = t.axes[i];
    s.Param("eps_K_ppm").value = eps[i];
    s.Param("bias_deg_h").value = bias[i];
    s.Param("theta_x_mrad").value = tx[i];
    s.Param("theta_y_mrad").value = ty[i];
    s.noise[kN_deg_rt_h].value = 0.3;
  }
  DeriveTriadTerms(&t);
  return t;
}

Rates TriadRates(const Plan& plan, int runs) {
  const TriadSpec truth = TriadTruth();
  std::array<PlanCheck, kTriadAxes> bound;
  for (int i = 0; i < kTriadAxes; ++i) bound[i] = CheckPlan(GyroPlan(plan, i), truth.axes[i], ObservationOptions{});
  Rates r;
  for (int s = 1; s <= runs; ++s) {
    std::array<std::vector<Observations>, kTriadAxes> data;
    for (int i = 0; i < kTriadAxes; ++i) {
      SimulateOptions o;
      o.seed = 1000 * (kFirstSeed + s) + i;
      data[i].push_back(SimulateObservations(truth.axes[i], GyroPlan(plan, i), o, ObservationOptions{}));
    }
    CampaignInputs in;
    in.plan = &plan;
    in.options.terms = plan.fit_terms;
    TriadCampaignFit fit;
    try {
      fit = FitTriadCampaign(in, {nullptr, nullptr, nullptr}, std::move(data));
    } catch (const Error& e) {  // a refusal (a value beyond its plausible range) is no warning
      ++r.failed;
      if (r.failed == 1) std::fprintf(stderr, "%s seed %d: %s\n", plan.path.c_str(), s, e.what());
      continue;
    }
    if (!fit.converged) {
      ++r.failed;
      continue;
    }
    std::vector<std::string> warnings;
    bool flicker = false;
    for (int i = 0; i < kTriadAxes; ++i) {
      for (const std::string& w : Warnings(fit.axes[i].spec.fit->notes)) warnings.push_back(w);
      flicker = flicker || FlickerFromResiduals(fit.axes[i]);
      AddBiasRatio(fit.axes[i].spec, bound[i], &r);
    }
    r.Add(warnings, s);
    r.flicker_added += flicker;
  }
  return r;
}

// bench/imu_honesty.cpp's unit in raw counts (16384 counts/g, 16.4
// counts/(deg/s)), white noise only.
ImuTruth ImuCountsTruth() {
  ImuTruth t;
  ImuCalibration& c = t.calibration;
  const double k0 = 16384.0 / 9.80665;
  c.acc_unit = AccelUnit::kCounts, c.rate_unit = GyroUnit::kCounts;
  c.accel = {1.002 * k0, 0.997 * k0, 1.004 * k0, 0.05 * k0, -0.08 * k0, 0.12 * k0, 2e-3, -3e-3, 1.5e-3};
  c.gyro = {3000, 2e-3, -1e-3, -5000, -1.5e-3, 3e-3, 2000, 1e-3, 2.5e-3};
  const double bias[3] = {500, -300, 800};
  for (int i = 0; i < 3; ++i) c.gyro_drift[i][kBias_deg_h] = bias[i];
  c.gyro_drift[0][kG_IRA_deg_h_per_g] = 200;
  c.gyro_per_deg_h = 16.4 / 3600.0;
  t.acc_noise = 0.01 * k0, t.gyro_N_deg_rt_h = 0.3, t.gyro_B_deg_h = 0;
  return t;
}

Rates ImuRates(const std::string& path, int runs) {
  const ImuPlan plan = ReadImuPlan(path);
  const ImuTruth truth = ImuCountsTruth();
  Rates r;
  for (int s = 1; s <= runs; ++s) {
    ImuSessionOptions o;
    o.seed = kFirstSeed + s;
    o.latitude_deg = plan.latitude_deg, o.gravity_m_s2 = plan.gravity_m_s2, o.sample_rate_hz = plan.sample_rate_hz;
    if (plan.procedure == ImuProcedure::kKnownRotations)
      o.known_rotations = true, o.pose_s = 10.0, o.peak_rate_deg_s = 120;
    try {
      const ImuFit fit = FitImuSession(plan, SimulateImuSession(truth, o));
      r.Add(fit.warnings, s);
    } catch (const Error& e) {
      ++r.failed;
      std::fprintf(stderr, "%s seed %d: %s\n", path.c_str(), s, e.what());
    }
  }
  return r;
}

void Print(const std::string& path, const Rates& r) {
  std::printf("%s: %d runs (%d failed), any warning %d (%.1f%%), flicker from the residuals %d (%.1f%%)", path.c_str(),
              r.runs, r.failed, r.any, 100.0 * r.any / std::max(1, r.runs), r.flicker_added,
              100.0 * r.flicker_added / std::max(1, r.runs));
  if (r.bias_n)
    std::printf(", bias sigma/bound %.3f (type A %.3f)", r.bias_ratio / r.bias_n, r.bias_ratio_a / r.bias_n);
  std::printf("\n");
  for (const auto& [k, n] : r.kinds)
    std::printf("    %-34s %4d (%.1f%%), first at seed %llu\n", k.c_str(), n, 100.0 * n / std::max(1, r.runs),
                static_cast<unsigned long long>(kFirstSeed + r.first_seed.at(k)));
  if (std::getenv("WARNING_TEXT"))
    for (const auto& [k, text] : r.first_text) std::printf("      %s\n", text.c_str());
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: gyrocal_warning_rates RUNS PLAN...\n");
    return 2;
  }
  const int runs = std::atoi(argv[1]);
  for (int a = 2; a < argc; ++a) {
    const std::string path = argv[a];
    if (IsImuPlanFile(path)) {
      Print(path, ImuRates(path, runs));
      continue;
    }
    const Plan plan = ReadPlan(path);
    Print(path, plan.sensor == Sensor::kTriad ? TriadRates(plan, runs) : SingleRates(plan, runs));
  }
  return 0;
}
