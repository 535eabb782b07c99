#include "imu_commands.h"

#include <cstdio>
#include <fstream>

#include "calib/error.h"
#include "cli.h"
#include "gyrocal/version.h"
#include "estimators/imu_fit.h"
#include "io/atomic_file.h"
#include "io/imu_io.h"
#include "io/sha256.h"
#include "report/imu_table.h"

namespace gyrocal::cli {

int FitImuAndWrite(const ImuFitRequest& r) {
  if (r.data_paths.size() != 1)
    throw Error(r.data_paths.size() > 1 ? r.data_paths[1] : r.plan_path, 0,
                "--data: an IMU session is one log; " + std::to_string(r.data_paths.size()) +
                    " were given (fit each session on its own)");
  const std::string& data_path = r.data_paths.front();
  const ImuPlan plan = ReadImuPlan(r.plan_path);
  const ImuSamples samples = ReadImuSamples(data_path);
  ImuFitOptions options;
  options.select_terms = r.select_terms;
  const ImuFit fit = FitImuSession(plan, samples, options);
  ImuSpecInfo info{r.plan_path, data_path, Sha256OfFile(data_path), r.provenance, NowUtc(), r.model, r.serial};
  info.rows = static_cast<int64_t>(samples.t_s.size()), info.gyrocal_version = GYROCAL_VERSION;
  info.test_date = r.test_date, info.lot = r.lot;
  WriteImuSpec(fit, plan, info, r.out_path, r.format);
  if (!r.plot_path.empty()) {
    WriteFileAtomic(r.plot_path, ImuSessionSvg(fit, samples));
    SayWritten("gyrocal: wrote %s\n", r.plot_path.c_str());
  }
  std::fputs(ImuTable(ImuSpecToJson(fit, plan, info), fit).c_str(), stdout);
  PrintNotes(fit.notes);
  SayWritten("gyrocal: wrote %s\n", r.out_path.c_str());
  return 0;
}

}  // namespace gyrocal::cli
