// gyrocal simulate --spec S --plan P --out D.csv [--seed N] [--output KIND] [--no-noise]
#include <cstdio>

#include "io/csv.h"
#include "calib/error.h"
#include "calib/plan.h"
#include "calib/simulate.h"
#include "calib/spec.h"
#include "cli.h"
#include "io/plan_io.h"
#include "io/spec_io.h"
#include "io/simulate_csv.h"
#include "io/calibration_io.h"
#include "calib/output_kind.h"

namespace gyrocal::cli {

int RunSimulate(int argc, char** argv) {
  po::options_description desc("options");
  std::string spec_path, plan_path, out_path, output = "rate_deg_h", station;
  uint64_t seed = 1;
  desc.add_options()
      ("spec", po::value(&spec_path)->required(), "gyro spec (YAML or JSON)")
      ("plan", po::value(&plan_path)->required(), "test plan (YAML)")
      ("out", po::value(&out_path)->required(), "output CSV")
      ("seed", po::value(&seed)->default_value(1), "random seed (the run is a function of it)")
      ("output", po::value(&output)->default_value("rate_deg_h"),
       "output column: rate_deg_h, rate_deg_s, rate_rad_s, dtheta_deg or pulses")
      ("no-noise", "deterministic model only (no random drift, no quantization)")
      ("station", po::value(&station),
       "write this station alone, as its own log (the plan's data:) holds it; without it a plan's stations "
       "with their own log are left out of --out");
  po::variables_map vm;
  if (!ParseOptions(argc, argv, "gyrocal simulate --spec S --plan P --out D.csv [--seed N]", desc, &vm))
    return 0;
  const auto kind = OutputKindFromColumn(output);
  if (!kind) throw Error("--output: unknown output column '" + output + "'");
  const Calibration spec_file = ReadCalibration(spec_path);
  const Plan plan = LogPlan(ReadCommandPlan(plan_path), station);
  SimulateOptions options;
  options.seed = seed;
  options.output = *kind;
  options.noise = vm.count("no-noise") == 0;
  if (plan.sensor == Sensor::kTriad) {  // a triad's spec, or one gyro's spec for all three
    SimulateTriadToCsv(GyrosAsTriad(spec_file), plan, options, out_path, ProvenanceLine(argc, argv) + " (seed " + std::to_string(seed) + ")");
    SayWritten("gyrocal: wrote %s: %lld samples of 3 gyros in %zu stations\n", out_path.c_str(),
                 static_cast<long long>(plan.TotalSamples()), plan.stations.size());
    return 0;
  }
  const Spec& spec = OneGyroSpec(spec_file, "it needs a triad's plan (sensor: triad)");
  if (*kind == OutputKind::kPulses && spec.Noise(kQ_arcsec) > 0 && plan.S0_arcsec_per_pulse) {
    const double q_from_pulse = *plan.S0_arcsec_per_pulse / std::sqrt(12.0);
    if (std::abs(q_from_pulse - spec.Noise(kQ_arcsec)) > 0.01 * spec.Noise(kQ_arcsec))
      std::fprintf(stderr,
                   "gyrocal: note: pulse output quantizes with the plan's S0 (Q = S0/sqrt(12) = %g arcsec); "
                   "the spec's Q_arcsec = %g is not used\n",
                   q_from_pulse, spec.Noise(kQ_arcsec));
  }
  SimulateToCsv(spec, plan, options, out_path,
                ProvenanceLine(argc, argv) + " (seed " + std::to_string(seed) + ")");
  SayWritten("gyrocal: wrote %s: %lld samples in %zu stations\n", out_path.c_str(),
               static_cast<long long>(plan.TotalSamples()), plan.stations.size());
  return 0;
}

}  // namespace gyrocal::cli
