// gyrocal simulate --spec S --plan P --out D.csv [--seed N] [--output KIND] [--no-noise]
#include <cstdio>

#include "calib/error.h"
#include "calib/output_kind.h"
#include "cli.h"
#include "pipeline/simulate_files.h"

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
  SimulateRequest request;
  request.spec_path = spec_path, request.plan_path = plan_path, request.station = station;
  request.max_samples = PlanMaxSamples();
  request.options.seed = seed;
  request.options.output = *kind;
  request.options.noise = vm.count("no-noise") == 0;
  const Simulation sim = ReadSimulation(request);
  for (const std::string& note : sim.notes) std::fprintf(stderr, "gyrocal: note: %s\n", note.c_str());
  WriteSimulationCsv(sim, out_path, ProvenanceLine(argc, argv) + " (seed " + std::to_string(seed) + ")");
  SayWritten(sim.gyros == 1 ? "gyrocal: wrote %s: %lld samples in %zu stations\n"
                            : "gyrocal: wrote %s: %lld samples of 3 gyros in %zu stations\n",
             out_path.c_str(), static_cast<long long>(sim.plan.TotalSamples()), sim.plan.stations.size());
  return 0;
}

}  // namespace gyrocal::cli
