// gyrocal: the command line over the calib and estimators libraries.
#include <csignal>
#include <cstdio>
#include <new>
#include <cstring>
#include <exception>
#include <string>

#include "calib/error.h"
#include "cli.h"
#include "gyrocal/version.h"
#include "io/atomic_file.h"

namespace {

struct Command {
  const char* name;
  int (*run)(int, char**);
  const char* summary;
};

const Command kCommands[] = {
    {"import", gyrocal::cli::RunImport, "a lab's logs cut into the plan's stations: canonical CSV for fit, allan, compensate"},
    {"simulate", gyrocal::cli::RunSimulate, "simulate a gyro run over a plan from a spec"},
    {"fit", gyrocal::cli::RunFit, "fit the IEEE 952 model to test data: a spec with 1-sigmas"},
    {"allan", gyrocal::cli::RunAllan, "Allan deviation of a static run and its IEEE 952 noise terms"},
    {"plan", gyrocal::cli::RunPlan, "plan check: predicted 1-sigmas and undetermined parameters of a plan"},
    {"compensate", gyrocal::cli::RunCompensate, "compensate raw gyro output with a spec"},
    {"report", gyrocal::cli::RunReport, "regenerate the spec sheet (HTML, IEEE 952 layout) from a spec"},
    {"export", gyrocal::cli::RunExport, "a spec for Kalibr (imu.yaml), MATLAB (gyroparams) or as JSON"},
    {"fleet", gyrocal::cli::RunFleet, "the fleet registry: add, list, history (drift, recalibration), lot (Cpk, acceptance)"},
    {"accept", gyrocal::cli::RunAccept, "acceptance test of a spec against limits: PASS 0, FAIL 1, INCONCLUSIVE 3"},
};

void PrintUsage(std::FILE* to) {
  std::fprintf(to, "usage: gyrocal <command> [options]   (gyrocal <command> --help)\n\ncommands:\n");
  for (const auto& c : kCommands) std::fprintf(to, "  %-11s %s\n", c.name, c.summary);
}

}  // namespace

int main(int argc, char** argv) {
  // A file-size limit (ulimit -f) then makes a write fail with EFBIG, which
  // the atomic writer reports, instead of killing the process mid-file.
  std::signal(SIGXFSZ, SIG_IGN);
  gyrocal::InstallOutputCleanup();  // Ctrl-C or kill leaves no temporary behind
  if (argc < 2) {
    PrintUsage(stderr);
    return 2;
  }
  const std::string name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") {
    PrintUsage(stdout);
    return 0;
  }
  if (name == "--version") {
    std::printf("gyrocal %s\n", GYROCAL_VERSION);
    return 0;
  }
  for (const auto& c : kCommands) {
    if (name != c.name) continue;
    try {
      // A command's outputs are put in place together when it returns, and
      // not at all when it throws.
      gyrocal::OutputTransaction outputs;
      const int code = c.run(argc - 1, argv + 1);
      outputs.Commit();
      gyrocal::cli::PrintWritten();
      gyrocal::cli::RunAfterOutputs();
      return code;
    } catch (const gyrocal::Error& e) {
      std::fprintf(stderr, "gyrocal: %s\n", e.what());
      return 2;
    } catch (const gyrocal::cli::po::error& e) {
      // A subcommand's options are on its own help page (gyrocal plan design --help).
      const bool sub = (name == "plan" || name == "fleet") && argc > 2 && argv[2][0] != '-';
      const std::string shown = std::string(c.name) + (sub ? std::string(" ") + argv[2] : "");
      std::fprintf(stderr, "gyrocal %s: %s (see gyrocal %s --help)\n", shown.c_str(), e.what(), shown.c_str());
      return 2;
    } catch (const std::bad_alloc&) {
      // A plan far past this machine's memory (2e9 samples is the default
      // ceiling) ended "std::bad_alloc", naming nothing.
      std::fprintf(stderr, "gyrocal %s: out of memory: the run needs more than this machine has free (a plan of "
                           "fewer samples: its sample_rate_hz or durations, or --max-samples to refuse such plans); "
                           "nothing written\n", c.name);
      return 2;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "gyrocal: %s\n", e.what());
      return 2;
    }
  }
  std::fprintf(stderr, "gyrocal: unknown command '%s'\n", name.c_str());
  PrintUsage(stderr);
  return 2;
}
