#include "io/simulate_csv.h"

#include "io/atomic_file.h"
#include "io/csv.h"
#include "io/number.h"
#include "io/progress.h"

namespace gyrocal {

void SimulateToCsv(const Spec& spec, const Plan& plan, const SimulateOptions& options,
                   const std::string& out_path, const std::string& provenance_comment) {
  AtomicOutput out(out_path);
  std::string buf;
  buf.reserve(1 << 21);
  if (!provenance_comment.empty()) buf += "# " + provenance_comment + "\n";
  buf += "time_s,station,";
  buf += InfoOf(options.output).column;
  // temperature.log_chamber: the chamber's temperature beside the gyro's.
  const bool chamber = plan.log_chamber;
  buf += chamber ? ",temp_C,temp_chamber_C\n" : ",temp_C\n";
  Progress progress("simulate", plan.TotalSamples());
  SimulateRun(spec, plan, options,
              [&](int64_t k, size_t si, double t_s, double value, double temp_C, double chamber_C) {
                AppendDouble(&buf, t_s);
                buf += ',';
                buf += plan.stations[si].id;
                buf += ',';
                AppendDouble(&buf, value);
                buf += ',';
                AppendDouble(&buf, temp_C);
                if (chamber) {
                  buf += ',';
                  AppendDouble(&buf, chamber_C);
                }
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

void SimulateTriadToCsv(const TriadSpec& spec, const Plan& triad_plan, const SimulateOptions& options,
                        const std::string& out_path, const std::string& provenance_comment) {
  Progress progress("simulate", 3 * triad_plan.TotalSamples());
  const TriadRun run = SimulateTriad(spec, triad_plan, options, [&](int64_t done, int64_t) { progress.Update(done); });
  AtomicOutput out(out_path);
  std::string buf;
  if (!provenance_comment.empty()) buf += "# " + provenance_comment + "\n";
  buf += "time_s,station";
  for (const char* a : kTriadAxisNames) buf += "," + AxisColumn(InfoOf(options.output).column, a);
  buf += ",temp_C\n";
  for (size_t si = 0; si < triad_plan.stations.size(); ++si) {
    const Station& st = triad_plan.stations[si];
    for (int64_t k = st.first_sample; k < st.first_sample + st.num_samples; ++k) {
      AppendDouble(&buf, triad_plan.SampleTime_s(k));
      buf += ',' + st.id;
      for (int i = 0; i < kTriadAxes; ++i) {
        buf += ',';
        AppendDouble(&buf, run.output[i][static_cast<size_t>(k)]);
      }
      buf += ',';
      AppendDouble(&buf, run.temp_C[static_cast<size_t>(k)]);
      buf += '\n';
      if (buf.size() > (1 << 20)) {
        out.Write(buf);
        buf.clear();
      }
    }
  }
  out.Write(buf);
  progress.Finish();
  out.Commit();
}

}  // namespace gyrocal
