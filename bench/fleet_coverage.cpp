// The fleet statistics' stated intervals against the truth, by Monte Carlo
// (docs/fleet.md, "Measured"): the coverage of Bissell's 95% interval for
// Cpk over lots of n units from a normal process of known Cpk, and of the
// drift rate's 1.96-sigma interval over units recalibrated three times
// with a known drift and known measurement sigmas.
//   gyrocal_fleet_coverage [lots]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "calib/rng.h"
#include "fleet/statistics.h"

using namespace gyrocal;
using namespace gyrocal::fleet;

namespace {

// The fraction of lots whose interval holds the true Cpk.
double CpkCoverage(int n, double true_cpk, int lots, Rng* rng) {
  // mean 0, sd 1, limits +/- 3 Cpk: the true Cpk is true_cpk.
  const double limit = 3 * true_cpk;
  int hits = 0;
  for (int l = 0; l < lots; ++l) {
    std::vector<double> x(n);
    for (double& v : x) v = rng->Normal();
    const Capability c = CapabilityOf(x, -limit, limit);
    hits += c.cpk_ci95 && (*c.cpk_ci95)[0] <= true_cpk && true_cpk <= (*c.cpk_ci95)[1];
  }
  return static_cast<double>(hits) / lots;
}

// Units calibrated at 0, 1 and 2 years with sigma 1 and a true drift of 2
// per year: the fraction whose rate +/- 1.96 sigma holds 2.
double DriftCoverage(int units, Rng* rng) {
  int hits = 0;
  for (int u = 0; u < units; ++u) {
    std::vector<DriftPoint> p;
    for (int c = 0; c < 3; ++c) {
      const int64_t day = 20000 + static_cast<int64_t>(std::lround(365.25 * c));
      p.push_back({day, 5.0 + 2.0 * c + rng->Normal(), 1.0});
    }
    const auto d = FitDrift(p);
    hits += d && std::abs(d->rate_per_year - 2.0) <= kZ95 * d->rate_sigma_per_year;
  }
  return static_cast<double>(hits) / units;
}

}  // namespace

int main(int argc, char** argv) {
  const int lots = argc > 1 ? std::atoi(argv[1]) : 10000;
  Rng rng(2026);
  std::printf("Bissell 95%% interval for Cpk, coverage over %d lots\n", lots);
  std::printf("%6s %8s %10s\n", "n", "Cpk", "coverage");
  for (int n : {12, 30, 200})
    for (double cpk : {1.0, 1.33, 1.67}) std::printf("%6d %8.2f %10.4f\n", n, cpk, CpkCoverage(n, cpk, lots, &rng));
  std::printf("drift rate, 3 calibrations, 1.96-sigma interval: coverage %.4f over %d units\n",
              DriftCoverage(lots, &rng), lots);
  return 0;
}
