#include "pipeline/simulate_files.h"

#include <cmath>
#include <cstdio>
#include <utility>

#include "calib/error.h"
#include "calib/params.h"
#include "io/calibration_io.h"
#include "io/plan_io.h"
#include "io/progress.h"
#include "io/simulate_csv.h"

namespace gyrocal {

namespace {

// Pulse output quantizes with the plan's S0, not the spec's Q: said when they disagree.
void NotePulseQuantization(Simulation* s) {
  const double Q_arcsec = s->spec.Noise(kQ_arcsec);
  if (s->options.output != OutputKind::kPulses || Q_arcsec <= 0 || !s->plan.S0_arcsec_per_pulse) return;
  const double q_from_pulse = *s->plan.S0_arcsec_per_pulse / std::sqrt(12.0);
  if (std::abs(q_from_pulse - Q_arcsec) <= 0.01 * Q_arcsec) return;
  char line[256];
  std::snprintf(line, sizeof line,
                "pulse output quantizes with the plan's S0 (Q = S0/sqrt(12) = %g arcsec); "
                "the spec's Q_arcsec = %g is not used",
                q_from_pulse, Q_arcsec);
  s->notes.push_back(line);
}

// A station turning beyond a gyro's full_scale_deg_s is simulated as the
// model extrapolates (no clipping: the spec gives the range its
// nonlinearity is scaled to, not where the output stops): said, naming the
// stations, for a real gyro would clip or leave its rated range there.
void NoteBeyondFullScale(Simulation* s) {
  const std::vector<const Spec*> gyros =
      s->gyros == 1 ? std::vector<const Spec*>{&s->spec}
                    : std::vector<const Spec*>{&s->triad.axes[0], &s->triad.axes[1], &s->triad.axes[2]};
  double full_scale_deg_s = 0;
  for (const Spec* g : gyros)
    if (g->full_scale_deg_s && (full_scale_deg_s == 0 || *g->full_scale_deg_s < full_scale_deg_s))
      full_scale_deg_s = *g->full_scale_deg_s;
  if (full_scale_deg_s <= 0) return;
  std::string beyond;
  int count = 0;
  for (const Station& st : s->plan.stations) {
    if (!(std::abs(st.table_rate_deg_s) > full_scale_deg_s)) continue;
    if (++count <= 3)
      beyond += (beyond.empty() ? "" : ", ") + st.id + " (" + MessageNumber(st.table_rate_deg_s) + " deg/s)";
  }
  if (count == 0) return;
  if (count > 3) beyond += " and " + std::to_string(count - 3) + " more";
  s->notes.push_back("station " + beyond + " turn" + (count == 1 ? "s" : "") + " beyond the spec's full_scale_deg_s " +
                     MessageNumber(full_scale_deg_s) +
                     ": simulated as the model extrapolates, unclipped (a real gyro would clip or leave its rated "
                     "range there)");
}

}  // namespace

Simulation PrepareSimulation(const Calibration& calibration, Plan plan, const SimulateOptions& options) {
  Simulation s;
  s.plan = std::move(plan);
  s.options = options;
  if (s.plan.sensor == Sensor::kTriad) {
    s.gyros = kTriadAxes;
    s.triad = GyrosAsTriad(calibration);
  } else {
    s.spec = OneGyroSpec(calibration, "it needs a triad's plan (sensor: triad)");
    s.chamber = s.plan.log_chamber;
  }
  std::string why;
  if (!s.options.IsValid(s.plan, &why)) throw Error(s.plan.path, 0, why);
  NotePulseQuantization(&s);
  NoteBeyondFullScale(&s);
  return s;
}

Simulation ReadSimulation(const SimulateRequest& r) {
  const Calibration calibration = ReadCalibration(r.spec_path);
  return PrepareSimulation(calibration, LogPlan(ReadPlan(r.plan_path, r.max_samples), r.station), r.options);
}

void RunSimulation(const Simulation& s, const SampleSink& sink) {
  const Plan& plan = s.plan;
  const int64_t n = plan.TotalSamples();
  SimulatedSample row;
  if (s.gyros == 1) {
    Progress progress("simulate", n);
    SimulateRun(s.spec, plan, s.options, [&](int64_t k, size_t si, double t_s, double v, double T_C, double chamber_C) {
      row.k = k, row.station = si, row.t_s = t_s, row.output[0] = v, row.temp_C = T_C, row.chamber_C = chamber_C;
      sink(row);
      progress.Update(k);
    });
    progress.Finish();
    return;
  }
  Progress progress("simulate", 3 * n);
  const TriadRun run = SimulateTriad(s.triad, plan, s.options, [&](int64_t done, int64_t) { progress.Update(done); });
  for (size_t si = 0; si < plan.stations.size(); ++si) {
    const Station& st = plan.stations[si];
    for (int64_t k = st.first_sample; k < st.first_sample + st.num_samples; ++k) {
      const size_t at = static_cast<size_t>(k);
      row.k = k, row.station = si, row.t_s = plan.SampleTime_s(k), row.temp_C = run.temp_C[at];
      for (int i = 0; i < kTriadAxes; ++i) row.output[i] = run.output[i][at];
      sink(row);
    }
  }
  progress.Finish();
}

void WriteSimulationCsv(const Simulation& s, const std::string& out_path, const std::string& provenance_comment) {
  SimulatedCsv csv(out_path, provenance_comment, s.options.output, s.gyros, s.chamber);
  RunSimulation(s, [&](const SimulatedSample& row) {
    csv.Row(row.t_s, s.plan.stations[row.station].id, row.output.data(), row.temp_C, row.chamber_C);
  });
  csv.Commit();
}

void SimulateToCsv(const Spec& spec, const Plan& plan, const SimulateOptions& options, const std::string& out_path,
                   const std::string& provenance_comment) {
  Calibration one;
  one.gyro = spec;
  WriteSimulationCsv(PrepareSimulation(one, plan, options), out_path, provenance_comment);
}

}  // namespace gyrocal
