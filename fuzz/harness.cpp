#include "harness.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "calib/accept.h"
#include "io/csv.h"
#include "io/data_batch_reader.h"
#include "calib/error.h"
#include "calib/plan.h"
#include "io/rate_series.h"
#include "calib/spec.h"
#include "io/plan_io.h"
#include "io/spec_io.h"
#include "io/limits_io.h"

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

// What a read gave: the values in order, then the error message if any.
struct Outcome {
  std::vector<double> values;
  std::string error;
  bool operator==(const Outcome& o) const {
    return error == o.error && values.size() == o.values.size() &&
           (values.empty() || std::memcmp(values.data(), o.values.data(), values.size() * sizeof(double)) == 0);
  }
};

template <typename F>
Outcome Record(F&& f) {
  Outcome out;
  try {
    f(&out.values);
  } catch (const Error& e) {
    out.error = e.what();
  }
  return out;
}

// Two ways to one result must agree, bit for bit and error for error.
void MustAgree(const Outcome& a, const Outcome& b, const char* what) {
  if (a == b) return;
  std::fprintf(stderr, "fuzz: %s disagree: '%s' (%zu values) against '%s' (%zu values)\n", what, a.error.c_str(),
               a.values.size(), b.error.c_str(), b.values.size());
  std::abort();
}

}  // namespace

void ReadCsvBytes(const uint8_t* data, size_t size) {
  const std::string& p = WriteScratch(data, size);
  // Row by row, and in batches where the reader takes them: the same rows.
  const Outcome rows = Record([&](std::vector<double>* v) {
    DataBatchReader r(p);
    DataRow row;
    while (r.Next(&row)) {
      v->push_back(row.time_s);
      v->push_back(row.output);
    }
  });
  const Outcome batches = Record([&](std::vector<double>* v) {
    DataBatchReader r(p);
    DataRow row;
    std::string station;
    double t[7], y[7];
    for (;;) {
      const size_t k = r.NextBatch(t, y, station, 7);
      for (size_t i = 0; i < k; ++i) {
        v->push_back(t[i]);
        v->push_back(y[i]);
      }
      if (k > 0) continue;
      if (!r.Next(&row)) break;
      v->push_back(row.time_s);
      v->push_back(row.output);
      station = std::string(row.station);
    }
  });
  MustAgree(rows, batches, "Next and NextBatch");
  // The rate series read in one piece, and in pieces of a few bytes by two
  // threads: the same series or the same error.
  auto series = [&](int64_t piece) {
    return Record([&](std::vector<double>* v) {
      const RateSeries s = ReadRateSeries(p, std::nullopt, 1.0, piece);
      v->assign(s.rate().begin(), s.rate().end());
      v->push_back(s.tau0_s);
      v->push_back(static_cast<double>(s.first_line));
    });
  };
  MustAgree(series(int64_t{1} << 40), series(48), "one piece and many");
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
