#include "calib/simulate.h"
#include "calib/output_kind.h"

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
  t.Q_arcsec = spec.Noise(kQ_arcsec);
  t.N_deg_rt_h = spec.Noise(kN_deg_rt_h);
  t.B_deg_h = spec.Noise(kB_deg_h);
  t.K_deg_h_rt_h = spec.Noise(kK_deg_h_rt_h);
  t.R_deg_h2 = spec.Noise(kR_deg_h2);
  t.markov_sigma_deg_h = spec.Noise(kMarkovSigma_deg_h);
  t.markov_tau_s = spec.Noise(kMarkovTau_s);
  return t;
}

}  // namespace gyrocal
