// gyrocal_runner.h: the gyrocal program run from a test, its exit code,
// stdout and stderr caught.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

#include "test_helpers.h"

namespace gyrocal::testing {

struct Result {
  int code = -1;
  std::string out, err;
};

inline Result Gyrocal(const std::string& args, const TempDir& dir) {
  const std::string err_file = dir.File("stderr.txt");
  const std::string cmd = std::string(GYROCAL_BINARY) + " " + args + " 2>" + err_file;
  Result r;
  std::FILE* p = ::popen(cmd.c_str(), "r");
  std::array<char, 4096> buf;
  size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int status = ::pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err = ReadText(err_file);
  std::filesystem::remove(err_file);
  return r;
}

}  // namespace gyrocal::testing
