// cli.h: what the subcommands share. Each subcommand is one short file.
#pragma once

#include <boost/program_options.hpp>

#include <string>
#include <vector>

#include "calib/params.h"

namespace gyrocal {
struct Plan;
}

namespace gyrocal::cli {

namespace po = boost::program_options;

// Parses argv into vm; prints help and returns false for --help. Throws
// po::error for bad usage (main turns it into exit 2).
bool ParseOptions(int argc, char** argv, const std::string& usage, const po::options_description& desc,
                  po::variables_map* vm);

// "gyrocal <cmd>" provenance line for output headers.
// left_out: options (with their values) that do not change the result and
// are not for the record, such as an internal --reference.
std::string ProvenanceLine(int argc, char** argv, const std::vector<std::string>& left_out = {});

// --fix NAME[=VALUE] and --free NAME (both repeatable), for fit and plan check.
struct TermOptions {
  std::vector<std::string> fix, free;
  void AddTo(po::options_description* desc);
  // The plan's fit keys, each overridden by the command line's setting of
  // the same term. Throws Error for an unknown name.
  TermSettings Merged(const Plan& plan) const;
};

int RunSimulate(int argc, char** argv);
int RunCompensate(int argc, char** argv);
int RunFit(int argc, char** argv);
int RunPlan(int argc, char** argv);
int RunAllan(int argc, char** argv);
int RunAccept(int argc, char** argv);
int RunExport(int argc, char** argv);
int RunReport(int argc, char** argv);
int RunImport(int argc, char** argv);

}  // namespace gyrocal::cli
