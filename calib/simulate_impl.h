// simulate_impl.h: the templated simulation loop (included by simulate.h).
#pragma once

#include <algorithm>
#include <cmath>
#include <optional>
#include <type_traits>

#include "calib/error.h"
#include "calib/kinematics.h"
#include "calib/model.h"
#include "calib/units.h"
#include "calib/output_kind.h"
#include "calib/rng.h"
#include "calib/thermal_lag.h"

namespace gyrocal {

// The seed of the temperature sensors' noise: its own stream, so that the
// gyro's noise of a seed is the same with or without it.
inline uint64_t TemperatureNoiseSeed(uint64_t seed) { return seed ^ 0x7e3a5c1d9b2f4086ULL; }

template <typename Sink>
void SimulateRun(const Spec& spec, const Plan& plan, const SimulateOptions& options, Sink&& sink) {
  std::string why;
  if (!options.IsValid(plan, &why)) throw Error(plan.path, 0, why);
  const ModelBlocks blocks = spec.Blocks();
  const auto a_RA = InputAxis_RA(blocks.mis);  // exact input axis, fixed for the run
  const double fs = plan.sample_rate_hz;
  const double dt = 1.0 / fs;
  const double S0 = plan.S0_arcsec_per_pulse.value_or(1.0);

  const std::array<double, 2> run_range = FlickerRange_s(plan.TotalSamples() * dt);
  double b_lo = options.b_tau_lo_s > 0 ? options.b_tau_lo_s : run_range[0];
  double b_hi = options.b_tau_hi_s > 0 ? options.b_tau_hi_s : std::max(run_range[1], 10 * b_lo);
  const NoiseTerms terms = options.noise ? NoiseOf(spec) : NoiseTerms{};
  RandomDrift drift(terms, fs, b_lo, b_hi, options.seed);

  // Quantization: pulses always count whole pulses of S0; a rate or angle
  // output is quantized with the step sqrt(12) Q when the spec has a Q.
  std::optional<AngleQuantizer> quantizer;
  if (options.output == OutputKind::kPulses)
    quantizer.emplace(S0);
  else if (terms[kQ_arcsec] > 0)
    quantizer.emplace(std::sqrt(12.0) * terms[kQ_arcsec]);

  // Every output unit is linear in the rate: one factor each.
  const double out_per_deg_h = RateToOutput(options.output, 1.0, dt, S0);
  const double deg_s_per_deg_h_dt = units::DegHToDegS(1.0) * dt;  // angle per sample per deg/h
  const double deg_h_per_count =
      quantizer ? units::DegSToDegH(quantizer->step_deg() / dt) : 0.0;  // rate of one step per sample

  bool g_sensitive = false;  // the specific force costs a few ns a sample: only where it counts
  for (int j = kG_IRX_deg_h_per_g; j < kBiasSize; ++j) g_sensitive = g_sensitive || blocks.bias[j] != 0.0;
  ModelConditions cond;
  cond.full_scale_deg_h = spec.FullScale_deg_h();
  // With a thermal lag the plan's temperatures are the chamber's and the
  // gyro responds to its own, lagged one; the log's temp_C is the gyro's
  // sensor unless the plan says it is the chamber's.
  const double lag_s = spec.ThermalLag_s();
  ThermalLagFilter lag(lag_s);
  const bool temp_is_chamber = plan.temperature_source == TemperatureSource::kChamber;
  // The sensors' noise is in what they write, not in what the gyro feels.
  Rng temp_rng(TemperatureNoiseSeed(options.seed));
  const double temp_noise_C = options.noise ? plan.temperature_noise_C : 0.0;
  for (size_t si = 0; si < plan.stations.size(); ++si) {
    const Station& st = plan.stations[si];
    const StationKinematics kin(plan, st);
    cond.dTdt_C_per_min = st.temp_ramp_C_per_min;
    // cos/sin of the table angle by recurrence, recomputed exactly every
    // kResync samples (error stays near 1e-13).
    const double d_alpha = kin.table_rate_rad_s() * dt;
    const double cd = std::cos(d_alpha), sd = std::sin(d_alpha);
    constexpr int64_t kResync = 1024;
    double ca = 1, sa = 0;
    for (int64_t j = 0; j < st.num_samples; ++j) {
      const double t_rel = j * dt;
      if (j % kResync == 0) {
        const double alpha = kin.Alpha_rad(t_rel);
        ca = std::cos(alpha);
        sa = std::sin(alpha);
      }
      double temp_C = StationTemp_C(st, t_rel);
      double chamber_C = temp_C;
      if (lag_s > 0) {
        temp_C = lag.Next_C(plan.SampleTime_s(st.first_sample + j), chamber_C);
        cond.dTdt_C_per_min = 60.0 * (chamber_C - temp_C) / lag_s;
        cond.dT_C = temp_C - spec.T_ref_C;
        if (temp_is_chamber) temp_C = chamber_C;
      } else {
        cond.dT_C = temp_C - spec.T_ref_C;
      }
      const double input_deg_h = InertialInput_deg_h(a_RA, kin.Omega_RA_deg_h(ca, sa));
      if (g_sensitive) cond.SetSpecificForce(kin.SpecificForce_RA_g(ca, sa));
      double random_deg_h = options.noise ? drift.Next_deg_h() : 0.0;
      if (options.added_drift_deg_h) random_deg_h += options.added_drift_deg_h(st.first_sample + j);
      const double w_out_deg_h = OutputFromInput_deg_h(blocks.sf, blocks.bias, input_deg_h, cond, random_deg_h);
      double value;
      if (quantizer) {
        const double counts = quantizer->Counts(w_out_deg_h * deg_s_per_deg_h_dt);
        value = options.output == OutputKind::kPulses ? counts : counts * deg_h_per_count * out_per_deg_h;
      } else {
        value = w_out_deg_h * out_per_deg_h;
      }
      if (temp_noise_C > 0) {
        temp_C += temp_noise_C * temp_rng.Normal();
        chamber_C += temp_noise_C * temp_rng.Normal();
      }
      // A sink of six arguments also takes the chamber's temperature.
      if constexpr (std::is_invocable_v<Sink, int64_t, size_t, double, double, double, double>)
        sink(st.first_sample + j, si, plan.SampleTime_s(st.first_sample + j), value, temp_C, chamber_C);
      else
        sink(st.first_sample + j, si, plan.SampleTime_s(st.first_sample + j), value, temp_C);
      const double ca_next = ca * cd - sa * sd;
      sa = sa * cd + ca * sd;
      ca = ca_next;
    }
  }
}

}  // namespace gyrocal
