// rng.h: a seeded, platform-independent random source.
//
// Uniforms come from xoshiro256** (Blackman & Vigna), seeded through
// splitmix64; normals from Doornik's ZIGNOR ziggurat (128 blocks, "An
// improved ziggurat method to generate normal random samples", 2005), which
// takes the block index and the uniform from disjoint bits of one draw. The
// algorithm is fixed here, unlike std::normal_distribution, so a seed gives
// the same stream with any standard library.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

namespace gyrocal {

class Rng {
 public:
  explicit Rng(uint64_t seed);
  // A raw xoshiro256** state (not all zero), for reference-vector tests.
  static Rng FromState(const std::array<uint64_t, 4>& state) {
    Rng r(0);
    for (int i = 0; i < 4; ++i) r.s_[i] = state[i];
    return r;
  }

  uint64_t NextU64() {
    const uint64_t result = Rotl(s_[1] * 5, 7) * 9;
    const uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = Rotl(s_[3], 45);
    return result;
  }
  // Uniform in the open interval (0, 1).
  double Uniform() { return (static_cast<double>(NextU64() >> 11) + 0.5) * 0x1.0p-53; }

  // Standard normal.
  double Normal() {
    const uint64_t bits = NextU64();
    const unsigned i = static_cast<unsigned>(bits & 0x7F);
    const double u = 2.0 * ((static_cast<double>(bits >> 11) + 0.5) * 0x1.0p-53) - 1.0;
    if (std::abs(u) < kTables.ratio[i]) return u * kTables.x[i];
    return NormalSlow(i, u);
  }

 private:
  static constexpr int kBlocks = 128;
  struct Tables {
    std::array<double, kBlocks + 1> x;
    std::array<double, kBlocks> ratio;
  };
  static const Tables kTables;
  static Tables MakeTables();
  static uint64_t Rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  double NormalSlow(unsigned i, double u);
  uint64_t s_[4];
};

}  // namespace gyrocal
