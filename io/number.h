// number.h: locale-independent number parsing and shortest round-trip
// formatting (fast_float and std::to_chars).
#pragma once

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

}  // namespace gyrocal
