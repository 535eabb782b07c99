// gyrocal export --spec S --to kalibr|matlab|json --out F [--update-rate-hz R] [--rostopic T]
// [--accelerometer-noise ND,RW] [--strict]
#include <cstdio>

#include "io/atomic_file.h"
#include "calib/error.h"
#include "report/export.h"
#include "cli.h"
#include "io/calibration_io.h"

namespace gyrocal::cli {

int RunExport(int argc, char** argv) {
  po::options_description desc("options");
  std::string spec_path, to, out_path;
  ExportOptions options;
  desc.add_options()
      ("spec", po::value(&spec_path)->required(), "spec")
      ("to", po::value(&to)->required(), "kalibr, matlab or json")
      ("out", po::value(&out_path)->required(), "output file")
      ("update-rate-hz", po::value<double>(), "IMU sample rate, for kalibr")
      ("rostopic", po::value(&options.rostopic)->default_value("/imu0"), "rostopic, for kalibr")
      ("accelerometer-noise", po::value<std::string>(),
       "ND,RW: the accelerometers' noise density (m/s^2/sqrt(Hz)) and random walk (m/s^3/sqrt(Hz)), for kalibr; "
       "written as supplied, not measured")
      ("accel-noise-density", po::value<double>(), "accelerometer noise density, m/s^2/sqrt(Hz), for kalibr")
      ("accel-random-walk", po::value<double>(), "accelerometer random walk, m/s^3/sqrt(Hz), for kalibr")
      ("strict", po::bool_switch(&options.strict),
       "refuse an undetermined K for kalibr (each gyro's, for a triad) instead of writing its upper bound");
  po::variables_map vm;
  if (!ParseOptions(argc, argv, "gyrocal export --spec S --to kalibr|matlab|json --out F", desc, &vm)) return 0;
  ExportFormat format;
  if (to == "kalibr") format = ExportFormat::kKalibr;
  else if (to == "matlab") format = ExportFormat::kMatlab;
  else if (to == "json") format = ExportFormat::kJson;
  else throw Error("--to: '" + to + "' is not kalibr, matlab or json");
  for (const char* kalibr_only : {"update-rate-hz", "accelerometer-noise", "accel-noise-density", "accel-random-walk"})
    if (vm.count(kalibr_only) && format != ExportFormat::kKalibr)
      throw Error(std::string("--") + kalibr_only + ": an option of --to kalibr only (" + to + " has no such field)");
  if (vm.count("update-rate-hz")) options.update_rate_hz = vm["update-rate-hz"].as<double>();
  if (vm.count("accelerometer-noise") && (vm.count("accel-noise-density") || vm.count("accel-random-walk")))
    throw Error("--accelerometer-noise gives both accelerometer terms: not with --accel-noise-density or "
                "--accel-random-walk");
  if (vm.count("accelerometer-noise")) ParseAccelerometerNoise(vm["accelerometer-noise"].as<std::string>(), &options);
  if (vm.count("accel-noise-density")) options.accel_noise_density = vm["accel-noise-density"].as<double>();
  if (vm.count("accel-random-walk")) options.accel_random_walk = vm["accel-random-walk"].as<double>();
  WriteFileAtomic(out_path, ExportCalibration(ReadCalibration(spec_path), format, options));
  SayWritten("gyrocal: wrote %s\n", out_path.c_str());
  return 0;
}

}  // namespace gyrocal::cli
