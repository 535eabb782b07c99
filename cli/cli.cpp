#include "cli.h"
#include "gyrocal/version.h"

#include <iostream>

namespace gyrocal::cli {

bool ParseOptions(int argc, char** argv, const std::string& usage, const po::options_description& desc,
                  po::variables_map* vm) {
  po::options_description all(desc);
  all.add_options()("help,h", "show this help");
  po::store(po::command_line_parser(argc, argv).options(all).run(), *vm);
  if (vm->count("help")) {
    std::cout << "usage: " << usage << "\n\n" << all << "\n";
    return false;
  }
  po::notify(*vm);
  return true;
}

std::string ProvenanceLine(int argc, char** argv) {
  std::string s = "gyrocal " GYROCAL_VERSION;
  for (int i = 0; i < argc; ++i) s += std::string(" ") + argv[i];
  return s;
}

}  // namespace gyrocal::cli
