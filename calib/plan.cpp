#include "calib/plan.h"

#include <cmath>
#include <set>

#include "calib/error.h"
#include "calib/spec.h"
#include "calib/frames.h"

namespace gyrocal {

int Plan::FindStation(const std::string& id) const {
  for (size_t i = 0; i < stations.size(); ++i)
    if (stations[i].id == id) return static_cast<int>(i);
  return -1;
}

int64_t Plan::TotalSamples() const {
  int64_t n = 0;
  for (const auto& s : stations) n += s.num_samples;
  return n;
}

void Plan::Append(Station station) {
  station.num_samples = static_cast<int64_t>(std::llround(station.duration_s * sample_rate_hz));
  station.first_sample = TotalSamples();
  stations.push_back(std::move(station));
}

std::string DirectionName(const Eigen::Vector3d& v) {
  for (const char* name : {"up", "down", "east", "west", "north", "south"})
    if ((*DirectionInL(name) - v).norm() < 1e-12) return name;
  return "";
}

}  // namespace gyrocal
