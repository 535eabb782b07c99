#include "cli.h"
#include "gyrocal/version.h"

#include <algorithm>
#include <iostream>

#include "calib/plan.h"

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

void TermOptions::AddTo(po::options_description* desc) {
  desc->add_options()
      ("fix", po::value(&fix)->composing(),
       "NAME[=VALUE]: hold this parameter at VALUE (file units; default its nominal value, 0 without one); "
       "repeatable")
      ("free", po::value(&free)->composing(),
       "NAME: always estimate this optional term, whether or not the data show it; repeatable");
}

TermSettings TermOptions::Merged(const Plan& plan) const {
  TermSettings cli{};
  for (const std::string& f : fix) ApplyFixSetting(f, "--fix", &cli);
  for (const std::string& f : free) ApplyFreeSetting(f, "--free", &cli);
  TermSettings merged = plan.fit_terms;
  for (size_t k = 0; k < merged.size(); ++k)
    if (cli[k].mode != TermMode::kAuto) merged[k] = cli[k];
  return merged;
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
