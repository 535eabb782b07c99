#include "fuzz/harness.h"

#include <unistd.h>

#include <cstdio>
#include <string>

#include "calib/accept.h"
#include "calib/csv.h"
#include "calib/error.h"
#include "calib/plan.h"
#include "calib/spec.h"

namespace gyrocal::fuzz {

namespace {

// A per-process scratch file in /dev/shm (or /tmp).
const std::string& Scratch() {
  static const std::string path = [] {
    const char* dir = ::access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
    return std::string(dir) + "/gyrocal_fuzz_" + std::to_string(::getpid());
  }();
  return path;
}

const std::string& WriteScratch(const uint8_t* data, size_t size) {
  const std::string& p = Scratch();
  std::FILE* f = std::fopen(p.c_str(), "wb");
  if (f) {
    if (size) std::fwrite(data, 1, size, f);
    std::fclose(f);
  }
  return p;
}

template <typename F>
void Expect(F&& f) {
  try {
    f();
  } catch (const Error&) {
    // A clear input error: expected for most inputs.
  }
}

}  // namespace

void ReadCsvBytes(const uint8_t* data, size_t size) {
  const std::string& p = WriteScratch(data, size);
  Expect([&] {
    DataReader r(p);
    DataRow row;
    double sum = 0;
    while (r.Next(&row)) sum += row.output + row.time_s;
    (void)sum;
  });
}

void ReadPlanBytes(const uint8_t* data, size_t size) {
  const std::string& p = WriteScratch(data, size);
  Expect([&] {
    const Plan plan = ReadPlan(p);
    (void)PlanToYaml(plan);  // what was read can be written
  });
}

void ReadSpecBytes(const uint8_t* data, size_t size) {
  const std::string& p = WriteScratch(data, size);
  Expect([&] {
    const Spec s = ReadSpec(p);
    (void)SpecToText(s, SpecFormat::kYaml);
    (void)SpecToText(s, SpecFormat::kJson);
  });
}

void ReadLimitsBytes(const uint8_t* data, size_t size) {
  const std::string& p = WriteScratch(data, size);
  Expect([&] { (void)ReadLimits(p); });
}

}  // namespace gyrocal::fuzz
