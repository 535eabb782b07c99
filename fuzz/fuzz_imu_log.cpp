// libFuzzer target for the IMU log reader (io/imu_io.h) (scripts/fuzz runs it).
#include "harness.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  gyrocal::fuzz::ReadImuLogBytes(data, size);
  return 0;
}
