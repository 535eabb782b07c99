#include "calib/params.h"

namespace gyrocal {

int ParamIndex(const std::string& key) {
  for (size_t i = 0; i < kParams.size(); ++i)
    if (key == kParams[i].key) return static_cast<int>(i);
  return -1;
}

int NoiseIndexOf(const std::string& key) {
  for (size_t i = 0; i < kNoise.size(); ++i)
    if (key == kNoise[i].key) return static_cast<int>(i);
  return -1;
}

const char* UnitOfKey(const std::string& key) {
  const int p = ParamIndex(key);
  if (p >= 0) return kParams[p].unit;
  const int n = NoiseIndexOf(key);
  return n >= 0 ? kNoise[n].unit : "";
}

}  // namespace gyrocal
