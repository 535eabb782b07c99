// cli.h: what the subcommands share. Each subcommand is one short file.
#pragma once

#include <boost/program_options.hpp>

#include <limits>
#include <optional>
#include <functional>
#include <string>
#include <vector>

#include "calib/params.h"
#include "calib/plan.h"
#include "calib/spec.h"
#include "estimators/allan.h"
#include "estimators/fit.h"
#include "io/atomic_file.h"

namespace gyrocal {
struct Plan;
struct ObservationOptions;
}

namespace gyrocal::cli {

namespace po = boost::program_options;

// Parses argv into vm; prints help and returns false for --help. Throws
// po::error for bad usage (main turns it into exit 2), and Error when an
// output (--out, --report, --plot, --spec-out) is the same file as an input
// or as another output: before any work, nothing written.
bool ParseOptions(int argc, char** argv, const std::string& usage, const po::options_description& desc,
                  po::variables_map* vm);

// The files the named options give (each a string or a list of strings).
std::vector<NamedPath> NamedPaths(const po::variables_map& vm, const std::vector<std::string>& names);

// The plan a command reads, refused past --max-samples (default 2e9): a plan
// whose samples are out of proportion is refused at once, naming its station.
double& PlanMaxSamples();
Plan ReadCommandPlan(const std::string& path);

// "gyrocal: wrote ..." lines, printed by main once the run's outputs are all
// in place (io/atomic_file.h OutputTransaction), never for an output that a
// later failure kept out.
void SayWritten(const char* format, ...) __attribute__((format(printf, 1, 2)));
void PrintWritten();
// Work that reads a run's outputs in place (fit --db registers the spec
// written): main runs it after the outputs are committed, and an Error it
// throws exits 2.
void AfterOutputs(std::function<void()> work);
// "gyrocal: WHERE: the fit did not converge: REPORT; nothing written" on
// stderr, and the exit code 1.
int NotConverged(const std::string& where, const std::string& solver_report);
void RunAfterOutputs();

// "gyrocal <cmd>" provenance line for output headers.
// left_out: options (with their values) that do not change the result and
// are not for the record, such as an internal --reference.
std::string ProvenanceLine(int argc, char** argv, const std::vector<std::string>& left_out = {});

// --fix NAME[=VALUE] and --free NAME (both repeatable), for fit and plan check.
struct TermOptions {
  std::vector<std::string> fix, free;
  void AddTo(po::options_description* desc);
  // The plan's fit keys, each overridden by the command line's setting of
  // the same term (pipeline/fit_files.h MergedTerms). Throws Error for an
  // unknown name.
  TermSettings Merged(const Plan& plan) const;
  // A triad's plan: each gyro's, from the plan's fit keys then the command
  // line's (x.KEY, all.KEY or KEY; pipeline/fit_files.h MergedTriadTerms).
  std::array<TermSettings, 3> MergedTriad(const Plan& plan) const;
};

// --spec NOMINAL, or --nominal NOMINAL (gyrocal fit's name for the same
// file), for plan check and plan design: one of the two is the path.
struct NominalSpecOption {
  std::string spec, nominal;
  void AddTo(po::options_description* desc, const char* what);
  // Throws Error when neither or both are given.
  std::string Path() const;
};

// --taus: octave, decade, all, or a list t1,t2,... of positive seconds.
// Throws Error for a bad list.
void ParseTauChoice(const std::string& text, TauSpacing* spacing, std::vector<double>* list_s);

// --clip-outliers K and --exclude ID[:T0-T1] (repeatable), for fit.
struct DataOptions {
  double clip_outliers_k = std::numeric_limits<double>::quiet_NaN();  // NaN: not given
  std::vector<std::string> exclude;
  void AddTo(po::options_description* desc);
  // The clip, when given (the fit merges the exclusions with the plan's
  // fit.exclude: pipeline/fit_files.h).
  std::optional<double> Clip() const;
};

// --time-unit s|ms|us|ns: the time column's units in a second (1 to 1e9).
double ParseTimeUnit(const std::string& unit);
// --loss none|huber|cauchy.
FitOptions::Loss ParseLoss(const std::string& loss);
// A spec's notes on stderr: "WARNING: ..." ones as warnings.
void PrintNotes(const std::vector<std::string>& notes);
// The time now, ISO 8601 UTC.
std::string NowUtc();

int RunSimulate(int argc, char** argv);
int RunCompensate(int argc, char** argv);
int RunFit(int argc, char** argv);
int RunPlan(int argc, char** argv);
int RunPlanDesign(int argc, char** argv);  // plan design (cmd_plan_design.cpp)
int RunAllan(int argc, char** argv);
int RunAccept(int argc, char** argv);
int RunExport(int argc, char** argv);
int RunReport(int argc, char** argv);
int RunImport(int argc, char** argv);
int RunFleet(int argc, char** argv);

}  // namespace gyrocal::cli
