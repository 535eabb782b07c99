// delimiter_index.h: where the fields of a buffer of rows end, found 64
// bytes a step. With every row's field ends known up front, each number is
// parsed without first walking its row byte by byte to find where it stops
// (decimal.h's fast path needs the end), and the rows of a plain file cost
// one vector pass plus the conversions.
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

// Writes the offsets (from base) of every `delimiter` and '\n' in
// base[begin, end), in order, to out (room for DelimiterIndexRoom(end -
// begin)); returns how many there are. Offsets must fit 32 bits.
inline size_t IndexDelimiters(const char* base, size_t begin, size_t end, char delimiter, uint32_t* out) {
  size_t i = begin, n = 0;
#if defined(__SSE2__)
  // Each step writes eight offsets whatever it found (the count moves on
  // only for those found), and more only when there are more: no branch on
  // the count in the common case.
  const __m128i delim = _mm_set1_epi8(delimiter), newline = _mm_set1_epi8('\n');
  auto bits16 = [&](size_t at) {
    const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(base + at));
    return static_cast<uint64_t>(static_cast<unsigned>(
        _mm_movemask_epi8(_mm_or_si128(_mm_cmpeq_epi8(v, delim), _mm_cmpeq_epi8(v, newline)))));
  };
  for (; i + 64 <= end; i += 64) {
    uint64_t mask = bits16(i) | bits16(i + 16) << 16 | bits16(i + 32) << 32 | bits16(i + 48) << 48;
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
