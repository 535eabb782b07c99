// gyrocal fleet calibrate --jobs jobs.csv --db D [--workers N] [--scheduler tcp://host:8786]
// Runs Python's gyrocal.fleet (dask.distributed) with this program as its
// gyrocal: the scheduling is Dask's, not the program's.
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "calib/error.h"
#include "cli.h"
#include "fleet/registry.h"
#include "fleet_commands.h"

namespace gyrocal::cli {

namespace {

// The folder of this program, from /proc/self/exe.
std::string SelfPath() {
  std::string buf(4096, '\0');
  const ssize_t n = ::readlink("/proc/self/exe", buf.data(), buf.size() - 1);
  return n > 0 ? buf.substr(0, static_cast<size_t>(n)) : std::string();
}

}  // namespace

int RunFleetCalibrate(int argc, char** argv) {
  po::options_description desc("options");
  std::string jobs, db, scheduler;
  int workers = 0;
  desc.add_options()
      ("jobs", po::value(&jobs)->required(), "CSV: plan,data,serial[,lot,model,test_date,nominal]")
      ("db", po::value(&db)->required(), "the registry: sqlite:PATH or postgresql://...")
      ("workers", po::value(&workers), "LocalCluster workers (default: the cores)")
      ("scheduler", po::value(&scheduler), "a Dask scheduler's address instead, tcp://host:8786");
  po::variables_map vm;
  if (!ParseOptions(argc, argv, "gyrocal fleet calibrate --jobs jobs.csv --db D [--workers N] [--scheduler ADDR]",
                    desc, &vm))
    return 0;
  if (vm.count("workers") && workers < 1) BadOptionValue("--workers", std::to_string(workers), "a number of workers (1 or more)");
  // Before any fit runs: a --db that is no database would fail every job.
  fleet::RefuseNonDatabase(db);
  const std::string self = SelfPath();
  ::setenv("GYROCAL_BINARY", self.c_str(), 1);
  // In the build tree the package is build/python beside build/cli.
  const std::string tree = self.substr(0, self.rfind('/')) + "/../python";
  if (::access((tree + "/gyrocal/fleet.py").c_str(), R_OK) == 0) {
    const char* old = std::getenv("PYTHONPATH");
    ::setenv("PYTHONPATH", (tree + (old && *old ? ":" + std::string(old) : "")).c_str(), 1);
  }
  const char* env_python = std::getenv("GYROCAL_PYTHON");
  const std::string python = env_python && *env_python ? env_python
                             : ::access("/usr/bin/python3", X_OK) == 0 ? "/usr/bin/python3" : "python3";
  // Not `-m gyrocal.fleet`: a module that cannot be imported is said in one
  // line, with the way to find it, not a traceback.
  const char* const kEntry =
      "import sys\n"
      "try:\n"
      "    from gyrocal import fleet\n"
      "except ImportError as e:\n"
      "    sys.stderr.write('gyrocal: fleet calibrate needs the Python module gyrocal.fleet (%s): put the folder '\n"
      "                     'holding gyrocal/ (the build\\'s python/, or where it is installed) on PYTHONPATH\\n' % e)\n"
      "    sys.exit(2)\n"
      "sys.exit(fleet._main(sys.argv[1:]))\n";
  std::vector<std::string> args{python, "-c", kEntry, "calibrate", "--jobs", jobs, "--db", db};
  if (workers > 0) args.insert(args.end(), {"--workers", std::to_string(workers)});
  if (!scheduler.empty()) args.insert(args.end(), {"--scheduler", scheduler});
  std::vector<char*> exec_args;
  for (auto& a : args) exec_args.push_back(a.data());
  exec_args.push_back(nullptr);
  ::execvp(python.c_str(), exec_args.data());
  throw Error("cannot run " + python + " for gyrocal.fleet (GYROCAL_PYTHON names another): " + std::strerror(errno));
}

}  // namespace gyrocal::cli
