// decimal.h: the fast path for the plain decimals that fill data files
// ("-12.978853377738375", "3600.25"), eight or sixteen digits at a time.
//
// fast_float (https://github.com/fastfloat/fast_float) converts any number
// correctly but walks the digits one by one, and on these files the
// branches on where each digit run ends (a different length on every row)
// cost more than the conversion. This path knows where the field ends (the
// reader's delimiter index says so), finds the point with one vector
// compare, converts the integer and fraction digits as two right-aligned
// 16-byte vectors without a branch on their lengths, and hands the exact
// decimal (mantissa w <= 19 digits, power of ten) to fast_float's own
// conversion, so the result is fast_float's, correctly rounded, bit for bit.
// The commonest fields (at most eight digits each side of the point, as
// "5001.000" or "-0.0068682") take a shorter way first: eight-byte SWAR
// runs and one exact division, the same correctly rounded result.
// Whatever it does not cover (an exponent, more than 16 digits on one side
// of the point or 19 in all, "inf", a '+', a blank) it declines, and the
// caller uses fast_float::from_chars.
#pragma once

#include <cstdint>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <fast_float/fast_float.h>

namespace gyrocal {

// Bytes ParsePlainDecimal may read before the start and past the start of
// a field: the buffer must be readable that far (what lies outside the
// field is never used).
constexpr int kDecimalReadBehind = 16;
constexpr int kDecimalReadAhead = 48;

#if defined(__SSE2__)
namespace detail {

// The value of the 16 characters of v as digits, those before position
// `from` taken as '0'; false when a character from `from` on is not a digit.
inline bool Digits16(__m128i v, int from, uint64_t* value) {
  const __m128i index = _mm_setr_epi8(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  const __m128i keep = _mm_cmpgt_epi8(index, _mm_set1_epi8(static_cast<char>(from - 1)));
  const __m128i d = _mm_and_si128(keep, _mm_sub_epi8(v, _mm_set1_epi8('0')));
  // A digit is 0..9 once '0' is taken off; anything else is above 9.
  if (_mm_movemask_epi8(_mm_cmpeq_epi8(_mm_max_epu8(d, _mm_set1_epi8(9)), _mm_set1_epi8(9))) != 0xFFFF) return false;
  const __m128i zero = _mm_setzero_si128();
  const __m128i ten1 = _mm_setr_epi16(10, 1, 10, 1, 10, 1, 10, 1);
  const __m128i two = _mm_packs_epi32(_mm_madd_epi16(_mm_unpacklo_epi8(d, zero), ten1),
                                      _mm_madd_epi16(_mm_unpackhi_epi8(d, zero), ten1));
  const __m128i four = _mm_madd_epi16(two, _mm_setr_epi16(100, 1, 100, 1, 100, 1, 100, 1));
  const __m128i eight = _mm_madd_epi16(_mm_packs_epi32(four, four), _mm_setr_epi16(10000, 1, 10000, 1, 0, 0, 0, 0));
  const uint64_t high = static_cast<uint32_t>(_mm_cvtsi128_si32(eight));
  const uint64_t low = static_cast<uint32_t>(_mm_cvtsi128_si32(_mm_srli_si128(eight, 4)));
  *value = high * 100000000 + low;
  return true;
}

// The k <= 8 digits ending at `end` as a number, by eight-byte SWAR (the
// bytes before them taken as '0'); false when one is not a digit.
inline bool Digits8(const char* end, int k, uint64_t* value) {
  if (k == 0) {
    *value = 0;
    return true;
  }
  const uint64_t keep = ~uint64_t{0} << (8 * (8 - k));  // the last k bytes (little-endian: the high ones)
  const uint64_t v = (fast_float::read_u64(end - 8) & keep) | (uint64_t{0x3030303030303030} & ~keep);
  if (!fast_float::is_made_of_eight_digits_fast(v)) return false;
  *value = fast_float::parse_eight_digits_unrolled(v);
  return true;
}

// [-]d{0..8}[.d{0..8}], the commonest data field: its two runs by SWAR and
// Clinger's exact division (both operands exact doubles, so the one
// rounding is the correct one): about 16 ns a field against 23 ns for the
// 16-digit path below (measured on a controller log's fields).
inline bool ShortDecimal(const char* point, int int_len, const char* last, int frac_len, bool negative, double* out) {
  static constexpr uint64_t kPow10[9] = {1, 10, 100, 1000, 10000, 100000, 1000000, 10000000, 100000000};
  static constexpr double kPow10d[9] = {1, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8};
  uint64_t int_val, frac_val;
  if (!Digits8(point, int_len, &int_val) || !Digits8(last, frac_len, &frac_val)) return false;
  const uint64_t w = int_val * kPow10[frac_len] + frac_val;
  if (w > (uint64_t{1} << 53)) return false;  // not exact as a double: the long path
  const double v = static_cast<double>(w) / kPow10d[frac_len];
  uint64_t bits;  // the sign by its bit, as below
  std::memcpy(&bits, &v, 8);
  bits |= static_cast<uint64_t>(negative) << 63;
  std::memcpy(out, &bits, 8);
  return true;
}

}  // namespace detail
#endif

// Parses the field [first, last) when it is [-]digits[.digits] with at
// least one digit, and returns true; false otherwise (the caller then uses
// fast_float). The buffer must be readable from first - kDecimalReadBehind
// to first + kDecimalReadAhead. The result is always finite.
inline bool ParsePlainDecimal(const char* first, const char* last, double* out) {
#if defined(__SSE2__)
  const int64_t len = last - first;
  if (len < 1 || len > 21) return false;  // '-', 19 digits and '.' at most
  const bool negative = *first == '-';
  const char* digits = first + negative;
  // The point: the first '.' of the field (a second one is not a digit).
  const __m128i dot = _mm_set1_epi8('.');
  const uint32_t dots =
      (static_cast<uint32_t>(_mm_movemask_epi8(_mm_cmpeq_epi8(
           _mm_loadu_si128(reinterpret_cast<const __m128i*>(first)), dot))) |
       static_cast<uint32_t>(_mm_movemask_epi8(_mm_cmpeq_epi8(
           _mm_loadu_si128(reinterpret_cast<const __m128i*>(first + 16)), dot)))
           << 16) &
      ((uint32_t{1} << len) - 1);
  const char* point = dots ? first + __builtin_ctz(dots) : last;
  const int int_len = static_cast<int>(point - digits);
  const int frac_len = dots ? static_cast<int>(last - point - 1) : 0;
  if (int_len < 0 || int_len > 16 || frac_len > 16 || int_len + frac_len == 0 || int_len + frac_len > 19)
    return false;
  if (int_len <= 8 && frac_len <= 8 && detail::ShortDecimal(point, int_len, last, frac_len, negative, out)) return true;
  // Each run right-aligned in a 16-byte window ending where it ends.
  uint64_t int_val, frac_val;
  if (!detail::Digits16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(point - 16)), 16 - int_len, &int_val) ||
      !detail::Digits16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(last - 16)), 16 - frac_len, &frac_val))
    return false;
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
  const uint64_t w = int_val * kPow10[frac_len] + frac_val;
  // fast_float's Eisel-Lemire step for every mantissa: one branch-free
  // conversion does better here than Clinger's exact division for the
  // short ones and a branch between the two on every number.
  using Format = fast_float::binary_format<double>;
  const fast_float::adjusted_mantissa am = fast_float::compute_float<Format>(-frac_len, w);
  if (am.power2 < 0) return false;  // a halfway case: fast_float's long path
  double v;
  fast_float::to_float(false, am, v);
  // The sign by its bit: a branch on it would be mispredicted half the time
  // on a zero-mean rate.
  uint64_t bits;
  std::memcpy(&bits, &v, 8);
  bits |= static_cast<uint64_t>(negative) << 63;
  std::memcpy(out, &bits, 8);
  return true;
#else
  (void)first;
  (void)last;
  (void)out;
  return false;
#endif
}

}  // namespace gyrocal
