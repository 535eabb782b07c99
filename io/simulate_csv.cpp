#include "io/simulate_csv.h"

#include "io/atomic_file.h"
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
