// fit_files.h: a calibration run from files, as `gyrocal fit` and Python's
// gyrocal.fit both run it. One dispatch on the sensor kind (one gyro, a
// triad, an IMU without a table) and one set of checks for every caller;
// the callers parse their arguments, write or return the spec and print.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "calib/imu.h"
#include "calib/params.h"
#include "calib/plan.h"
#include "calib/spec.h"
#include "calib/triad.h"
#include "estimators/campaign.h"
#include "estimators/fit.h"
#include "estimators/imu_fit.h"
#include "estimators/triad_fit.h"

namespace gyrocal {

struct FitRequest {
  std::string plan_path;
  std::vector<std::string> data_paths;  // runs of the plan, and any station's own log (its data:)
  std::string nominal_path;             // empty: none (a triad's: a triad's spec or one gyro's for all three)
  // The spec to be written, refused when it is one of the plan's own logs;
  // empty: none (Python returns the spec).
  std::string out_path;
  // The callers' names for their arguments in messages: "--" for the
  // program (--data, --exclude, --fix, --free, --out), "" for Python.
  std::string option_prefix = "--";
  double max_samples = kDefaultMaxSamples;  // a plan implying more samples is refused
  FitOptions options;                       // loss and iterations; the terms are the plan's merged with fix/free
  bool select_terms = true;                 // false: every term the plan determines (--all-terms)
  std::vector<std::string> fix, free;       // --fix NAME[=VALUE], --free NAME (a triad's: x.KEY, all.KEY or KEY)
  std::optional<double> clip_outliers_k;    // --clip-outliers; none: the plan's
  std::vector<std::string> exclude;         // --exclude ID[:T0-T1], after the plan's fit.exclude
  double bin_s = 60.0;                      // bin length where the temperature moves, s
  bool accept_misfit = false;
  Provenance provenance;  // the caller's: the command line or "gyrocal.fit (Python)", the time, test date and lot
};

enum class FitKind { kGyro, kTriad, kImu };

struct FitOutcome {
  FitKind kind = FitKind::kGyro;
  bool converged = false;
  // When not converged: where ("PATH" or "gyro x, PATH") and the solver's report.
  std::string failed_where, solver_report;
  // One gyro and a triad: the plan (its own logs located), and the options
  // the fit ran with (the terms merged).
  Plan plan;
  FitOptions options;
  CampaignFit campaign;    // kGyro
  TriadCampaignFit triad;  // kTriad
  // kImu: the session's plan, its one log and samples, and the fit.
  ImuPlan imu_plan;
  std::string imu_data_path;
  ImuSamples imu_samples;
  ImuFit imu;
  // The fit's notes ("WARNING: ..." ones as warnings); a triad's each named
  // by its gyro ("gyro x: ...").
  std::vector<std::string> notes;
};

// Reads the plan (an IMU session's when it says sensor: imu), the nominal,
// the data and each station's own log, checks them and fits. Throws Error
// for input problems, before the fit where they can be found there.
FitOutcome FitFiles(const FitRequest& request);

// The plan's fit keys, each overridden by the caller's setting of the same
// term (fix/free, named prefix + "fix"/"free" in messages). Throws Error for
// an unknown name and for a term set twice. A triad's plan: its fit_terms.
TermSettings MergedTerms(const Plan& plan, const std::vector<std::string>& fix, const std::vector<std::string>& free,
                         const std::string& option_prefix = "--");
// A triad's plan: each gyro's, from the plan's fit keys then the caller's
// (x.KEY, all.KEY or KEY; calib/triad.h TriadTermSettings).
std::array<TermSettings, 3> MergedTriadTerms(const Plan& plan, const std::vector<std::string>& fix,
                                             const std::vector<std::string>& free,
                                             const std::string& option_prefix = "--");

// The nominal spec, when a path is given: its temperature terms must refer
// to the plan's T_ref.
std::optional<Spec> ReadNominal(const std::string& path, const Plan& plan);
// A triad's nominal (a triad's spec, or one gyro's for all three), when a
// path is given, at the plan's T_ref.
std::optional<TriadSpec> ReadTriadNominal(const std::string& path, const Plan& plan);

// Gyro i's notes of a triad's fit, each named by its gyro.
std::vector<std::string> TriadAxisNotes(const TriadSpec& spec, int axis);

}  // namespace gyrocal
