#include "imu_commands.h"

#include <cstdio>
#include <fstream>

#include "calib/error.h"
#include "cli.h"
#include "estimators/imu_fit.h"
#include "io/atomic_file.h"
#include "io/imu_io.h"
#include "io/sha256.h"
#include "report/imu_table.h"

namespace gyrocal::cli {

int FitImuAndWrite(const ImuFitRequest& r) {
  const ImuPlan plan = ReadImuPlan(r.plan_path);
  const ImuSamples samples = ReadImuSamples(r.data_path);
  ImuFitOptions options;
  options.select_terms = r.select_terms;
  const ImuFit fit = FitImuSession(plan, samples, options);
  const ImuSpecInfo info{r.plan_path, r.data_path, Sha256OfFile(r.data_path), r.provenance, NowUtc(), r.model, r.serial};
  WriteImuSpec(fit, plan, info, r.out_path, r.format);
  if (!r.plot_path.empty()) {
    WriteFileAtomic(r.plot_path, ImuSessionSvg(fit, samples));
    std::fprintf(stderr, "gyrocal: wrote %s\n", r.plot_path.c_str());
  }
  std::fputs(ImuTable(ImuSpecToJson(fit, plan, info), fit).c_str(), stdout);
  PrintNotes(fit.notes);
  std::fprintf(stderr, "gyrocal: wrote %s\n", r.out_path.c_str());
  return 0;
}

int CompensateImuAndWrite(const std::string& spec_path, const std::string& data_path, const std::string& out_path) {
  const std::optional<ImuCalibration> cal = ReadImuCalibration(spec_path);
  if (!cal) throw Error(spec_path, 0, "not an IMU spec (no 'accelerometer' and 'imu_session' sections)");
  const int64_t rows = CompensateImuCsv(*cal, data_path, out_path);
  std::fprintf(stderr, "gyrocal: wrote %s (%lld rows)\n", out_path.c_str(), static_cast<long long>(rows));
  return 0;
}

}  // namespace gyrocal::cli
