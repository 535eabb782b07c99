// error.h: the one error type every reader throws.
#pragma once

#include <cstdio>
#include <stdexcept>
#include <string>
#include <string_view>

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
    return s + Capped(what);
  }
  // A message is never longer than a screenful: a 5 MB field quoted whole
  // must not fill the terminal (readers quote fields with QuotedField).
  static std::string Capped(const std::string& what) {
    constexpr size_t kMax = 2000;
    if (what.size() <= kMax) return what;
    return what.substr(0, kMax) + "... (" + std::to_string(what.size()) + " characters in all)";
  }
  std::string file_;
  int line_;
  std::string what_;
};

// A field of the input as a message quotes it: at most 80 characters, then
// its length, with control characters shown as \n, \r, \t or \xNN.
inline std::string QuotedField(std::string_view field) {
  constexpr size_t kMax = 80;
  std::string s = "'";
  for (size_t i = 0; i < field.size() && i < kMax; ++i) {
    const unsigned char c = static_cast<unsigned char>(field[i]);
    if (c == '\n') s += "\\n";
    else if (c == '\r') s += "\\r";
    else if (c == '\t') s += "\\t";
    else if (c < 0x20 || c == 0x7f) {
      char b[8];
      std::snprintf(b, sizeof b, "\\x%02x", c);
      s += b;
    } else s += static_cast<char>(c);
  }
  s += "'";
  if (field.size() > kMax) s += " (cut; " + std::to_string(field.size()) + " characters)";
  return s;
}

// What is wrong with a unit's serial, model or lot as a name, or "": a name
// prints on one line of a table, a sheet and a chart, and names one unit
// ("D003 " would be a second unit beside "D003").
inline std::string UnitNameProblem(std::string_view name) {
  for (const unsigned char c : name)
    if (c < 0x20 || c == 0x7f) return "holds a control character (a line break or tab?)";
  if (!name.empty() && name.find_first_not_of(' ') == std::string_view::npos) return "is blank";
  if (!name.empty() && (name.front() == ' ' || name.back() == ' '))
    return "begins or ends with a space (a second unit beside the one without it)";
  return "";
}

// A number as a message shows it: six significant digits at most, so a step
// of 0.10000000000000142 s reads 0.1 s.
inline std::string MessageNumber(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", x);
  return b;
}

}  // namespace gyrocal
