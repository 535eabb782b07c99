#include "imu_commands.h"

#include <cstdio>

#include "cli.h"
#include "gyrocal/version.h"
#include "io/atomic_file.h"
#include "io/imu_io.h"
#include "io/sha256.h"
#include "report/imu_table.h"

namespace gyrocal::cli {

int WriteImuFit(const FitOutcome& fit, const ImuWriteRequest& r) {
  const std::string& data_path = fit.imu_data_path;
  ImuSpecInfo info{r.plan_path, data_path, Sha256OfFile(data_path), r.provenance, NowUtc(), r.model, r.serial};
  info.rows = static_cast<int64_t>(fit.imu_samples.t_s.size()), info.gyrocal_version = GYROCAL_VERSION;
  info.test_date = r.test_date, info.lot = r.lot;
  WriteImuSpec(fit.imu, fit.imu_plan, info, r.out_path, r.format);
  if (!r.plot_path.empty()) {
    WriteFileAtomic(r.plot_path, ImuSessionSvg(fit.imu, fit.imu_samples));
    SayWritten("gyrocal: wrote %s\n", r.plot_path.c_str());
  }
  std::fputs(ImuTable(ImuSpecToJson(fit.imu, fit.imu_plan, info), fit.imu).c_str(), stdout);
  PrintNotes(fit.notes);
  SayWritten("gyrocal: wrote %s\n", r.out_path.c_str());
  return 0;
}

}  // namespace gyrocal::cli
