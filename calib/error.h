// error.h: the one error type every reader throws.
#pragma once

#include <cstdio>
#include <stdexcept>
#include <string>

namespace gyrocal {

// An input or usage problem: the command prints "gyrocal: <file>:<line>: <what>"
// and exits 2. line == 0 means "no line applies" (missing file, whole-file
// problems).
class Error : public std::runtime_error {
 public:
  Error(std::string file, int line, const std::string& what)
      : std::runtime_error(Format(file, line, what)), file_(std::move(file)), line_(line), what_(what) {}
  explicit Error(const std::string& what) : Error("", 0, what) {}

  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& problem() const { return what_; }

 private:
  static std::string Format(const std::string& file, int line, const std::string& what) {
    std::string s;
    if (!file.empty()) {
      s += file;
      if (line > 0) s += ":" + std::to_string(line);
      s += ": ";
    }
    return s + what;
  }
  std::string file_;
  int line_;
  std::string what_;
};

// A number as a message shows it: six significant digits at most, so a step
// of 0.10000000000000142 s reads 0.1 s.
inline std::string MessageNumber(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", x);
  return b;
}

}  // namespace gyrocal
