#include "io/number.h"

#include <fast_float/fast_float.h>

#include <algorithm>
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
  out->append(buf, WriteDouble(x, buf));
}

char* WriteDouble(double x, char* out) { return std::to_chars(out, out + 32, x).ptr; }

char* WriteDecimalShifted(std::string_view text, int places, char* out) {
  const bool negative = !text.empty() && text.front() == '-';
  if (negative) text.remove_prefix(1);
  const size_t dot = text.find('.');
  const std::string_view whole = text.substr(0, dot);
  const std::string_view fraction = dot == std::string_view::npos ? std::string_view() : text.substr(dot + 1);
  const auto digits = [](std::string_view d) {
    for (char c : d)
      if (c < '0' || c > '9') return false;
    return true;
  };
  if (whole.empty() || !digits(whole) || !digits(fraction)) return nullptr;
  char* p = out;
  if (negative) *p++ = '-';
  const long point = static_cast<long>(whole.size()) - places;  // digits before the new point
  if (point <= 0) {
    *p++ = '0';
    *p++ = '.';
    p = std::fill_n(p, -point, '0');
    p = CopyShortText(whole.data(), whole.size(), p);
  } else {
    p = CopyShortText(whole.data(), static_cast<size_t>(point), p);
    *p++ = '.';
    p = CopyShortText(whole.data() + point, whole.size() - static_cast<size_t>(point), p);
  }
  p = CopyShortText(fraction.data(), fraction.size(), p);
  return p[-1] == '.' ? p - 1 : p;
}

std::string FormatDouble(double x) {
  std::string s;
  AppendDouble(&s, x);
  return s;
}

}  // namespace gyrocal
