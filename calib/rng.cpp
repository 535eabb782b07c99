#include "calib/rng.h"

namespace gyrocal {

namespace {
constexpr double kZigR = 3.442619855899;       // start of the tail
constexpr double kZigV = 9.91256303526217e-3;  // area of each block
}  // namespace

const Rng::Tables Rng::kTables = Rng::MakeTables();

Rng::Tables Rng::MakeTables() {
  Tables t{};
  double f = std::exp(-0.5 * kZigR * kZigR);
  t.x[0] = kZigV / f;  // the bottom block: V / f(R)
  t.x[1] = kZigR;
  t.x[kBlocks] = 0.0;
  for (int i = 2; i < kBlocks; ++i) {
    t.x[i] = std::sqrt(-2.0 * std::log(kZigV / t.x[i - 1] + f));
    f = std::exp(-0.5 * t.x[i] * t.x[i]);
  }
  for (int i = 0; i < kBlocks; ++i) t.ratio[i] = t.x[i + 1] / t.x[i];
  return t;
}

Rng::Rng(uint64_t seed) {
  uint64_t z = seed;
  for (auto& s : s_) {  // splitmix64
    z += 0x9e3779b97f4a7c15ULL;
    uint64_t r = z;
    r = (r ^ (r >> 30)) * 0xbf58476d1ce4e5b9ULL;
    r = (r ^ (r >> 27)) * 0x94d049bb133111ebULL;
    s = r ^ (r >> 31);
  }
}

double Rng::NormalSlow(unsigned i, double u) {
  for (;;) {
    if (i == 0) {  // the tail beyond R (Marsaglia's method)
      double x, y;
      do {
        x = std::log(Uniform()) / kZigR;
        y = std::log(Uniform());
      } while (-2.0 * y < x * x);
      return u < 0 ? x - kZigR : kZigR - x;
    }
    const double x = u * kTables.x[i];
    const double f0 = std::exp(-0.5 * (kTables.x[i] * kTables.x[i] - x * x));
    const double f1 = std::exp(-0.5 * (kTables.x[i + 1] * kTables.x[i + 1] - x * x));
    if (f1 + Uniform() * (f0 - f1) < 1.0) return x;
    // Rejected: draw again.
    const uint64_t bits = NextU64();
    i = static_cast<unsigned>(bits & 0x7F);
    u = 2.0 * ((static_cast<double>(bits >> 11) + 0.5) * 0x1.0p-53) - 1.0;
    if (std::abs(u) < kTables.ratio[i]) return u * kTables.x[i];
  }
}

}  // namespace gyrocal
