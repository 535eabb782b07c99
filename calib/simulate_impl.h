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

// What a sample's rate becomes in the log: the output unit's factor and,
// where the output counts steps, the quantizer. Pulses always count whole
// pulses of S0; a rate or angle output is quantized with the step sqrt(12) Q
// when the spec has a Q.
class SimulatedOutput {
 public:
  SimulatedOutput(OutputKind kind, const NoiseTerms& terms, double dt, double S0) : kind_(kind) {
    if (kind == OutputKind::kPulses)
      quantizer_.emplace(S0);
    else if (terms[kQ_arcsec] > 0)
      quantizer_.emplace(std::sqrt(12.0) * terms[kQ_arcsec]);
    // Every output unit is linear in the rate: one factor each.
    out_per_deg_h_ = RateToOutput(kind, 1.0, dt, S0);
    deg_s_per_deg_h_dt_ = units::DegHToDegS(1.0) * dt;  // angle per sample per deg/h
    deg_h_per_count_ = quantizer_ ? units::DegSToDegH(quantizer_->step_deg() / dt) : 0.0;  // one step per sample
  }
  double Value(double w_out_deg_h) {
    if (!quantizer_) return w_out_deg_h * out_per_deg_h_;
    const double counts = quantizer_->Counts(w_out_deg_h * deg_s_per_deg_h_dt_);
    return kind_ == OutputKind::kPulses ? counts : counts * deg_h_per_count_ * out_per_deg_h_;
  }

 private:
  OutputKind kind_;
  std::optional<AngleQuantizer> quantizer_;
  double out_per_deg_h_ = 0, deg_s_per_deg_h_dt_ = 0, deg_h_per_count_ = 0;
};

// The temperatures of a sample: the gyro's own (what the model feels) and
// the chamber's. With a thermal lag the plan's temperatures are the
// chamber's and the gyro responds to its own, lagged one; the log's temp_C
// is the gyro's sensor unless the plan says it is the chamber's. The
// sensors' noise is in what they write, not in what the gyro feels.
class SimulatedTemperatures {
 public:
  SimulatedTemperatures(const Spec& spec, const Plan& plan, const SimulateOptions& options)
      : plan_(plan),
        T_ref_C_(spec.T_ref_C),
        lag_s_(spec.ThermalLag_s()),
        lag_(lag_s_),
        temp_is_chamber_(plan.temperature_source == TemperatureSource::kChamber),
        rng_(TemperatureNoiseSeed(options.seed)),
        noise_C_(options.noise ? plan.temperature_noise_C : 0.0) {}

  // Sets cond's dT (and, with a lag, dT/dt) for sample j of st; returns the
  // gyro's temperature and the chamber's as the model feels them.
  void Feel(const Station& st, int64_t j, double dt, ModelConditions* cond, double* temp_C, double* chamber_C) {
    *temp_C = StationTemp_C(st, j * dt);
    *chamber_C = *temp_C;
    if (lag_s_ > 0) {
      *temp_C = lag_.Next_C(plan_.SampleTime_s(st.first_sample + j), *chamber_C);
      cond->dTdt_C_per_min = 60.0 * (*chamber_C - *temp_C) / lag_s_;
      cond->dT_C = *temp_C - T_ref_C_;
      if (temp_is_chamber_) *temp_C = *chamber_C;
    } else {
      cond->dT_C = *temp_C - T_ref_C_;
    }
  }
  // What the thermometers write of those.
  void Read(double* temp_C, double* chamber_C) {
    if (noise_C_ <= 0) return;
    *temp_C += noise_C_ * rng_.Normal();
    *chamber_C += noise_C_ * rng_.Normal();
  }

 private:
  const Plan& plan_;
  double T_ref_C_, lag_s_;
  ThermalLagFilter lag_;
  bool temp_is_chamber_;
  Rng rng_;
  double noise_C_;
};

// cos/sin of a turning table's angle, by recurrence, recomputed exactly
// every kResync samples (the error stays near 1e-13).
class TableAngle {
 public:
  TableAngle(const StationKinematics& kin, double dt)
      : kin_(kin), dt_(dt), cd_(std::cos(kin.table_rate_rad_s() * dt)), sd_(std::sin(kin.table_rate_rad_s() * dt)) {}
  void At(int64_t j) {
    if (j % kResync != 0) return;
    const double alpha = kin_.Alpha_rad(j * dt_);
    ca = std::cos(alpha);
    sa = std::sin(alpha);
  }
  void Step() {
    const double ca_next = ca * cd_ - sa * sd_;
    sa = sa * cd_ + ca * sd_;
    ca = ca_next;
  }
  double ca = 1, sa = 0;

 private:
  static constexpr int64_t kResync = 1024;
  const StationKinematics& kin_;
  double dt_, cd_, sd_;
};

template <typename Sink>
void SimulateRun(const Spec& spec, const Plan& plan, const SimulateOptions& options, Sink&& sink) {
  std::string why;
  if (!options.IsValid(plan, &why)) throw Error(plan.path, 0, why);
  const ModelBlocks blocks = spec.Blocks();
  const auto a_RA = InputAxis_RA(blocks.mis);  // exact input axis, fixed for the run
  const double dt = 1.0 / plan.sample_rate_hz;
  const std::array<double, 2> run_range = FlickerRange_s(plan.TotalSamples() * dt);
  const double b_lo = options.b_tau_lo_s > 0 ? options.b_tau_lo_s : run_range[0];
  const double b_hi = options.b_tau_hi_s > 0 ? options.b_tau_hi_s : std::max(run_range[1], 10 * b_lo);
  const NoiseTerms terms = options.noise ? NoiseOf(spec) : NoiseTerms{};
  RandomDrift drift(terms, plan.sample_rate_hz, b_lo, b_hi, options.seed);
  SimulatedOutput output(options.output, terms, dt, plan.S0_arcsec_per_pulse.value_or(1.0));
  SimulatedTemperatures temperatures(spec, plan, options);
  bool g_sensitive = false;  // the specific force costs a few ns a sample: only where it counts
  for (int j = kG_IRX_deg_h_per_g; j < kBiasSize; ++j) g_sensitive = g_sensitive || blocks.bias[j] != 0.0;
  ModelConditions cond;
  cond.full_scale_deg_h = spec.FullScale_deg_h();
  for (size_t si = 0; si < plan.stations.size(); ++si) {
    const Station& st = plan.stations[si];
    const StationKinematics kin(plan, st);
    cond.dTdt_C_per_min = st.temp_ramp_C_per_min;
    TableAngle angle(kin, dt);
    for (int64_t j = 0; j < st.num_samples; ++j, angle.Step()) {
      const int64_t sample = st.first_sample + j;
      angle.At(j);
      double temp_C = 0, chamber_C = 0;
      temperatures.Feel(st, j, dt, &cond, &temp_C, &chamber_C);
      const double input_deg_h = InertialInput_deg_h(a_RA, kin.Omega_RA_deg_h(angle.ca, angle.sa));
      if (g_sensitive) cond.SetSpecificForce(kin.SpecificForce_RA_g(angle.ca, angle.sa));
      double random_deg_h = options.noise ? drift.Next_deg_h() : 0.0;
      if (options.added_drift_deg_h) random_deg_h += options.added_drift_deg_h(sample);
      const double value = output.Value(OutputFromInput_deg_h(blocks.sf, blocks.bias, input_deg_h, cond, random_deg_h));
      temperatures.Read(&temp_C, &chamber_C);
      // A sink of six arguments also takes the chamber's temperature.
      if constexpr (std::is_invocable_v<Sink, int64_t, size_t, double, double, double, double>)
        sink(sample, si, plan.SampleTime_s(sample), value, temp_C, chamber_C);
      else
        sink(sample, si, plan.SampleTime_s(sample), value, temp_C);
    }
  }
}

}  // namespace gyrocal
