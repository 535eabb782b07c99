// Benchmarks: CSV parsing rate and simulation rate (not part of the tests).
//   build/bench/gyrocal_bench
#include <benchmark/benchmark.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "io/csv.h"
#include "io/number.h"
#include "calib/simulate.h"

namespace gyrocal {
namespace {

// A 2-million-row campaign-like file: time_s, station, rate_deg_h, temp_C.
const std::string& BenchCsv() {
  static const std::string path = [] {
    const std::string p = (std::filesystem::temp_directory_path() / "gyrocal_bench.csv").string();
    std::ofstream out(p);
    out << "time_s,station,rate_deg_h,temp_C\n";
    std::string line;
    for (int k = 0; k < 2000000; ++k) {
      line.clear();
      AppendDouble(&line, k * 0.001);
      line += k < 1000000 ? ",sf+100," : ",drift,";
      AppendDouble(&line, 359274.1234567 + 0.0137 * (k % 9973) - 61.0 * ((k * 7) % 13));
      line += ',';
      AppendDouble(&line, 25.0 + 1e-4 * (k % 1000));
      line += '\n';
      out << line;
    }
    return p;
  }();
  return path;
}

void BM_ParseDataCsv(benchmark::State& state) {
  const std::string& path = BenchCsv();
  const auto bytes = std::filesystem::file_size(path);
  for (auto _ : state) {
    DataReader r(path);
    DataRow row;
    double sum = 0;
    while (r.Next(&row)) sum += row.output + row.temp_C;
    benchmark::DoNotOptimize(sum);
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * bytes));
}
BENCHMARK(BM_ParseDataCsv)->Unit(benchmark::kMillisecond);

Spec AllNoiseSpec() {
  Spec s;
  s.Param("eps_K_ppm").value = 2000;
  s.Param("bias_deg_h").value = 6;
  s.Param("theta_x_mrad").value = 5;
  s.Param("theta_y_mrad").value = -5;
  s.Param("bias_T1_deg_h_per_C").value = 0.01;
  s.noise[kQ_arcsec].value = 0.1;
  s.noise[kN_deg_rt_h].value = 0.6;
  s.noise[kB_deg_h].value = 0.05;
  s.noise[kK_deg_h_rt_h].value = 0.01;
  s.noise[kR_deg_h2].value = 0.001;
  s.noise[kMarkovSigma_deg_h].value = 0.1;
  s.noise[kMarkovTau_s].value = 1000;
  return s;
}

Plan BenchPlan() {
  Plan p;
  p.latitude_deg = -26.18;
  p.sample_rate_hz = 1000;
  Station st;
  st.id = "sf+100";
  st.C_L_RA0.setIdentity();
  st.table_rate_deg_s = 100;
  st.duration_s = 5000;
  st.num_samples = 5000000;
  p.stations.push_back(st);
  return p;
}

// Every noise term on (Q, N, B over 1..2500 s = 6 Markov processes, K, R,
// Markov), a rotating table, a rate output; the sink only sums.
void BM_SimulateAllTerms(benchmark::State& state) {
  const Spec spec = AllNoiseSpec();
  const Plan plan = BenchPlan();
  SimulateOptions opt;
  for (auto _ : state) {
    double sum = 0;
    SimulateRun(spec, plan, opt, [&](int64_t, size_t, double, double value, double) { sum += value; });
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * plan.TotalSamples());
}
BENCHMARK(BM_SimulateAllTerms)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace gyrocal

BENCHMARK_MAIN();
