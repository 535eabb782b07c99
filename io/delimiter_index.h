// delimiter_index.h: where the fields of rows end, found 64 bytes a step
// by vector compares. With a row's field ends known up front, each number
// is parsed without first walking its row byte by byte to find where it
// stops (decimal.h's fast path needs the end). The data CSV indexes a
// whole buffer at once (IndexDelimiters); the raw-log reader looks at one
// row at a time (DelimiterMask64), which keeps the row in cache for its
// parse.
#pragma once

#include <cstddef>
#include <cstdint>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace gyrocal {

// The most offsets IndexDelimiters writes for n bytes: one per byte, and a
// step's overshoot.
constexpr size_t DelimiterIndexRoom(size_t n) { return n + 64; }

#if defined(__SSE2__)
// Bit i set where p[i] is `delimiter` or '\n', for the 64 bytes from p (all
// readable; what lies past the data is the caller's to mask off).
inline uint64_t DelimiterMask64(const char* p, char delimiter) {
  const __m128i delim = _mm_set1_epi8(delimiter), newline = _mm_set1_epi8('\n');
  auto bits16 = [&](int at) {
    const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + at));
    return static_cast<uint64_t>(static_cast<unsigned>(
        _mm_movemask_epi8(_mm_or_si128(_mm_cmpeq_epi8(v, delim), _mm_cmpeq_epi8(v, newline)))));
  };
  return bits16(0) | bits16(16) << 16 | bits16(32) << 32 | bits16(48) << 48;
}
#else
inline uint64_t DelimiterMask64(const char* p, char delimiter) {
  uint64_t mask = 0;
  for (int i = 0; i < 64; ++i) mask |= static_cast<uint64_t>(p[i] == delimiter || p[i] == '\n') << i;
  return mask;
}
#endif

// Writes the offsets (from base) of every `delimiter` and '\n' in
// base[begin, end), in order, to out (room for DelimiterIndexRoom(end -
// begin)); returns how many there are. Offsets must fit 32 bits.
inline size_t IndexDelimiters(const char* base, size_t begin, size_t end, char delimiter, uint32_t* out) {
  size_t i = begin, n = 0;
#if defined(__SSE2__)
  // Each step writes eight offsets whatever it found (the count moves on
  // only for those found), and more only when there are more: no branch on
  // the count in the common case.
  for (; i + 64 <= end; i += 64) {
    uint64_t mask = DelimiterMask64(base + i, delimiter);
    const uint32_t at = static_cast<uint32_t>(i);
    for (int k = 0; k < 8; ++k) {
      out[n] = at + static_cast<uint32_t>(__builtin_ctzll(mask | (uint64_t{1} << 63)));
      n += mask != 0;
      mask &= mask - 1;
    }
    for (; mask; mask &= mask - 1) out[n++] = at + static_cast<uint32_t>(__builtin_ctzll(mask));
  }
#endif
  for (; i < end; ++i)
    if (base[i] == delimiter || base[i] == '\n') out[n++] = static_cast<uint32_t>(i);
  return n;
}

}  // namespace gyrocal
