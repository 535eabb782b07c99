// gyrocal compensate --spec S --data D --out C.csv [--plan P] [--S0-arcsec-per-pulse X]
#include <cstdio>

#include "io/compensate_csv.h"
#include "calib/error.h"
#include "calib/kinematics.h"
#include "calib/model.h"
#include "calib/plan.h"
#include "calib/spec.h"
#include "cli.h"
#include "io/calibration_io.h"

namespace gyrocal::cli {
namespace {

// Per station, the mean raw and compensated rate and, with a plan, the
// reference: the mean rate about the input axis IA (the spec's misalignment),
// which is what compensation recovers (about IRA it would differ by the cos
// loss and, off the table axis, by the whole cross-axis rate).
void PrintSummary(const Spec& spec, const Plan* plan, const CompensateSummary& summary) {
  std::printf("%-14s %10s %16s %16s", "station", "samples", "raw_deg_h", "compensated_deg_h");
  if (plan) std::printf(" %16s %12s", "IA_ref_deg_h", "comp-ref");
  std::printf("\n");
  const ModelBlocks blocks = spec.Blocks();
  const Eigen::Vector3d ia_RA = InputAxis_RA(blocks.mis);
  for (const auto& st : summary.stations) {
    const double raw = st.sum_raw_deg_h / st.rows, comp = st.sum_compensated_deg_h / st.rows;
    std::printf("%-14s %10lld %16.6f %16.6f", st.id.empty() ? "(all)" : st.id.c_str(),
                static_cast<long long>(st.rows), raw, comp);
    const int si = plan ? plan->FindStation(st.id) : -1;
    if (si >= 0) {
      const Station& ps = plan->stations[si];
      const StationKinematics kin(*plan, ps);
      const double ref = InertialInput_deg_h(ia_RA, kin.MeanOmega_RA_deg_h(0.0, 1.0 / plan->sample_rate_hz, st.rows));
      std::printf(" %16.6f %12.6f", ref, comp - ref);
    }
    std::printf("\n");
  }
}

}  // namespace

int RunCompensate(int argc, char** argv) {
  po::options_description desc("options");
  std::string spec_path, data_path, out_path, plan_path;
  CompensateOptions options;
  desc.add_options()
      ("spec", po::value(&spec_path)->required(), "gyro spec (YAML or JSON)")
      ("data", po::value(&data_path)->required(), "raw data CSV")
      ("out", po::value(&out_path)->required(), "compensated CSV")
      ("plan", po::value(&plan_path), "test plan: pulse size, and a reference rate per station in the summary")
      ("S0-arcsec-per-pulse", po::value<double>(), "pulse size for pulses data without a plan")
      ("dTdt-window-s", po::value(&options.dTdt_window_s)->default_value(60.0),
       "full width of the centred window that gives dT/dt from temp_C");
  po::variables_map vm;
  if (!ParseOptions(argc, argv, "gyrocal compensate --spec S --data D --out C.csv", desc, &vm)) return 0;
  const Calibration spec = ReadCalibration(spec_path);
  const std::optional<Plan> plan = ReadCompensationPlan(spec, plan_path, PlanMaxSamples());
  if (vm.count("S0-arcsec-per-pulse")) options.S0_arcsec_per_pulse = vm["S0-arcsec-per-pulse"].as<double>();
  const CompensateSummary summary = CompensateCalibrationCsv(spec, data_path, out_path, plan ? &*plan : nullptr,
                                                             options, ProvenanceLine(argc, argv));
  for (const std::string& note : summary.notes) std::fprintf(stderr, "gyrocal: note: %s\n", note.c_str());
  if (spec.sensor != Sensor::kSingle) {  // its rates in unit axes; no table of station means
    SayWritten("gyrocal: wrote %s: %lld rows%s\n", out_path.c_str(), static_cast<long long>(summary.rows),
               spec.sensor == Sensor::kTriad ? ", rates in unit axes" : "");
    return 0;
  }
  PrintSummary(spec.gyro, plan ? &*plan : nullptr, summary);
  SayWritten("gyrocal: wrote %s: %lld rows\n", out_path.c_str(), static_cast<long long>(summary.rows));
  return 0;
}

}  // namespace gyrocal::cli
