#include "io/number.h"

#include <fast_float/fast_float.h>

#include <charconv>

namespace gyrocal {

namespace {
std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}
}  // namespace

bool ParseDouble(std::string_view text, double* out) {
  text = Trim(text);
  if (text.empty()) return false;
  const char* first = text.data();
  if (*first == '+') ++first;  // fast_float rejects a leading '+'
  const auto r = fast_float::from_chars(first, text.data() + text.size(), *out);
  return r.ec == std::errc() && r.ptr == text.data() + text.size();
}

bool ParseInt(std::string_view text, int* out) {
  text = Trim(text);
  if (text.empty()) return false;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), *out);
  return r.ec == std::errc() && r.ptr == text.data() + text.size();
}

void AppendDouble(std::string* out, double x) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  out->append(buf, r.ptr);
}

std::string FormatDouble(double x) {
  std::string s;
  AppendDouble(&s, x);
  return s;
}

}  // namespace gyrocal
