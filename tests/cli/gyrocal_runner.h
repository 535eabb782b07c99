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

// The program run by the shell, `prefix` before it (a cd, a timeout), its
// stderr through err_file. A run ended by a signal has code 128 + signal.
inline Result RunGyrocal(const std::string& prefix, const std::string& args, const std::string& err_file) {
  const std::string cmd = prefix + std::string(GYROCAL_BINARY) + " " + args + " 2>'" + err_file + "' </dev/null";
  Result r;
  std::FILE* p = ::popen(cmd.c_str(), "r");
  std::array<char, 4096> buf;
  size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int status = ::pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : WIFSIGNALED(status) ? 128 + WTERMSIG(status) : -1;
  r.err = ReadText(err_file);
  std::filesystem::remove(err_file);
  return r;
}

inline Result Gyrocal(const std::string& args, const TempDir& dir) {
  return RunGyrocal("", args, dir.File("stderr.txt"));
}

// Run from inside `dir`, so relative spellings (./d.csv, ../x/d.csv) mean
// what they mean to a user at a shell.
inline Result GyrocalIn(const std::filesystem::path& dir, const std::string& args) {
  return RunGyrocal("cd '" + dir.string() + "' && timeout 120 ", args, (dir / "stderr.txt").string());
}

}  // namespace gyrocal::testing
