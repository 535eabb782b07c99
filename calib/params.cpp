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

}  // namespace gyrocal
