// number.h: locale-independent number parsing and shortest round-trip
// formatting (fast_float and std::to_chars).
#pragma once

#include <cstring>
#include <string>
#include <string_view>

namespace gyrocal {

// Whole text must be a number (leading/trailing blanks allowed). Accepts
// "nan"/"inf" spellings so that callers can say "not finite" instead of
// "not a number".
bool ParseDouble(std::string_view text, double* out);
bool ParseInt(std::string_view text, int* out);

// Shortest text that reads back as the same double.
std::string FormatDouble(double x);
// Appends FormatDouble(x) to out; no allocation beyond out's growth.
void AppendDouble(std::string* out, double x);
// FormatDouble(x) written at out (room for 32 characters); returns its end.
char* WriteDouble(double x, char* out);
// The plain decimal `text` ([-]digits[.digits]) divided by 10^places, as
// exact decimal text ("1234.5", 3 -> "1.2345"; "5", 3 -> "0.005"), written
// at out (room for text.size() + places + 2 characters); returns its end,
// or nullptr, writing nothing, for any other text (an exponent, a '+',
// blanks).
char* WriteDecimalShifted(std::string_view text, int places, char* out);

// Copies the n bytes at src to out and returns the end. Fields are short:
// two overlapping fixed-size copies, inlined, instead of a call of memcpy
// for a few bytes (which was most of what copying a row cost).
inline char* CopyShortText(const char* src, size_t n, char* out) {
  if (n >= 8 && n <= 16) {
    std::memcpy(out, src, 8);
    std::memcpy(out + n - 8, src + n - 8, 8);
  } else if (n >= 4 && n < 8) {
    std::memcpy(out, src, 4);
    std::memcpy(out + n - 4, src + n - 4, 4);
  } else if (n > 0) {  // (an empty view's data may be null)
    std::memcpy(out, src, n);
  }
  return out + n;
}

}  // namespace gyrocal
