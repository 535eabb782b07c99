// decimal.h: the fast path for the plain decimals that fill data files
// ("-12.978853377738375", "3600.25"), eight digits at a time.
//
// fast_float (https://github.com/fastfloat/fast_float) converts any number
// correctly but walks the digits one by one, and on these files the branch
// at the end of every digit run costs more than the conversion. This path
// measures each digit run with a word-wide test, converts the digits eight
// at a time, and hands the exact decimal (mantissa w <= 19 digits, power of
// ten q) to fast_float's own conversion, so the result is fast_float's,
// correctly rounded, bit for bit. Whatever it does not cover (an exponent,
// more than 16 digits on one side of the point or 19 in all, "inf", a '+')
// it declines, and the caller uses fast_float::from_chars.
#pragma once

#include <cstdint>
#include <cstring>

#include <fast_float/fast_float.h>

namespace gyrocal {

// Bytes ParsePlainDecimal may read past the start of a number: the buffer
// must be readable that far (what lies past `last` is never used).
constexpr int kDecimalReadAhead = 48;

namespace detail {

inline uint64_t Load8(const char* p) {
  uint64_t v;
  std::memcpy(&v, p, 8);
  return v;  // little-endian: p[0] is the low byte
}

// Number of leading digit characters in the 8 bytes (0..8).
inline int DigitsIn8(uint64_t v) {
  const uint64_t non_digit = ((v + 0x4646464646464646ULL) | (v - 0x3030303030303030ULL)) & 0x8080808080808080ULL;
  return non_digit ? __builtin_ctzll(non_digit) >> 3 : 8;
}

// The value of the first `len` (1..8) digit characters of v.
inline uint64_t ValueOf8(uint64_t v, int len) {
  if (len < 8) v = (v << (8 * (8 - len))) | (0x3030303030303030ULL >> (8 * len));
  v -= 0x3030303030303030ULL;
  v = (v * 10) + (v >> 8);
  return (((v & 0x000000FF000000FFULL) * 0x000F424000000064ULL) +
          (((v >> 16) & 0x000000FF000000FFULL) * 0x0000271000000001ULL)) >>
         32;
}

// A run of digits from p, at most 16 and not past last: its length in *len
// (17 stands for "more than 16") and its value.
inline uint64_t DigitRun(const char* p, const char* last, int* len) {
  const int avail = static_cast<int>(last - p);
  const uint64_t a = Load8(p);
  int n = DigitsIn8(a);
  if (n > avail) n = avail;
  if (n < 8 || avail == 8) {
    *len = n;
    return n ? ValueOf8(a, n) : 0;
  }
  const uint64_t b = Load8(p + 8);
  int m = DigitsIn8(b);
  if (m > avail - 8) m = avail - 8;
  if (m == 8 && avail > 16 && static_cast<unsigned>(p[16] - '0') < 10) {
    *len = 17;
    return 0;
  }
  static constexpr uint64_t kPow10[9] = {1, 10, 100, 1000, 10000, 100000, 1000000, 10000000, 100000000};
  *len = 8 + m;
  const uint64_t high = ValueOf8(a, 8);
  return m ? high * kPow10[m] + ValueOf8(b, m) : high;
}

}  // namespace detail

// Parses [-]digits[.digits] at first (not past last). Returns the end of the
// number, or nullptr when the text is not of that plain form or too long (the
// caller then uses fast_float). The buffer must be readable to first +
// kDecimalReadAhead. The result is always finite.
inline const char* ParsePlainDecimal(const char* first, const char* last, double* out) {
  const char* p = first;
  const bool negative = p < last && *p == '-';
  p += negative;
  if (p >= last) return nullptr;
  int int_len;
  const uint64_t int_val = detail::DigitRun(p, last, &int_len);
  if (int_len > 16) return nullptr;
  p += int_len;
  uint64_t w = int_val;
  int frac_len = 0;
  if (p < last && *p == '.') {
    ++p;
    uint64_t frac_val = 0;
    if (p < last) frac_val = detail::DigitRun(p, last, &frac_len);
    if (frac_len > 16 || int_len + frac_len > 19) return nullptr;
    static constexpr uint64_t kPow10[17] = {1,
                                            10,
                                            100,
                                            1000,
                                            10000,
                                            100000,
                                            1000000,
                                            10000000,
                                            100000000,
                                            1000000000,
                                            10000000000,
                                            100000000000,
                                            1000000000000,
                                            10000000000000,
                                            100000000000000,
                                            1000000000000000,
                                            10000000000000000};
    w = int_val * kPow10[frac_len] + frac_val;
    p += frac_len;
  }
  if (int_len + frac_len == 0) return nullptr;
  if (p < last && (*p == 'e' || *p == 'E')) return nullptr;
  // fast_float's Eisel-Lemire step for every mantissa: one branch-free
  // conversion does better here than Clinger's exact division for the short
  // ones and a branch between the two on every number.
  using Format = fast_float::binary_format<double>;
  const fast_float::adjusted_mantissa am = fast_float::compute_float<Format>(-frac_len, w);
  if (am.power2 < 0) return nullptr;  // a halfway case: fast_float's long path
  double v;
  fast_float::to_float(false, am, v);
  // The sign by its bit: a branch on it would be mispredicted half the time
  // on a zero-mean rate.
  uint64_t bits;
  std::memcpy(&bits, &v, 8);
  bits |= static_cast<uint64_t>(negative) << 63;
  std::memcpy(out, &bits, 8);
  return p;
}

}  // namespace gyrocal
