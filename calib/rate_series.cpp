#include "calib/rate_series.h"

#include <sys/mman.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <cmath>

#include "calib/csv.h"
#include "calib/error.h"
#include "calib/number.h"
#include "calib/units.h"

namespace gyrocal {

void ReserveLarge(std::vector<double>* v, size_t n) {
  v->reserve(n);
  const size_t huge = size_t{1} << 21;
  const uintptr_t begin = (reinterpret_cast<uintptr_t>(v->data()) + huge - 1) & ~(huge - 1);
  const uintptr_t end = (reinterpret_cast<uintptr_t>(v->data() + v->capacity())) & ~(huge - 1);
  if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
}

RateSeries ReadRateSeries(const std::string& path, const std::optional<std::string>& station,
                          std::optional<double> S0_arcsec_per_pulse) {
  DataReader data(path);
  const DataColumns& cols = data.columns();
  if (station && cols.station < 0) throw Error(path, 0, "--station given, but the file has no 'station' column");
  if (cols.output_kind == OutputKind::kPulses && !S0_arcsec_per_pulse)
    throw Error(path, 0, "pulses data needs the pulse size (--S0-arcsec-per-pulse)");
  RateSeries s;
  switch (cols.output_kind) {
    case OutputKind::kRateDegH: s.unit = "deg_h"; s.to_deg_h = 1.0; break;
    case OutputKind::kRateRadS: s.unit = "rad_s"; s.to_deg_h = units::RadSToDegH(1.0); break;
    default: s.unit = "deg_s"; s.to_deg_h = 3600.0; break;
  }
  const bool increment = InfoOf(cols.output_kind).increment;
  const double S0_deg = units::ArcsecToDeg(S0_arcsec_per_pulse.value_or(1.0));
  // Room for every row at once (the file size over the header's line length
  // is an upper bound for rows of at least that length; a short guess only
  // means one regrowth), on huge pages where the kernel allows: first touches
  // of fresh memory are the slow part of reading a big file here.
  {
    std::error_code ec;
    const auto bytes = std::filesystem::file_size(path, ec);
    if (!ec) {
      const size_t per_row = std::max<size_t>(8, data.csv().header().size() * 4);
      ReserveLarge(&s.rate, bytes / per_row + 16);
    }
  }
  DataRow row;
  std::string last;
  bool in_station = false, done = false;
  double t_first = 0, t_prev = 0;
  std::vector<double> increments;
  while (data.Next(&row)) {
    if (cols.station >= 0 && (s.stations.empty() || row.station != last)) {
      last = std::string(row.station);
      if (std::find(s.stations.begin(), s.stations.end(), last) == s.stations.end()) s.stations.push_back(last);
      if (station) {
        if (in_station && last != *station) done = true;
        in_station = last == *station;
        if (in_station && done)
          throw Error(path, static_cast<int>(data.csv().line()), "station '" + *station + "' appears twice");
      }
    }
    if (station && !in_station) continue;
    const int64_t k = static_cast<int64_t>(s.rate.size());
    if (k == 0) {
      t_first = row.time_s;
      s.first_line = data.csv().line();
    } else {
      // Even spacing against the interval so far (from the first two samples
      // on, refined as the run goes).
      const double step = row.time_s - t_prev;
      const double tau0 = k >= 2 ? (t_prev - t_first) / (k - 1) : step;
      if (step > 1.5 * tau0 || step < 0.5 * tau0)
        throw Error(path, static_cast<int>(data.csv().line()),
                    "uneven sampling: step " + FormatDouble(step) + " s where the interval is " + FormatDouble(tau0) +
                        " s (Allan analysis needs evenly spaced samples)");
    }
    t_prev = row.time_s;
    s.rate.push_back(row.output);
  }
  if (station && s.rate.empty()) {
    std::string all;
    for (const auto& id : s.stations) all += (all.empty() ? "" : ", ") + id;
    throw Error(path, 0, "no station '" + *station + "' in the file (stations: " + all + ")");
  }
  if (!station && s.stations.size() > 1) {
    std::string all;
    for (const auto& id : s.stations) all += (all.empty() ? "" : ", ") + id;
    throw Error(path, 0, "the file holds " + std::to_string(s.stations.size()) + " stations (" + all +
                             "): choose one with --station");
  }
  if (s.rate.size() < 3) throw Error(path, 0, "fewer than 3 samples: no Allan deviation");
  s.tau0_s = (t_prev - t_first) / (s.rate.size() - 1);
  // A sample rate of a whole number of hertz: take its exact interval.
  const double fs = 1.0 / s.tau0_s;
  if (std::abs(fs - std::round(fs)) < 1e-6 * fs) s.tau0_s = 1.0 / std::round(fs);
  if (increment) {  // angle or pulses per sample -> deg/s
    const double f = cols.output_kind == OutputKind::kPulses ? S0_deg : 1.0;
    for (double& v : s.rate) v = v * f / s.tau0_s;
  }
  return s;
}

}  // namespace gyrocal
