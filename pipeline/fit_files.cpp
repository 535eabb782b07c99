#include "pipeline/fit_files.h"

#include <utility>

#include "calib/error.h"
#include "calib/observations.h"
#include "io/calibration_io.h"
#include "io/imu_io.h"
#include "io/observations_io.h"
#include "io/own_logs.h"
#include "io/plan_io.h"
#include "io/spec_io.h"

namespace gyrocal {

namespace {

void RefuseRepeatedSettings(const std::vector<std::string>& fix, const std::vector<std::string>& free,
                            const std::string& prefix) {
  std::vector<GivenSetting> given;
  for (const std::string& f : fix) given.push_back({f, prefix + "fix"});
  for (const std::string& f : free) given.push_back({f, prefix + "free"});
  RefuseRepeatedTerms(given);
}

// The options of a table's fit that an IMU session's fit has no use for:
// refused by name, never ignored (an --exclude that leaves the spec as it
// was would look applied).
void RefuseOptionsAnImuFitDoesNotUse(const FitRequest& r) {
  const FitOptions table;
  std::vector<std::string> unused;
  if (!r.exclude.empty()) unused.push_back(r.option_prefix + "exclude");
  if (!r.fix.empty()) unused.push_back(r.option_prefix + "fix");
  if (!r.free.empty()) unused.push_back(r.option_prefix + "free");
  const bool python = r.option_prefix.empty();  // its keyword names
  if (r.clip_outliers_k) unused.push_back(r.option_prefix + (python ? "clip_outliers" : "clip-outliers"));
  if (r.bin_s != FitRequest{}.bin_s) unused.push_back(r.option_prefix + (python ? "bin_s" : "bin-s"));
  if (r.options.loss != table.loss || r.options.loss_scale != table.loss_scale)
    unused.push_back(r.option_prefix + "loss");
  if (r.options.max_iterations != table.max_iterations)
    unused.push_back(r.option_prefix + (python ? "max_iterations" : "max-iterations"));
  if (!r.nominal_path.empty()) unused.push_back(r.option_prefix + "nominal");
  if (unused.empty()) return;
  std::string list;
  for (const std::string& u : unused) list += (list.empty() ? "" : ", ") + u;
  throw Error(r.plan_path, 0,
              "an IMU session's fit (sensor: imu) does not use " + list +
                  ": its poses and turns are found in the log, its terms are the plan's (g_sensitivity); nothing "
                  "written");
}

// An IMU session without a table: one log, fitted with the session's plan.
void FitImu(const FitRequest& r, FitOutcome* out) {
  RefuseOptionsAnImuFitDoesNotUse(r);
  if (r.data_paths.size() != 1)
    throw Error(r.data_paths.size() > 1 ? r.data_paths[1] : r.plan_path, 0,
                r.option_prefix + "data: an IMU session is one log; " + std::to_string(r.data_paths.size()) +
                    " were given (fit each session on its own)");
  out->kind = FitKind::kImu;
  out->imu_data_path = r.data_paths.front();
  out->imu_plan = ReadImuPlan(r.plan_path);
  out->imu_samples = ReadImuSamples(out->imu_data_path);
  // A log that names its stations is a Ferraris session's: a free rotation
  // would ignore the names and fit its turns as poses by hand (an ia of
  // 0 +/- 980 mrad, exit 0).
  if (out->imu_plan.procedure == ImuProcedure::kFreeRotation && !out->imu_samples.station.empty())
    throw Error(out->imu_data_path, 1,
                "the log has a station column (a known_rotations session's holds and turns), and the plan's "
                "procedure is free_rotation, which finds poses in the data and would ignore it: fit it with "
                "procedure: known_rotations and its stations, or leave the column out");
  ImuFitOptions options;
  options.select_terms = r.select_terms;
  out->imu = FitImuSession(out->imu_plan, out->imu_samples, options);
  out->converged = true;
  out->notes = out->imu.notes;
}

// Each run once: the same log given twice (or a copy of it) would count its
// samples twice, every sigma then sqrt(2) too small.
std::vector<Observations> EachLogOnce(std::vector<Observations> runs) {
  for (size_t i = 0; i < runs.size(); ++i)
    for (size_t j = 0; j < i; ++j)
      if (!runs[i].sha256.empty() && runs[i].sha256 == runs[j].sha256)
        throw Error(runs[i].data_path, 0,
                    "the same log as " + runs[j].data_path + " (SHA-256 " + runs[i].sha256.substr(0, 16) +
                        "...): a run given twice counts its samples twice, every sigma sqrt(2) too small; give each "
                        "run once");
  return runs;
}

void FitTriad(const FitRequest& r, const std::vector<std::string>& runs, CampaignInputs in, FitOutcome* out) {
  out->kind = FitKind::kTriad;
  const std::array<TermSettings, kTriadAxes> terms = MergedTriadTerms(out->plan, r.fix, r.free, r.option_prefix);
  const std::optional<TriadSpec> nominal = ReadTriadNominal(r.nominal_path, out->plan);
  std::array<const Spec*, kTriadAxes> nominal_axes{};
  for (int i = 0; i < kTriadAxes; ++i)
    if (nominal) nominal_axes[i] = &nominal->axes[i];
  in.nominal = nullptr;  // each gyro's: nominal_axes
  std::array<std::vector<Observations>, 3> observations =
      ReadTriadObservations(out->plan, runs, in.observation_options);
  observations[0] = EachLogOnce(std::move(observations[0]));
  out->triad = FitTriadCampaign(in, nominal_axes, std::move(observations), &terms);
  out->converged = out->triad.converged;
  if (!out->converged) {
    const CampaignFit& failed = out->triad.axes[out->triad.failed_axis];
    out->failed_where = std::string("gyro ") + kTriadAxisNames[out->triad.failed_axis] + ", " + failed.failed_data_path;
    out->solver_report = failed.solver_report;
    return;
  }
  for (int i = 0; i < kTriadAxes; ++i)
    for (std::string& n : TriadAxisNotes(out->triad.spec, i)) out->notes.push_back(std::move(n));
}

}  // namespace

TermSettings MergedTerms(const Plan& plan, const std::vector<std::string>& fix, const std::vector<std::string>& free,
                         const std::string& option_prefix) {
  if (plan.sensor == Sensor::kTriad) return plan.fit_terms;  // each gyro's: MergedTriadTerms
  RefuseRepeatedSettings(fix, free, option_prefix);
  TermSettings given{};
  for (const std::string& f : fix) ApplyFixSetting(f, option_prefix + "fix", &given);
  for (const std::string& f : free) ApplyFreeSetting(f, option_prefix + "free", &given);
  TermSettings merged = plan.fit_terms;
  for (size_t k = 0; k < merged.size(); ++k)
    if (given[k].mode != TermMode::kAuto) merged[k] = given[k];
  return merged;
}

std::array<TermSettings, 3> MergedTriadTerms(const Plan& plan, const std::vector<std::string>& fix,
                                             const std::vector<std::string>& free, const std::string& option_prefix) {
  RefuseRepeatedSettings(fix, free, option_prefix);
  std::vector<std::string> all_fix = plan.triad_fix, all_free = plan.triad_free;
  all_fix.insert(all_fix.end(), fix.begin(), fix.end());
  all_free.insert(all_free.end(), free.begin(), free.end());
  return TriadTermSettings(plan.fit_terms, all_fix, all_free, option_prefix + "fix/" + option_prefix + "free");
}

namespace {

// A nominal's temperature terms refer to its T_ref: the plan's, or refused.
void CheckNominalTRef(const std::string& path, double T_ref_C, const Plan& plan) {
  if (T_ref_C != plan.T_ref_C)
    throw Error(path, 0,
                "T_ref_C " + MessageNumber(T_ref_C) + " differs from the plan's " + MessageNumber(plan.T_ref_C) +
                    ": the temperature terms would refer to another reference");
}

}  // namespace

std::optional<Spec> ReadNominal(const std::string& path, const Plan& plan) {
  if (path.empty()) return std::nullopt;
  Spec nominal = ReadSpec(path);
  CheckNominalTRef(path, nominal.T_ref_C, plan);
  return nominal;
}

std::optional<TriadSpec> ReadTriadNominal(const std::string& path, const Plan& plan) {
  if (path.empty()) return std::nullopt;
  const TriadSpec t = ReadTriadOrGyroSpec(path);
  CheckNominalTRef(path, t.T_ref_C, plan);
  return t;
}

std::vector<std::string> TriadAxisNotes(const TriadSpec& spec, int axis) {
  std::vector<std::string> notes;
  if (!spec.axes[axis].fit) return notes;
  const std::string who = std::string("gyro ") + kTriadAxisNames[axis] + ": ";
  for (const std::string& n : spec.axes[axis].fit->notes)
    notes.push_back(n.rfind("WARNING: ", 0) == 0 ? "WARNING: " + who + n.substr(9) : who + n);
  return notes;
}

FitOutcome FitFiles(const FitRequest& r) {
  FitOutcome out;
  if (r.data_paths.empty()) throw Error(r.option_prefix + "data: no runs given");
  ObservationOptions obs;
  obs.bin_s = r.bin_s;
  if (r.clip_outliers_k) obs.clip_outliers_k = r.clip_outliers_k;
  std::string why;
  if (!obs.IsValid(&why)) throw Error(why);
  if (IsImuPlanFile(r.plan_path)) {  // sensor: imu, without a table
    FitImu(r, &out);
    return out;
  }
  // A data path named as a station's own log (data:) feeds it; the others are runs.
  PlanLogs logs = LocateOwnLogs(ReadPlan(r.plan_path, r.max_samples), r.data_paths);
  out.plan = std::move(logs.plan);
  const Plan& plan = out.plan;
  if (!r.out_path.empty())  // the plan's data: too is an input
    RefuseOutputsThatAreInputs({{r.option_prefix + "out", r.out_path}}, OwnLogInputs(plan));
  out.options = r.options;
  out.options.terms = MergedTerms(plan, r.fix, r.free, r.option_prefix);
  out.options.select_terms = r.select_terms;
  obs.exclude = MergedExclusions(plan, r.exclude, r.option_prefix + "exclude");
  const std::optional<Spec> nominal = plan.sensor == Sensor::kTriad ? std::nullopt : ReadNominal(r.nominal_path, plan);
  CampaignInputs in;
  in.plan = &plan, in.nominal = nominal ? &*nominal : nullptr, in.options = out.options;
  in.observation_options = obs, in.provenance = r.provenance, in.accept_misfit = r.accept_misfit;
  if (plan.sensor == Sensor::kTriad) {
    FitTriad(r, logs.runs, in, &out);
    return out;
  }
  out.campaign = FitCampaign(in, EachLogOnce(ReadPlanRuns(plan, logs.runs, obs)));
  out.converged = out.campaign.converged;
  if (!out.converged) {
    out.failed_where = out.campaign.failed_data_path, out.solver_report = out.campaign.solver_report;
    return out;
  }
  if (out.campaign.spec.fit) out.notes = out.campaign.spec.fit->notes;
  return out;
}

}  // namespace gyrocal
