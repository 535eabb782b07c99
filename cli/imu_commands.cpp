#include "imu_commands.h"

#include <cstdio>
#include <fstream>

#include "calib/error.h"
#include "calib/units.h"
#include "cli.h"
#include "estimators/imu_fit.h"
#include "io/atomic_file.h"
#include "io/imu_io.h"
#include "io/sha256.h"
#include "report/imu_table.h"

namespace gyrocal::cli {

namespace {

std::string FileSha256(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  Sha256 h;
  std::vector<char> buf(1 << 20);
  while (in) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    h.Update(buf.data(), static_cast<size_t>(in.gcount()));
  }
  return h.HexDigest();
}

}  // namespace

int FitImuAndWrite(const ImuFitRequest& r) {
  const ImuPlan plan = ReadImuPlan(r.plan_path);
  const ImuSamples samples = ReadImuSamples(r.data_path);
  ImuFitOptions options;
  options.select_terms = r.select_terms;
  const ImuFit fit = FitImuSession(plan, samples, options);
  const ImuSpecInfo info{r.plan_path, r.data_path, FileSha256(r.data_path), r.provenance, NowUtc(), r.model, r.serial};
  WriteImuSpec(fit, plan, info, r.out_path, r.format);
  std::fputs(ImuTable(ImuSpecToJson(fit, plan, info), fit).c_str(), stdout);
  PrintNotes(fit.notes);
  std::fprintf(stderr, "gyrocal: wrote %s\n", r.out_path.c_str());
  return 0;
}

int CompensateImuAndWrite(const std::string& spec_path, const std::string& data_path, const std::string& out_path) {
  const std::optional<ImuCalibration> cal = ReadImuCalibration(spec_path);
  if (!cal) throw Error(spec_path, 0, "not an IMU spec (no 'accelerometer' and 'imu_session' sections)");
  const ImuSamples s = ReadImuSamples(data_path);
  if (s.acc_unit != cal->acc_unit || s.rate_unit != cal->rate_unit)
    throw Error(data_path, 0,
                std::string("the log's units (acc ") + AccelUnitSuffix(s.acc_unit) + ", rate " +
                    GyroUnitSuffix(s.rate_unit) + ") differ from the spec's (acc " + AccelUnitSuffix(cal->acc_unit) +
                    ", rate " + GyroUnitSuffix(cal->rate_unit) + ")");
  std::string out = "time_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2,rate_x_deg_s,rate_y_deg_s,rate_z_deg_s\n";
  char line[256];
  for (size_t k = 0; k < s.size(); ++k) {
    Eigen::Vector3d f, w;
    CompensateImuSample(*cal, {s.acc[0][k], s.acc[1][k], s.acc[2][k]}, {s.rate[0][k], s.rate[1][k], s.rate[2][k]},
                        &f, &w);
    w *= units::RadToDeg(1.0);
    std::snprintf(line, sizeof line, "%.6f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", s.t_s[k], f(0), f(1), f(2), w(0), w(1),
                  w(2));
    out += line;
  }
  WriteFileAtomic(out_path, out);
  std::fprintf(stderr, "gyrocal: wrote %s (%zu rows)\n", out_path.c_str(), s.size());
  return 0;
}

}  // namespace gyrocal::cli
