#include "cli.h"
#include "gyrocal/version.h"

#include <algorithm>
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

std::string ProvenanceLine(int argc, char** argv, const std::vector<std::string>& left_out) {
  std::string s = "gyrocal " GYROCAL_VERSION;
  for (int i = 0; i < argc; ++i) {
    const std::string arg = argv[i];
    const std::string name = arg.substr(0, arg.find('='));
    if (std::find(left_out.begin(), left_out.end(), name) != left_out.end()) {
      if (arg.find('=') == std::string::npos) ++i;  // and its value
      continue;
    }
    s += " " + arg;
  }
  return s;
}

}  // namespace gyrocal::cli
