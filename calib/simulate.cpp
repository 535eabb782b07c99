#include "calib/simulate.h"

#include "calib/bin_accumulator.h"
#include "calib/observations.h"
#include "calib/output_kind.h"
#include "calib/triad.h"

namespace gyrocal {

bool SimulateOptions::IsValid(const Plan& plan, std::string* why) const {
  if (output == OutputKind::kPulses && !plan.S0_arcsec_per_pulse) {
    *why = "pulse output needs 'S0_arcsec_per_pulse' in the plan";
    return false;
  }
  if (b_tau_lo_s > 0 && b_tau_hi_s > 0 && b_tau_hi_s <= b_tau_lo_s) {
    *why = "bias-instability tau range is empty";
    return false;
  }
  return true;
}

NoiseTerms NoiseOf(const Spec& spec) {
  NoiseTerms t;
  for (int k = 0; k < kNoiseSize; ++k) t.value[k] = spec.noise[k].value;
  return t;
}

Observations SimulateObservations(const Spec& spec, const Plan& plan, const SimulateOptions& options,
                                  const ObservationOptions& observation_options) {
  std::string why;
  if (!observation_options.IsValid(&why)) throw Error(why);
  Observations obs;
  obs.had_temperature = true;
  const std::vector<int> allan_slot = AddAllanStations(plan, &obs);
  BinAccumulator acc(plan, observation_options);
  const double dt_s = 1.0 / plan.sample_rate_hz;
  const double S0 = plan.S0_arcsec_per_pulse.value_or(1.0);
  obs.had_chamber_temperature = plan.log_chamber;
  SimulateRun(spec, plan, options, [&](int64_t, size_t si, double t_s, double value, double temp_C, double chamber_C) {
    const double rate_deg_h = OutputToRate_deg_h(options.output, value, dt_s, S0);
    const SampleUse use = acc.Add(static_cast<int>(si), t_s, rate_deg_h, temp_C, BinAccumulator::kNoTableRate,
                                  plan.log_chamber ? chamber_C : BinAccumulator::kNoChamber);
    if (allan_slot[si] >= 0 && use == SampleUse::kUsed) obs.allan[allan_slot[si]].rate_deg_h.push_back(rate_deg_h);
  });
  obs.bins = acc.Finish();
  obs.faults = acc.Faults();
  return obs;
}

TriadRun SimulateTriad(const TriadSpec& spec, const Plan& triad_plan, const SimulateOptions& options,
                       const std::function<void(int64_t done, int64_t total)>& progress) {
  const int64_t n = triad_plan.TotalSamples();
  TriadRun run;
  run.temp_C.resize(static_cast<size_t>(n));
  for (int i = 0; i < kTriadAxes; ++i) {
    run.output[i].resize(static_cast<size_t>(n));
    SimulateOptions axis = options;
    // Gyro i's stream far from any other seed's (seed + i made seed s's
    // gyro y seed s+1's gyro x): the golden-ratio step of splitmix64.
    axis.seed = options.seed + static_cast<uint64_t>(i) * 0x9E3779B97F4A7C15ull;
    SimulateRun(spec.axes[i], GyroPlan(triad_plan, i), axis, [&](int64_t k, size_t, double, double v, double T) {
      run.output[i][static_cast<size_t>(k)] = v;
      run.temp_C[static_cast<size_t>(k)] = T;
      if (progress && k % (1 << 18) == 0) progress(i * n + k, 3 * n);
    });
  }
  return run;
}

}  // namespace gyrocal
