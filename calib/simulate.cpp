#include "calib/simulate.h"

#include "calib/atomic_file.h"
#include "calib/number.h"
#include "calib/progress.h"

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

void SimulateToCsv(const Spec& spec, const Plan& plan, const SimulateOptions& options,
                   const std::string& out_path, const std::string& provenance_comment) {
  AtomicOutput out(out_path);
  std::string buf;
  buf.reserve(1 << 21);
  if (!provenance_comment.empty()) buf += "# " + provenance_comment + "\n";
  buf += "time_s,station,";
  buf += InfoOf(options.output).column;
  buf += ",temp_C\n";
  Progress progress("simulate", plan.TotalSamples());
  SimulateRun(spec, plan, options,
              [&](int64_t k, size_t si, double t_s, double value, double temp_C) {
                AppendDouble(&buf, t_s);
                buf += ',';
                buf += plan.stations[si].id;
                buf += ',';
                AppendDouble(&buf, value);
                buf += ',';
                AppendDouble(&buf, temp_C);
                buf += '\n';
                if (buf.size() > (1 << 20)) {
                  out.Write(buf);
                  buf.clear();
                  progress.Update(k);
                }
              });
  out.Write(buf);
  progress.Finish();
  out.Commit();
}

}  // namespace gyrocal
