// Writes a rate-table controller's log of a plan, as such controllers
// export it: ';'-separated, time in ms with jitter, the table counting the
// other way, 20 s of pre-roll, 2 s ramps, a stop after every third station,
// rare dropped samples; the gyro output is white noise about the scale
// factor's line. For bench/import_speed.sh (speed, not accuracy).
//   gyrocal_make_controller_log PLAN OUT
#include <cstdio>
#include <random>
#include <string>

#include "calib/error.h"
#include "io/plan_io.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: gyrocal_make_controller_log PLAN OUT\n");
    return 2;
  }
  try {
    const gyrocal::Plan plan = gyrocal::ReadPlan(argv[1]);
    std::FILE* out = std::fopen(argv[2], "w");
    if (!out) throw gyrocal::Error(argv[2], 0, "cannot write");
    std::fprintf(out, "Timestamp [ms];Gyro Z [deg/s];Table Rate [deg/s];Temp [degC]\n");
    std::mt19937_64 rng(1);
    std::normal_distribution<double> white(0.0, 0.01), encoder(0.0, 0.002);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double dt = 1.0 / plan.sample_rate_hz;
    double t_ms = 5000.0;
    auto emit = [&](double rate, long n) {
      for (long i = 0; i < n; ++i) {
        t_ms += 1e3 * dt;
        if (u(rng) < 1e-5) continue;
        std::fprintf(out, "%.3f;%.7f;%.6f;%.3f\n", t_ms + 0.01 * (u(rng) - 0.5), rate * 1.0005 + white(rng),
                     -(rate + encoder(rng)), 25.0 + 0.05 * u(rng));
      }
    };
    const long ramp = std::lround(2.0 / dt);
    emit(0.0, std::lround(20.0 / dt));
    double previous = 0;
    for (size_t k = 0; k < plan.stations.size(); ++k) {
      const double rate = plan.stations[k].table_rate_deg_s;
      for (long i = 1; i <= ramp; ++i) emit(previous + (rate - previous) * i / ramp, 1);
      emit(rate, std::lround(plan.stations[k].duration_s / dt));
      previous = rate;
      if (k % 3 == 2) {
        for (long i = 1; i <= ramp; ++i) emit(previous * (1.0 - double(i) / ramp), 1);
        emit(0.0, std::lround(10.0 / dt));
        previous = 0;
      }
    }
    emit(previous, std::lround(15.0 / dt));
    std::fclose(out);
  } catch (const gyrocal::Error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  return 0;
}
