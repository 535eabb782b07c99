#include "pipeline/import_files.h"

#include "calib/error.h"
#include "io/imu_io.h"
#include "io/plan_io.h"

namespace gyrocal {

ImportOutcome ImportFiles(const ImportRequest& r) {
  if (IsImuPlanFile(r.plan_path))
    throw Error(r.plan_path, 0,
                "an IMU session (sensor: imu) is not cut into stations by import: fit reads its log as it is "
                "(gyrocal fit --plan " + r.plan_path + " --data LOG; docs/imu.md)");
  ImportOutcome out;
  out.plan = ReadPlan(r.plan_path, r.max_samples);
  out.sensor = out.plan.sensor;
  std::vector<ColumnMapping> mapping = ParseColumnMap(r.columns);
  ApplyScales(r.scales, &mapping);
  const LogSyntax syntax = ParseLogSyntax(r.delimiter, r.decimal, r.skip_lines);
  if (out.sensor == Sensor::kTriad) {  // one log of three gyro columns
    if (r.in_paths.size() != 1) throw Error(r.option_prefix + "in: a triad's import takes one log");
    out.triad = ImportTriadLog(out.plan, r.in_paths[0], mapping, syntax);
    return out;
  }
  out.gyro = ImportLogs(out.plan, r.in_paths, mapping, syntax);
  return out;
}

}  // namespace gyrocal
